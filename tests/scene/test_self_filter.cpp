// SPDX-License-Identifier: BSD-3-Clause
// The self filter's rules on an analytic case (a cube in front of a wall, depths set by hand),
// bad inputs and tiny images.
#include <cmath>
#include <limits>
#include <vector>

#include "support/test_support.h"
#include "wsm/core/mesh_primitives.h"
#include "wsm/scene/self_filter.h"

namespace wsm::scene {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// 160 x 120 pixels, f = 100 px: a 10 cm cube centred 1 m ahead covers the pixels whose ray
// (a, b, 1) has max(|a|, |b|) <= 0.05 / 0.95, i.e. |u - 79.5| <= 5.26 and |v - 59.5| <= 5.26:
// columns 75..84 and rows 55..64, 10 x 10 pixels. Its front face is at z = 0.95 and, for
// max(|a|, |b|) <= 0.05 / 1.05 (|u - 79.5| <= 4.76: all of them), its back at 1.05.
const core::PinholeCamera kCam{100, 100, 79.5, 59.5, 160, 120, 0.05, 20.0};

core::Pose at(const Eigen::Vector3d& t) {
  core::Pose p = core::Pose::Identity();
  p.translation() = t;
  return p;
}

// tol(near) with the default parameters: 0.01 + 0.005 · 0.95² = 0.0145125 m at the front face.
constexpr double kTolFront = 0.01 + 0.005 * 0.95 * 0.95;

PixelLabel label_at(const SelfFilterResult& r, int u, int v) {
  return static_cast<PixelLabel>(r.labels.at(u, v));
}

struct CubeScene {
  render::Renderer renderer;
  render::MeshId cube = renderer.add_mesh(core::make_box({0.1, 0.1, 0.1}));
  std::vector<MaskBody> bodies{{MaskBody::Kind::object, 7, at({0, 0, 1.0}), cube}};
  core::ImageF32 depth = core::ImageF32(160, 120, 1, 2.0f);  // a wall 2 m ahead
};

TEST(SelfFilter, LabelsFollowTheBodysIntervalOnEachRay) {
  CubeScene s;
  // Inside the silhouette: the front face (explained), just within and just beyond the
  // tolerance in front of it, the back face, just beyond far + tol, an occluder, no measurement.
  s.depth.at(80, 60) = 0.95f;
  s.depth.at(81, 60) = static_cast<float>(0.95 - kTolFront + 1e-4);
  s.depth.at(82, 60) = static_cast<float>(0.95 - kTolFront - 1e-3);
  s.depth.at(83, 60) = 1.05f;
  s.depth.at(84, 60) = static_cast<float>(1.05 + 0.01 + 0.005 * 0.95 * 0.95 + 1e-3);
  s.depth.at(80, 61) = 0.5f;
  s.depth.at(81, 61) = kNaN;
  // Outside, next to the silhouette: at the cube's depth (padding explains it) and 1 px farther
  // out (beyond the padding).
  s.depth.at(85, 62) = 0.96f;
  s.depth.at(86, 62) = 0.96f;
  SelfFilter filter(s.renderer);
  const SelfFilterResult r = filter.filter(s.depth, kCam, core::Pose::Identity(), s.bodies);
  EXPECT_EQ(label_at(r, 80, 60), PixelLabel::object);
  EXPECT_EQ(label_at(r, 81, 60), PixelLabel::object);
  EXPECT_EQ(label_at(r, 82, 60), PixelLabel::kept);
  EXPECT_EQ(label_at(r, 83, 60), PixelLabel::object);
  EXPECT_EQ(label_at(r, 84, 60), PixelLabel::shadow);
  EXPECT_EQ(label_at(r, 80, 61), PixelLabel::kept);
  EXPECT_EQ(label_at(r, 81, 61), PixelLabel::invalid);
  EXPECT_EQ(label_at(r, 85, 62), PixelLabel::object);
  EXPECT_EQ(label_at(r, 86, 62), PixelLabel::kept);
  EXPECT_EQ(label_at(r, 10, 10), PixelLabel::kept);  // the wall, away from the cube
  // Free depth: the cube's back for explained silhouette pixels, the measurement otherwise.
  EXPECT_NEAR(r.free_depth.at(80, 60), 1.05f, 1e-4f);
  EXPECT_FLOAT_EQ(r.free_depth.at(82, 60), s.depth.at(82, 60));
  EXPECT_FLOAT_EQ(r.free_depth.at(84, 60), s.depth.at(84, 60));
  EXPECT_FLOAT_EQ(r.free_depth.at(80, 61), 0.5f);
  EXPECT_TRUE(std::isnan(r.free_depth.at(81, 61)));
  EXPECT_FLOAT_EQ(r.free_depth.at(85, 62), 0.96f);
  EXPECT_FLOAT_EQ(r.free_depth.at(10, 10), 2.0f);
  // keep mirrors the label image.
  for (std::size_t i = 0; i < r.keep.size(); ++i) {
    ASSERT_EQ(r.keep[i], r.labels.data[i] == static_cast<std::uint8_t>(PixelLabel::kept) ? 1 : 0);
  }
  // The check: 100 rendered pixels, 99 measured; explained 3, occluded 2 (82,60 and 80,61),
  // see-through the other 94 (the wall behind). Free inside, beyond 0.95 + max(tol, 0.05) =
  // 1.0: the 94 and the back-face measurement (83,60). The cube is not where the model says.
  ASSERT_EQ(r.bodies.size(), 1u);
  const BodyCheck& c = r.bodies[0];
  EXPECT_EQ(c.id, 7u);
  EXPECT_EQ(c.kind, MaskBody::Kind::object);
  EXPECT_EQ(c.rendered_px, 100u);
  EXPECT_EQ(c.measured_px, 99u);
  EXPECT_EQ(c.explained_px, 3u);
  EXPECT_EQ(c.occluded_px, 2u);
  EXPECT_EQ(c.see_through_px, 94u);
  EXPECT_EQ(c.padded_px, 1u);
  EXPECT_EQ(c.free_inside_px, 95u);
  EXPECT_NEAR(c.free_inside_share, 95.0 / 97.0, 1e-12);
  EXPECT_FALSE(c.consistent);
  EXPECT_EQ(r.counts.invalid, 1u);
  EXPECT_EQ(r.counts.object, 4u);
  EXPECT_EQ(r.counts.shadow, 94u);
  EXPECT_EQ(r.counts.kept, 160u * 120u - 99u);
  EXPECT_EQ(r.counts.robot + r.counts.plane, 0u);
  EXPECT_GE(r.timing.total_ms, r.timing.render_ms);
}

TEST(SelfFilter, AMeasuredBodyIsConsistentAndRobotLinksAreLabelledRobot) {
  CubeScene s;
  s.bodies[0].kind = MaskBody::Kind::robot;
  for (int v = 55; v <= 64; ++v) {
    for (int u = 75; u <= 84; ++u) s.depth.at(u, v) = 0.95f;
  }
  SelfFilter filter(s.renderer, {.padding_px = 0});
  const SelfFilterResult r = filter.filter(s.depth, kCam, core::Pose::Identity(), s.bodies);
  EXPECT_EQ(r.counts.robot, 100u);
  EXPECT_EQ(r.counts.object, 0u);
  EXPECT_EQ(r.bodies[0].explained_px, 100u);
  EXPECT_EQ(r.bodies[0].see_through_px, 0u);
  EXPECT_TRUE(r.bodies[0].consistent);
  EXPECT_EQ(to_string(label_at(r, 80, 80)), std::string("kept"));
  EXPECT_EQ(to_string(label_at(r, 80, 60)), std::string("robot"));
}

TEST(SelfFilter, PlaneInliersReplaceTheirPointsUnlessABodyExplainsThem) {
  CubeScene s;
  s.depth.at(80, 60) = 0.95f;  // explained by the cube: stays object
  std::vector<std::uint8_t> inliers(160 * 120, 1);
  SelfFilter filter(s.renderer);
  const SelfFilterResult r =
      filter.filter(s.depth, kCam, core::Pose::Identity(), s.bodies, &inliers);
  EXPECT_EQ(label_at(r, 80, 60), PixelLabel::object);
  EXPECT_EQ(label_at(r, 80, 61), PixelLabel::plane);  // see-through, but a plane inlier
  EXPECT_EQ(label_at(r, 0, 0), PixelLabel::plane);
  EXPECT_EQ(r.counts.plane, 160u * 120u - 1u);
  EXPECT_EQ(r.counts.kept, 0u);
  // The free-space check counts the see-through depths whatever their label.
  EXPECT_EQ(r.bodies[0].see_through_px, 99u);
  EXPECT_FALSE(r.bodies[0].consistent);
}

TEST(SelfFilter, TooFewSeeThroughPixelsAreNoEvidence) {
  CubeScene s;  // 100 see-through (and free inside) pixels of 100 ...
  SelfFilter strict(s.renderer, {.inconsistent_min_px = 101});  // ... fewer than asked for
  EXPECT_TRUE(strict.filter(s.depth, kCam, core::Pose::Identity(), s.bodies).bodies[0].consistent);
  SelfFilter lax(s.renderer, {.inconsistent_min_px = 100});
  EXPECT_FALSE(lax.filter(s.depth, kCam, core::Pose::Identity(), s.bodies).bodies[0].consistent);
}

TEST(SelfFilter, NoBodiesKeepsEveryValidPixel) {
  render::Renderer renderer;
  core::ImageF32 depth(160, 120, 1, 1.5f);
  depth.at(3, 4) = kNaN;
  depth.at(5, 6) = std::numeric_limits<float>::infinity();
  depth.at(7, 8) = -std::numeric_limits<float>::infinity();
  depth.at(9, 10) = 0.0f;
  depth.at(11, 12) = -1.0f;
  SelfFilter filter(renderer);
  const SelfFilterResult r = filter.filter(depth, kCam, core::Pose::Identity(), {});
  EXPECT_EQ(r.counts.invalid, 5u);
  EXPECT_EQ(r.counts.kept, 160u * 120u - 5u);
  EXPECT_TRUE(r.bodies.empty());
  for (std::size_t i = 0; i < depth.data.size(); ++i) {
    const bool valid = std::isfinite(depth.data[i]) && depth.data[i] > 0;
    if (valid) {
      ASSERT_EQ(r.free_depth.data[i], depth.data[i]) << i;
    } else {
      ASSERT_TRUE(std::isnan(r.free_depth.data[i])) << i;
    }
    ASSERT_EQ(r.keep[i], valid ? 1 : 0) << i;
  }
}

TEST(SelfFilter, NonFiniteDepthsInsideASilhouetteAreInvalid) {
  CubeScene s;
  for (int u = 75; u <= 84; ++u) {
    s.depth.at(u, 60) = u % 2 ? kNaN : std::numeric_limits<float>::infinity();
  }
  SelfFilter filter(s.renderer);
  const SelfFilterResult r = filter.filter(s.depth, kCam, core::Pose::Identity(), s.bodies);
  for (int u = 75; u <= 84; ++u) {
    EXPECT_EQ(label_at(r, u, 60), PixelLabel::invalid);
    EXPECT_TRUE(std::isnan(r.free_depth.at(u, 60)));
  }
  EXPECT_EQ(r.bodies[0].measured_px, 90u);
}

TEST(SelfFilter, BadInputsThrowNamingTheArgument) {
  CubeScene s;
  SelfFilter filter(s.renderer);
  const core::Pose I = core::Pose::Identity();
  EXPECT_THROW_WITH(filter.filter(core::ImageF32{}, kCam, I, s.bodies), std::invalid_argument,
                    "depth 0x0");
  EXPECT_THROW_WITH(filter.filter(core::ImageF32(80, 60, 1), kCam, I, s.bodies),
                    std::invalid_argument, "must be 1-channel and match the camera's 160x120");
  EXPECT_THROW_WITH(filter.filter(core::ImageF32(160, 120, 2), kCam, I, s.bodies),
                    std::invalid_argument, "1-channel");
  core::PinholeCamera no_focal = kCam;
  no_focal.fx = 0;
  EXPECT_THROW(filter.filter(s.depth, no_focal, I, s.bodies), std::invalid_argument);
  // Unknown mesh, non-rigid and non-finite poses, a kind out of range, too many bodies.
  std::vector<MaskBody> ghost = s.bodies;
  ghost[0].mesh = s.cube + 99;
  EXPECT_THROW_WITH(filter.filter(s.depth, kCam, I, ghost), std::invalid_argument,
                    "bodies[0].mesh=");
  std::vector<MaskBody> scaled = s.bodies;
  scaled[0].T_world_body.linear() *= 1.1;
  EXPECT_THROW_WITH(filter.filter(s.depth, kCam, I, scaled), std::invalid_argument,
                    "bodies[0].T_world_body is not");
  std::vector<MaskBody> nan_pose = s.bodies;
  nan_pose[0].T_world_body.translation().x() = std::nan("");
  EXPECT_THROW_WITH(filter.filter(s.depth, kCam, I, nan_pose), std::invalid_argument,
                    "not a finite rigid pose");
  core::Pose sheared = I;
  sheared.linear()(0, 1) = 0.2;
  EXPECT_THROW_WITH(filter.filter(s.depth, kCam, sheared, s.bodies), std::invalid_argument,
                    "T_world_camera");
  std::vector<MaskBody> odd = s.bodies;
  odd[0].kind = static_cast<MaskBody::Kind>(7);
  EXPECT_THROW_WITH(filter.filter(s.depth, kCam, I, odd), std::invalid_argument,
                    "bodies[0].kind=7");
  const std::vector<MaskBody> many(256, s.bodies[0]);
  EXPECT_THROW_WITH(filter.filter(s.depth, kCam, I, many), std::invalid_argument, "at most 255");
  const std::vector<std::uint8_t> short_inliers(10, 1);
  EXPECT_THROW_WITH(filter.filter(s.depth, kCam, I, s.bodies, &short_inliers),
                    std::invalid_argument, "plane_inliers has 10 entries");
  // Parameters.
  EXPECT_THROW_WITH(SelfFilter(s.renderer, {.tolerance_m = -1}), std::invalid_argument,
                    "tolerance_m=-1");
  EXPECT_THROW_WITH(SelfFilter(s.renderer, {.tolerance_per_m2 = std::nan("")}),
                    std::invalid_argument, "tolerance_per_m2");
  EXPECT_THROW_WITH(SelfFilter(s.renderer, {.padding_px = 33}), std::invalid_argument,
                    "padding_px=33");
  EXPECT_THROW_WITH(SelfFilter(s.renderer, {.inconsistent_share = 0}), std::invalid_argument,
                    "inconsistent_share=0");
  // The filter still works after the throws.
  EXPECT_EQ(filter.filter(s.depth, kCam, I, s.bodies).bodies[0].rendered_px, 100u);
}

TEST(SelfFilter, TinyImagesWork) {
  render::Renderer renderer;
  const render::MeshId cube = renderer.add_mesh(core::make_box({0.1, 0.1, 0.1}));
  const std::vector<MaskBody> bodies{{MaskBody::Kind::object, 0, at({0, 0, 1.0}), cube}};
  // 1 x 1: the single pixel's ray is the optical axis, through the cube's front face.
  const core::PinholeCamera one{10, 10, 0, 0, 1, 1};
  SelfFilter filter(renderer, {.padding_px = 2});
  const SelfFilterResult r1 =
      filter.filter(core::ImageF32(1, 1, 1, 0.95f), one, core::Pose::Identity(), bodies);
  EXPECT_EQ(label_at(r1, 0, 0), PixelLabel::object);
  EXPECT_NEAR(r1.free_depth.at(0, 0), 1.05f, 1e-4f);
  EXPECT_EQ(r1.bodies[0].rendered_px, 1u);
  EXPECT_TRUE(r1.bodies[0].consistent);  // one see-through pixel would be too few anyway
  // 2 x 2 with f = 10 px: the rays have a, b = ±0.05, inside the front face (0.05 / 0.95 =
  // 0.0526) and beyond the back face (0.05 / 1.05 = 0.0476): every pixel hits the cube, and
  // the ray leaves it through a side face at z = 0.05 / 0.05 = 1.0.
  const core::PinholeCamera two{10, 10, 0.5, 0.5, 2, 2};
  core::ImageF32 d2(2, 2, 1, 0.95f);
  d2.at(1, 1) = 3.0f;  // seen through
  d2.at(0, 1) = kNaN;
  const SelfFilterResult r2 = filter.filter(d2, two, core::Pose::Identity(), bodies);
  EXPECT_EQ(label_at(r2, 0, 0), PixelLabel::object);
  EXPECT_EQ(label_at(r2, 1, 0), PixelLabel::object);
  EXPECT_EQ(label_at(r2, 0, 1), PixelLabel::invalid);
  EXPECT_EQ(label_at(r2, 1, 1), PixelLabel::shadow);
  EXPECT_NEAR(r2.free_depth.at(0, 0), 1.0f, 1e-4f);
  EXPECT_EQ(r2.bodies[0].rendered_px, 4u);
  EXPECT_EQ(r2.bodies[0].see_through_px, 1u);
}

}  // namespace
}  // namespace wsm::scene
