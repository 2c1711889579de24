// SPDX-License-Identifier: BSD-3-Clause
// Upright bounding volumes of table clusters (seed 002 §IV-B) against objects of known size
// seen from one side: the points are the analytically visible part of a box, a cylinder or a
// sphere standing on a tilted table (faces whose outward normal faces the camera; a convex
// object does not occlude itself), with 0.5 mm of noise. The volume must be the right type,
// hold ≥ 99 % of the true object's whole surface (the unseen back too) within 2 mm, and have
// the true size within a few mm: the noise grows a volume that holds every point by the
// points' extreme noise, about 3.5σ ≈ 1.8 mm per side for ~1000 points near a face.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <functional>
#include <limits>

#include "support/test_support.h"
#include "wsm/grasp/cluster_volume.h"
#include "wsm/sim/random.h"

namespace wsm::grasp {
namespace {

// A tilted table: normal 10° off world z, through (0.3, −0.2, 0.74). The object frame stands
// on it (z along the normal) at yaw `yaw` about the normal.
struct Table {
  core::Plane plane;
  core::Pose T_world_table = core::Pose::Identity();
};

Table tilted_table(double yaw) {
  Table t;
  const Eigen::Matrix3d tilt =
      Eigen::AngleAxisd(10 * M_PI / 180, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  t.T_world_table.linear() =
      tilt * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  t.T_world_table.translation() = Eigen::Vector3d(0.3, -0.2, 0.74);
  t.plane = core::Plane::from_point_normal(t.T_world_table.translation(),
                                           t.T_world_table.linear().col(2));
  return t;
}

// A surface sample in the object's table frame: point and outward normal.
using SurfaceSampler = std::function<std::pair<Eigen::Vector3d, Eigen::Vector3d>(sim::Random&)>;

SurfaceSampler box_surface(const Eigen::Vector3d& size) {
  return [size](sim::Random& rng) {
    const double area[3] = {size.y() * size.z(), size.x() * size.z(), size.x() * size.y()};
    double pick = rng.uniform() * (area[0] + area[1] + area[2]);
    int f = 0;
    while (f < 2 && pick > area[f]) pick -= area[f++];
    Eigen::Vector3d q(rng.uniform(-0.5, 0.5) * size.x(), rng.uniform(-0.5, 0.5) * size.y(),
                      rng.uniform(0, 1) * size.z());
    const double sign = rng.uniform() < 0.5 ? -1 : 1;
    q[f] = f == 2 ? (sign > 0 ? size.z() : 0.0) : sign * size[f] / 2;
    return std::pair{q, Eigen::Vector3d(Eigen::Vector3d::Unit(f) * sign)};
  };
}

SurfaceSampler cylinder_surface(double r, double h) {
  return [r, h](sim::Random& rng) {
    const double side = 2 * M_PI * r * h, cap = M_PI * r * r;
    const double a = rng.uniform(0, 2 * M_PI);
    if (rng.uniform() * (side + 2 * cap) < side) {
      const Eigen::Vector3d n(std::cos(a), std::sin(a), 0);
      return std::pair{Eigen::Vector3d(r * n.x(), r * n.y(), rng.uniform(0, h)), n};
    }
    const double rr = r * std::sqrt(rng.uniform());
    const bool top = rng.uniform() < 0.5;
    return std::pair{Eigen::Vector3d(rr * std::cos(a), rr * std::sin(a), top ? h : 0.0),
                     Eigen::Vector3d(0, 0, top ? 1.0 : -1.0)};
  };
}

SurfaceSampler sphere_surface(double r) {
  return [r](sim::Random& rng) {
    const Eigen::Vector3d n =
        Eigen::Vector3d(rng.normal(), rng.normal(), rng.normal()).normalized();
    return std::pair<Eigen::Vector3d, Eigen::Vector3d>(Eigen::Vector3d(0, 0, r) + r * n, n);
  };
}

// `n` visible points: samples whose outward normal faces the camera (at `camera` in the table
// frame), the bottom (on the table) never; noise σ along each world axis.
std::vector<Eigen::Vector3d> visible_points(const SurfaceSampler& surface, const Table& table,
                                            const Eigen::Vector3d& camera, int n, double sigma,
                                            std::uint64_t seed) {
  sim::Random rng(seed);
  std::vector<Eigen::Vector3d> pts;
  while (static_cast<int>(pts.size()) < n) {
    const auto [q, normal] = surface(rng);
    if (q.z() < 1e-9 || normal.dot(camera - q) <= 0) continue;
    pts.push_back(table.T_world_table * q + Eigen::Vector3d(rng.normal(0, sigma),
                                                            rng.normal(0, sigma),
                                                            rng.normal(0, sigma)));
  }
  return pts;
}

// The fraction of the whole true surface (bottom and back included) within `tol` of the volume
// or inside it.
double contained_fraction(const Primitive& volume, const SurfaceSampler& surface,
                          const Table& table, double tol) {
  sim::Random rng(99);
  int inside = 0;
  const int n = 5000;
  for (int k = 0; k < n; ++k) {
    if (signed_distance(volume, table.T_world_table * surface(rng).first) <= tol) ++inside;
  }
  return static_cast<double>(inside) / n;
}

testing::AssertionResult holds_all(const Primitive& volume,
                                   const std::vector<Eigen::Vector3d>& pts) {
  for (const auto& p : pts) {
    const double d = signed_distance(volume, p);
    if (d > 1e-9)
      return testing::AssertionFailure()
             << to_string(volume.type) << " leaves a point " << d << " m outside";
  }
  return testing::AssertionSuccess();
}

// The box's footprint extents along the table frame's x and y (the true box's edges).
Eigen::Vector2d footprint_along_table(const Primitive& box, const Table& table) {
  const double along_x =
      std::abs(box.T_frame_primitive.linear().col(0).dot(table.T_world_table.linear().col(0)));
  return along_x > 0.7 ? Eigen::Vector2d(box.size.head<2>())
                       : Eigen::Vector2d(box.size.y(), box.size.x());
}

const Eigen::Vector3d kCameraAbove(-0.5, -0.4, 0.45);  // in front, looking down on the top at ~35°
const double kSigma = 0.0005;

// A camera at `azimuth_deg` around the object (table frame), 0.65 m out, at `height` m.
Eigen::Vector3d camera_at(double azimuth_deg, double height) {
  const double a = azimuth_deg * M_PI / 180;
  return Eigen::Vector3d(0.65 * std::cos(a), 0.65 * std::sin(a), height);
}

TEST(ClusterVolume, ABoxSeenFromAboveIsItsBox) {
  const Table table = tilted_table(0.4);
  const Eigen::Vector3d size(0.16, 0.06, 0.21);
  for (const double azimuth : {0.0, 60.0, 135.0, 250.0}) {
    SCOPED_TRACE("camera azimuth " + std::to_string(azimuth));
    const auto pts =
        visible_points(box_surface(size), table, camera_at(azimuth, 0.45), 2000, kSigma, 1);
    const ClusterVolume v = fit_cluster_volume(pts, table.plane);
    ASSERT_EQ(v.best().type, PrimitiveType::box);
    const Primitive& box = v.best();
    EXPECT_TRUE(holds_all(box, pts));
    EXPECT_GE(contained_fraction(box, box_surface(size), table, 0.002), 0.99);
    // Upright: z along the table normal; x and y along the box's edges (either order).
    EXPECT_GT(box.T_frame_primitive.linear().col(2).dot(table.plane.normal),
              std::cos(0.1 * M_PI / 180));
    const Eigen::Vector2d footprint = footprint_along_table(box, table);
    EXPECT_NEAR(footprint.x(), size.x(), 0.004);
    EXPECT_NEAR(footprint.y(), size.y(), 0.004);
    EXPECT_NEAR(box.size.z(), size.z(), 0.003);
    EXPECT_NEAR(v.height_m, size.z(), 0.003);
    const Eigen::Matrix3d R = box.T_frame_primitive.linear();
    EXPECT_GT(std::max(std::abs(R.col(0).dot(table.T_world_table.linear().col(0))),
                       std::abs(R.col(1).dot(table.T_world_table.linear().col(0)))),
              std::cos(2 * M_PI / 180));
  }
}

TEST(ClusterVolume, ABoxSeenFromTheSideBelowItsTopStillGetsItsFootprint) {
  // A camera below the top, off the faces' normals, sees two side faces only: an L-shaped
  // footprint whose minimum-area rectangle is the whole box's.
  const Table table = tilted_table(0.5);
  const Eigen::Vector3d size(0.1, 0.08, 0.15);
  for (const double azimuth : {25.0, 110.0, 215.0, 300.0}) {
    SCOPED_TRACE("camera azimuth " + std::to_string(azimuth));
    const auto pts =
        visible_points(box_surface(size), table, camera_at(azimuth, 0.08), 2000, kSigma, 2);
    const ClusterVolume v = fit_cluster_volume(pts, table.plane);
    ASSERT_EQ(v.best().type, PrimitiveType::box);
    EXPECT_TRUE(holds_all(v.best(), pts));
    EXPECT_GE(contained_fraction(v.best(), box_surface(size), table, 0.002), 0.99);
    const Eigen::Vector2d footprint = footprint_along_table(v.best(), table);
    EXPECT_NEAR(footprint.x(), size.x(), 0.004);
    EXPECT_NEAR(footprint.y(), size.y(), 0.004);
  }
}

TEST(ClusterVolume, ACanSeenFromOneSideIsItsCylinder) {
  const Table table = tilted_table(0.0);
  const double r = 0.034, h = 0.10;
  for (const Eigen::Vector3d& camera : {kCameraAbove, Eigen::Vector3d(-0.6, 0.1, 0.05)}) {
    // Above: the top and the front half of the side; low: only the front half of the side,
    // whose arc alone must give the back of the can.
    const auto pts = visible_points(cylinder_surface(r, h), table, camera, 2000, kSigma, 3);
    const ClusterVolume v = fit_cluster_volume(pts, table.plane);
    ASSERT_EQ(v.best().type, PrimitiveType::cylinder) << "camera " << camera.transpose();
    const Primitive& c = v.best();
    EXPECT_TRUE(holds_all(c, pts));
    EXPECT_GE(contained_fraction(c, cylinder_surface(r, h), table, 0.002), 0.99)
        << "camera " << camera.transpose();
    EXPECT_NEAR(c.size.x() / 2, r, 0.003) << "camera " << camera.transpose();
    EXPECT_NEAR(c.size.z(), h, 0.003);
    // The axis through the true centre, along the normal.
    const Eigen::Vector3d centre_table =
        table.T_world_table.inverse() * c.T_frame_primitive.translation();
    EXPECT_LT(centre_table.head<2>().norm(), 0.003) << "camera " << camera.transpose();
    EXPECT_GT(c.T_frame_primitive.linear().col(2).dot(table.plane.normal),
              std::cos(0.1 * M_PI / 180));
  }
}

TEST(ClusterVolume, ABallIsItsSphere) {
  const Table table = tilted_table(0.0);
  const double r = 0.035;
  const auto pts = visible_points(sphere_surface(r), table, kCameraAbove, 2000, kSigma, 4);
  const ClusterVolume v = fit_cluster_volume(pts, table.plane);
  ASSERT_EQ(v.best().type, PrimitiveType::sphere);
  EXPECT_TRUE(holds_all(v.best(), pts));
  EXPECT_GE(contained_fraction(v.best(), sphere_surface(r), table, 0.002), 0.99);
  EXPECT_NEAR(v.best().size.x() / 2, r, 0.003);
  EXPECT_EQ(v.volumes.size(), 3u);
}

TEST(ClusterVolume, EveryCandidateHoldsThePoints) {
  const Table table = tilted_table(0.2);
  const auto pts =
      visible_points(cylinder_surface(0.04, 0.12), table, kCameraAbove, 1000, kSigma, 5);
  const ClusterVolume v = fit_cluster_volume(pts, table.plane);
  ASSERT_EQ(v.volumes.size(), 3u);
  for (const Primitive& p : v.volumes) {
    EXPECT_TRUE(holds_all(p, pts));
    EXPECT_EQ(p.points, pts.size());
  }
  ASSERT_EQ(v.surfaces.size(), v.volumes.size());
  for (const Primitive& p : v.surfaces) {
    EXPECT_TRUE(p.size.allFinite() && p.size.minCoeff() > 0) << p.size.transpose();
  }
  // A sheet on the table (2 mm high, seen from above) and ten points: finite surfaces with a
  // body, never of zero or negative size.
  for (const auto& few :
       {visible_points(box_surface({0.2, 0.15, 0.002}), table, kCameraAbove, 500, kSigma, 6),
        visible_points(box_surface({0.05, 0.05, 0.05}), table, kCameraAbove, 10, kSigma, 7)}) {
    const ClusterVolume w = fit_cluster_volume(few, table.plane);
    ASSERT_EQ(w.surfaces.size(), w.volumes.size());
    for (const Primitive& p : w.surfaces) {
      EXPECT_TRUE(p.size.allFinite() && p.size.minCoeff() > 0)
          << to_string(p.type) << " " << p.size.transpose();
      EXPECT_TRUE(p.T_frame_primitive.matrix().allFinite());
    }
  }
  for (std::size_t k = 1; k < v.volumes.size(); ++k) {
    if (v.volumes[k].type != PrimitiveType::box && v.volumes[0].type != PrimitiveType::box) {
      EXPECT_LE(v.volumes[0].rms_m, v.volumes[k].rms_m);
    }
  }
}

// The surfaces, under 1 mm of noise (a structured-light sensor at a metre): where the volumes
// grow by the noise's extremes (3-9 mm across), each surface must lie on the true object — its
// size within 2 mm of the truth along every axis, seen or not (1.4 mm the worst over four sets
// of seeds), its centre within 2 mm of the true centre — sit inside its volume, and keep the
// volume's type and order.
TEST(ClusterVolume, SurfacesLieOnTheTrueObjectWhereTheVolumesGrowByTheNoise) {
  const double sigma = 0.001;
  struct Case {
    const char* what;
    SurfaceSampler surface;
    PrimitiveType type;
    Eigen::Vector3d size;
    Eigen::Vector3d camera;
    double yaw;
  };
  const std::vector<Case> cases{
      {"box from above",
       box_surface({0.16, 0.06, 0.21}),
       PrimitiveType::box,
       {0.16, 0.06, 0.21},
       camera_at(60, 0.45),
       0.4},
      {"box from the side",
       box_surface({0.1, 0.08, 0.15}),
       PrimitiveType::box,
       {0.1, 0.08, 0.15},
       camera_at(25, 0.08),
       0.5},
      {"can from above",
       cylinder_surface(0.034, 0.1),
       PrimitiveType::cylinder,
       {0.068, 0.068, 0.1},
       kCameraAbove,
       0.0},
      {"can from the side",
       cylinder_surface(0.034, 0.1),
       PrimitiveType::cylinder,
       {0.068, 0.068, 0.1},
       Eigen::Vector3d(-0.6, 0.1, 0.05),
       0.0},
      {"ball", sphere_surface(0.035), PrimitiveType::sphere, {0.07, 0.07, 0.07}, kCameraAbove, 0.0},
  };
  std::uint64_t seed = 20;
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    const Table table = tilted_table(c.yaw);
    const auto pts = visible_points(c.surface, table, c.camera, 3000, sigma, ++seed);
    const ClusterVolume v = fit_cluster_volume(pts, table.plane);
    ASSERT_EQ(v.surfaces.size(), v.volumes.size());
    ASSERT_EQ(v.best().type, c.type);
    for (std::size_t k = 0; k < v.volumes.size(); ++k) {
      EXPECT_EQ(v.surfaces[k].type, v.volumes[k].type);
      EXPECT_TRUE((v.surfaces[k].size.array() <= v.volumes[k].size.array() + 1e-9).all());
    }
    const Primitive& s = v.best_surface();
    Eigen::Vector3d got = s.size;
    if (c.type == PrimitiveType::box) {
      got.head<2>() = footprint_along_table(s, table);
      const Eigen::Vector3d grown(footprint_along_table(v.best(), table).x(),
                                  footprint_along_table(v.best(), table).y(), v.best().size.z());
      EXPECT_GT((grown - c.size).maxCoeff(), 0.003) << "the volume " << grown.transpose();
    } else {
      EXPECT_GT(v.best().size.x() - c.size.x(), 0.003)
          << "the volume " << v.best().size.transpose();
    }
    for (int a = 0; a < 3; ++a)
      EXPECT_NEAR(got[a], c.size[a], 0.002) << "axis " << a << ": " << got.transpose();
    // Sitting on the true object: its centre on the true centre.
    Eigen::Vector3d centre = table.T_world_table.inverse() * s.T_frame_primitive.translation();
    EXPECT_LT((centre - Eigen::Vector3d(0, 0, c.size.z() / 2)).norm(), 0.002)
        << "centre " << centre.transpose();
    EXPECT_LT(s.rms_m, 3 * sigma);
    std::printf("%s: surface %s, volume %s (mm)\n", c.what,
                testing::PrintToString((got * 1000).transpose().eval()).c_str(),
                testing::PrintToString((v.best().size * 1000).transpose().eval()).c_str());
  }
}

TEST(ClusterVolume, BadInputsSayWhy) {
  const Table table = tilted_table(0.0);
  auto pts = visible_points(box_surface({0.1, 0.1, 0.1}), table, kCameraAbove, 200, kSigma, 6);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto with_nan = pts;
  with_nan.push_back(Eigen::Vector3d(nan, 0, 0));
  EXPECT_EQ(fit_cluster_volume(with_nan, table.plane).non_finite, 1u);
  const char* where = "wsm::grasp::fit_cluster_volume";
  EXPECT_THROW_WITH(fit_cluster_volume({}, table.plane), std::invalid_argument, where);
  EXPECT_THROW_WITH(
      fit_cluster_volume(std::vector<Eigen::Vector3d>(pts.begin(), pts.begin() + 5), table.plane),
      std::invalid_argument, "5 finite points");
  core::Plane bad = table.plane;
  bad.normal = Eigen::Vector3d::Zero();
  EXPECT_THROW_WITH(fit_cluster_volume(pts, bad), std::invalid_argument, "table normal");
  bad.normal = Eigen::Vector3d(nan, 0, 1);
  EXPECT_THROW_WITH(fit_cluster_volume(pts, bad), std::invalid_argument, "table normal");
  bad = table.plane;
  bad.offset = std::numeric_limits<double>::infinity();
  EXPECT_THROW_WITH(fit_cluster_volume(pts, bad), std::invalid_argument, "offset=inf");
  // The normal pointing down, away from the objects.
  core::Plane flipped = table.plane;
  flipped.normal = -flipped.normal;
  flipped.offset = -flipped.offset;
  EXPECT_THROW_WITH(fit_cluster_volume(pts, flipped), std::invalid_argument, "must point up");
  // Points on the table, not above it.
  std::vector<Eigen::Vector3d> flat;
  for (int k = 0; k < 50; ++k)
    flat.push_back(table.T_world_table * Eigen::Vector3d(0.001 * k, 0.002 * (k % 7), 0));
  EXPECT_THROW_WITH(fit_cluster_volume(flat, table.plane), std::invalid_argument,
                    "below the table or on it");
  EXPECT_THROW_WITH(fit_cluster_volume(pts, table.plane, {.box_preference = 0}),
                    std::invalid_argument, "box_preference=0");
  EXPECT_THROW_WITH(fit_cluster_volume(pts, table.plane, {.top_band_m = nan}),
                    std::invalid_argument, "top_band_m=nan");
  EXPECT_THROW_WITH(fit_cluster_volume(pts, table.plane, {.max_fit_points = 3}),
                    std::invalid_argument, "max_fit_points=3");
  // Tiny: exactly min_points points still give a volume that holds them.
  const std::vector<Eigen::Vector3d> ten(pts.begin(), pts.begin() + 10);
  EXPECT_TRUE(holds_all(fit_cluster_volume(ten, table.plane).best(), ten));
  // One point repeated above the table: a box without footprint, up to it.
  const std::vector<Eigen::Vector3d> same(20,
                                          table.T_world_table * Eigen::Vector3d(0.01, 0.02, 0.05));
  const ClusterVolume one = fit_cluster_volume(same, table.plane);
  ASSERT_EQ(one.volumes.size(), 1u);
  EXPECT_NEAR(one.best().size.z(), 0.05, 1e-9);
  EXPECT_NEAR(one.best().size.head<2>().norm(), 0.0, 1e-9);
  // A vertical line of points: the box (no footprint area), no cylinder or sphere.
  std::vector<Eigen::Vector3d> pole;
  for (int k = 1; k <= 50; ++k)
    pole.push_back(table.T_world_table * Eigen::Vector3d(0, 0, 0.002 * k));
  const ClusterVolume v = fit_cluster_volume(pole, table.plane);
  ASSERT_EQ(v.volumes.size(), 1u);
  EXPECT_EQ(v.best().type, PrimitiveType::box);
  EXPECT_NEAR(v.best().size.z(), 0.1, 1e-9);
}

}  // namespace
}  // namespace wsm::grasp
