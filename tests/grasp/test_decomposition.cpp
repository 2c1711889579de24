// SPDX-License-Identifier: BSD-3-Clause
// Decomposition into primitives (seed 002 §IV-C) against shapes whose parts are known by
// construction: the simulator's mug (a closed cylinder of known radius and height plus a handle,
// a tube on a half circle at +x), its box and can (one primitive each), and a T of two boxes.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>

#include "support/test_support.h"
#include "wsm/grasp/decomposition.h"
#include "wsm/grasp/surface_samples.h"
#include "wsm/sim/objects.h"
#include "wsm/sim/random.h"

namespace wsm::grasp {
namespace {

std::vector<Eigen::Vector3d> with_noise(std::vector<Eigen::Vector3d> pts, double sigma,
                                        std::uint64_t seed) {
  sim::Random rng(seed);
  for (auto& p : pts)
    p += Eigen::Vector3d(rng.normal(0, sigma), rng.normal(0, sigma), rng.normal(0, sigma));
  return pts;
}

double angle_to_z_deg(const Primitive& p) {
  return std::acos(std::min(1.0, std::abs(p.T_frame_primitive.linear().col(2).z()))) * 180 / M_PI;
}

TEST(Decompose, MugIsABodyCylinderAndAHandleOnItsRight) {
  // The library's mug (make_object_library's 0.041 × 0.095) and the ends of its ±15 % jitter.
  struct Mug {
    double r, h;
    std::uint64_t seed;
  };
  for (const Mug& m : {Mug{0.041, 0.095, 3}, Mug{0.035, 0.081, 4}, Mug{0.047, 0.109, 5}}) {
    SCOPED_TRACE("mug r " + std::to_string(m.r) + " h " + std::to_string(m.h));
    sim::Random rng(7);
    const double r = m.r, h = m.h;
    const sim::ObjectModel mug = sim::make_mug_object("mug", r, h, false, rng);
    // The body's axis: canonicalize centres the bounds (body's −x side to handle's +x side), so
    // the body's leftmost vertex (the 64-gon has one at 180°) is at axis − r.
    const double axis_x = mug.mesh.bounds().min.x() + r;
    const auto pts = with_noise(surface_samples(mug.mesh, 4000, m.seed), 0.0005, m.seed + 1);
    const Decomposition d = decompose(pts);
    ASSERT_EQ(d.parts.size(), 2u);
    const Primitive& body = d.parts[0].primitive;
    ASSERT_EQ(body.type, PrimitiveType::cylinder);
    // Within 2 mm of the true radius and height: the handle did not inflate the body.
    EXPECT_NEAR(body.size.x() / 2, r, 0.002);
    EXPECT_NEAR(body.size.z(), h, 0.002);
    EXPECT_LT(angle_to_z_deg(body), 2.0);
    const Eigen::Vector3d c = body.T_frame_primitive.translation();
    EXPECT_NEAR(c.x(), axis_x, 0.002);
    EXPECT_NEAR(c.y(), 0.0, 0.002);
    EXPECT_NEAR(c.z(), h / 2, 0.002);
    // The handle: its half circle (radius 0.32 h about x = r − 0.064 h from the axis, at
    // mid-height) sticks out of the body at +x by up to 0.8 × 0.32 h + tube ≈ 3 cm.
    const Primitive& handle = d.parts[1].primitive;
    const Eigen::Vector3d hc = handle.T_frame_primitive.translation();
    EXPECT_GT(hc.x() - axis_x, r) << to_string(handle.type) << " at " << hc.transpose();
    EXPECT_LT(hc.x() - axis_x, r + 0.8 * 0.32 * h + 0.01);
    EXPECT_NEAR(hc.y(), 0.0, 0.005);
    EXPECT_NEAR(hc.z(), h / 2, 0.01);
    EXPECT_GT(d.parts[1].point_indices.size(), 100u);  // about 8 % of the area is handle
    EXPECT_GT(d.coverage, 0.97);
    EXPECT_LT(d.rms_m, 0.003);
    EXPECT_EQ(d.points, pts.size());
    std::size_t assigned = 0;
    for (const auto& part : d.parts) assigned += part.point_indices.size();
    EXPECT_EQ(assigned, d.explained);
  }
}

TEST(Decompose, ABoxIsOneBox) {
  sim::Random rng(1);
  const Eigen::Vector3d size(0.16, 0.06, 0.21);  // a cracker box
  const sim::ObjectModel box = sim::make_box_object("box", size, false, rng);
  const Decomposition d = decompose(with_noise(surface_samples(box.mesh, 4000, 2), 0.001, 5));
  ASSERT_EQ(d.parts.size(), 1u) << "second part: "
                                << (d.parts.size() > 1 ? to_string(d.parts[1].primitive.type) : "");
  const Primitive& p = d.parts[0].primitive;
  ASSERT_EQ(p.type, PrimitiveType::box);
  // Axis-aligned mesh: match each fitted edge to the world axis it runs along.
  for (int k = 0; k < 3; ++k) {
    const Eigen::Index axis = [&] {
      Eigen::Index i = 0;
      p.T_frame_primitive.linear().col(k).cwiseAbs().maxCoeff(&i);
      return i;
    }();
    EXPECT_NEAR(p.size[k], size[axis], 0.002) << "edge " << k;
  }
  EXPECT_GT(d.coverage, 0.999);
  EXPECT_EQ(d.status, DecompositionStatus::complete);
}

TEST(Decompose, ACanIsOneCylinder) {
  sim::Random rng(2);
  const double r = 0.033, h = 0.12;
  const sim::ObjectModel can = sim::make_can_object("can", r, h, false, rng);
  const Decomposition d = decompose(with_noise(surface_samples(can.mesh, 4000, 6), 0.001, 7));
  ASSERT_EQ(d.parts.size(), 1u);
  const Primitive& p = d.parts[0].primitive;
  ASSERT_EQ(p.type, PrimitiveType::cylinder);
  EXPECT_NEAR(p.size.x() / 2, r, 0.002);
  EXPECT_NEAR(p.size.z(), h, 0.002);
  EXPECT_LT(angle_to_z_deg(p), 1.0);
  EXPECT_GT(d.coverage, 0.999);
}

// Points on the surface of the union of two axis-aligned boxes: each box's faces sampled
// uniformly, minus the points inside the other box.
std::vector<Eigen::Vector3d> union_of_boxes(const Eigen::Vector3d (&lo)[2],
                                            const Eigen::Vector3d (&hi)[2], int n) {
  sim::Random rng(9);
  std::vector<Eigen::Vector3d> pts;
  for (int b = 0; b < 2; ++b) {
    const Eigen::Vector3d s = hi[b] - lo[b];
    const double area[3] = {s.y() * s.z(), s.x() * s.z(), s.x() * s.y()};
    const double total = 2 * (area[0] + area[1] + area[2]);
    for (int k = 0; k < n; ++k) {
      double pick = rng.uniform() * total / 2;
      int f = 0;
      while (f < 2 && pick > area[f]) pick -= area[f++];
      Eigen::Vector3d q(rng.uniform(lo[b].x(), hi[b].x()), rng.uniform(lo[b].y(), hi[b].y()),
                        rng.uniform(lo[b].z(), hi[b].z()));
      q[f] = rng.uniform() < 0.5 ? lo[b][f] : hi[b][f];
      const int other = 1 - b;
      const bool inside =
          (q.array() > lo[other].array()).all() && (q.array() < hi[other].array()).all();
      if (!inside) pts.push_back(q);
    }
  }
  return pts;
}

TEST(Decompose, ATOfTwoBoxesIsTwoBoxes) {
  // A post 5 × 5 × 15 cm under a bar 20 × 5 × 5 cm (a T): two boxes of those sizes. The T's
  // bounding box holds the post's sides deep inside, so the T is cut (minimum-volume cut, at
  // the bar's underside) before each half gets its box. The post has no top face (the bar
  // covers it): fit_box puts that face at the mean of the walls' last surface_band_m (6 mm),
  // 3 mm short, below a cut that lies under the lowest noisy point of the bar's underside
  // (≈ 3σ = 1.5 mm below it); the bar's box takes that stub. Hence 6 mm on the heights.
  const Eigen::Vector3d lo[2] = {{-0.025, -0.025, 0.0}, {-0.1, -0.025, 0.15}};
  const Eigen::Vector3d hi[2] = {{0.025, 0.025, 0.15}, {0.1, 0.025, 0.2}};
  const Decomposition d = decompose(with_noise(union_of_boxes(lo, hi, 3000), 0.0005, 3));
  ASSERT_EQ(d.parts.size(), 2u);
  bool seen[2] = {false, false};
  for (const auto& part : d.parts) {
    ASSERT_EQ(part.primitive.type, PrimitiveType::box);
    const Eigen::Vector3d c = part.primitive.T_frame_primitive.translation();
    const int which = c.z() > 0.15 ? 1 : 0;
    seen[which] = true;
    EXPECT_LT((c - 0.5 * (lo[which] + hi[which])).norm(), 0.004) << "part at " << c.transpose();
    // Sizes along world axes: |R| · size is the axis-aligned extent of an axis-aligned box.
    const Eigen::Vector3d extent =
        part.primitive.T_frame_primitive.linear().cwiseAbs() * part.primitive.size;
    const Eigen::Vector3d truth = hi[which] - lo[which];
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(extent[k], truth[k], k == 2 ? 0.006 : 0.002) << "box " << which << " axis " << k;
    }
  }
  EXPECT_TRUE(seen[0] && seen[1]);
  EXPECT_GT(d.coverage, 0.98);
}

TEST(Decompose, AtMostMaxPrimitives) {
  sim::Random rng(7);
  const sim::ObjectModel mug = sim::make_mug_object("mug", 0.041, 0.095, false, rng);
  const Decomposition d = decompose(surface_samples(mug.mesh, 3000, 3), {.max_primitives = 1});
  ASSERT_EQ(d.parts.size(), 1u);
  EXPECT_EQ(d.status, DecompositionStatus::primitive_limit);  // the handle is left
  EXPECT_LT(d.coverage, 0.97);
  EXPECT_EQ(d.parts[0].primitive.type, PrimitiveType::cylinder);
}

TEST(Decompose, BadInputsSayWhy) {
  sim::Random rng(1);
  auto pts = surface_samples(sim::make_box_object("b", {0.1, 0.1, 0.1}, false, rng).mesh, 500, 1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // Non-finite points are skipped and counted.
  auto with_nan = pts;
  with_nan.push_back(Eigen::Vector3d(nan, 0, 0));
  with_nan.push_back(Eigen::Vector3d(0, std::numeric_limits<double>::infinity(), 0));
  const Decomposition d = decompose(with_nan);
  EXPECT_EQ(d.non_finite, 2u);
  EXPECT_EQ(d.points, pts.size());
  EXPECT_THROW_WITH(decompose({}), std::invalid_argument, "wsm::grasp::decompose");
  EXPECT_THROW_WITH(decompose(std::vector<Eigen::Vector3d>(5, Eigen::Vector3d::Zero())),
                    std::invalid_argument, "5 finite points");
  EXPECT_THROW_WITH(decompose(std::vector<Eigen::Vector3d>(100, Eigen::Vector3d(nan, nan, nan))),
                    std::invalid_argument, "0 finite points");
  std::vector<Eigen::Vector3d> line;
  for (int k = 0; k < 100; ++k) line.emplace_back(0.001 * k, 0, 0);
  EXPECT_THROW_WITH(decompose(line), std::invalid_argument, "no primitive fits");
  EXPECT_THROW_WITH(decompose(pts, {.max_primitives = 0}), std::invalid_argument,
                    "max_primitives=0");
  EXPECT_THROW_WITH(decompose(pts, {.inlier_distance_m = nan}), std::invalid_argument,
                    "inlier_distance_m=nan");
  EXPECT_THROW_WITH(decompose(pts, {.cluster_tolerance_m = -1}), std::invalid_argument,
                    "cluster_tolerance_m=-1");
  EXPECT_THROW_WITH(decompose(pts, {.min_part_fraction = 2}), std::invalid_argument,
                    "min_part_fraction=2");
  EXPECT_THROW_WITH(decompose(pts, {.robust_iterations = -1}), std::invalid_argument,
                    "robust_iterations=-1");
  EXPECT_THROW_WITH(decompose(pts, {.max_fit_points = 5}), std::invalid_argument,
                    "max_fit_points=5");
  EXPECT_THROW_WITH(decompose(pts, {.split_volume_ratio = -0.5}), std::invalid_argument,
                    "split_volume_ratio=-0.5");
}

}  // namespace
}  // namespace wsm::grasp
