// SPDX-License-Identifier: BSD-3-Clause
// Renderer::render_depth_span against analytic truth: the interval a box occupies on each ray,
// head on (orthographic and pinhole), and two bodies on one ray.
#include <cmath>
#include <vector>

#include "support/test_support.h"
#include "wsm/core/mesh_primitives.h"
#include "wsm/render/renderer.h"

namespace wsm::render {
namespace {

const core::PinholeCamera kPinhole{525, 525, 319.5, 239.5, 640, 480, 0.05, 20.0};

core::Pose at(const Eigen::Vector3d& t) {
  core::Pose p = core::Pose::Identity();
  p.translation() = t;
  return p;
}

// 640 x 480 pixels over 0.4 x 0.3 m: a pixel is 0.625 mm square.
View ortho_view() { return View{OrthographicCamera{640, 480, 0.4, 0.3, 0.01, 10.0}, core::Pose::Identity()}; }

std::size_t count_label(const DepthSpan& s, std::uint32_t label) {
  return static_cast<std::size_t>(std::count(s.labels.data.begin(), s.labels.data.end(), label));
}

TEST(DepthSpan, OrthographicCubeSpansItsThickness) {
  Renderer renderer;
  // A 10 cm cube centred 1 m ahead: every ray that hits it enters at z = 0.95 and leaves at 1.05.
  const Instance cube{renderer.add_mesh(core::make_box({0.1, 0.1, 0.1})), at({0, 0, 1.0}), 4};
  const DepthSpan s = renderer.render_depth_span(ortho_view(), {&cube, 1});
  ASSERT_EQ(s.far_depth.width, 640);
  ASSERT_EQ(s.far_depth.height, 480);
  // 0.1 m / 0.625 mm = 160 pixels a side.
  EXPECT_EQ(count_label(s, 4), 160u * 160u);
  for (std::size_t i = 0; i < s.labels.data.size(); ++i) {
    if (s.labels.data[i] == 0) {
      ASSERT_TRUE(std::isnan(s.near_depth.data[i]) && std::isnan(s.far_depth.data[i])) << i;
      continue;
    }
    ASSERT_NEAR(s.near_depth.data[i], 0.95f, 1e-5f) << i;
    ASSERT_NEAR(s.far_depth.data[i], 1.05f, 1e-5f) << i;
  }
}

TEST(DepthSpan, PinholeCubeLeavesThroughTheBackOrASide) {
  Renderer renderer;
  const Instance cube{renderer.add_mesh(core::make_box({0.1, 0.1, 0.1})), at({0, 0, 1.0}), 1};
  const DepthSpan s = renderer.render_depth_span(View{kPinhole, core::Pose::Identity()}, {&cube, 1});
  // The ray through pixel (u, v) has direction (a, b, 1), a = (u - cx)/fx, b = (v - cy)/fy. It
  // hits the cube iff max(|a|, |b|) <= 0.05 / 0.95 (through the front face, z = 0.95) and leaves
  // through the back face (z = 1.05) or, when max(|a|, |b|) > 0.05 / 1.05, through the side
  // face |x| = 0.05 or |y| = 0.05, at z = 0.05 / max(|a|, |b|).
  std::size_t hit = 0, expected_hit = 0, through_side = 0;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const double m = std::max(std::abs((u - kPinhole.cx) / kPinhole.fx), std::abs((v - kPinhole.cy) / kPinhole.fy));
      const bool inside = m <= 0.05 / 0.95;
      // Rasterization at pixel centres decides pixels exactly on the border either way.
      if (inside && m < 0.05 / 0.95 - 1e-4) ++expected_hit;
      if (s.labels.at(u, v) == 0) {
        ASSERT_FALSE(inside && m < 0.05 / 0.95 - 1e-4) << u << "," << v;
        continue;
      }
      ++hit;
      const double far = std::min(1.05, 0.05 / m);
      if (far < 1.05) ++through_side;
      ASSERT_NEAR(s.near_depth.at(u, v), 0.95, 1e-4) << u << "," << v;
      ASSERT_NEAR(s.far_depth.at(u, v), far, 1e-4) << u << "," << v;
      ASSERT_GE(s.far_depth.at(u, v), s.near_depth.at(u, v));
    }
  }
  EXPECT_GE(hit, expected_hit);
  EXPECT_LE(hit, expected_hit + 4 * 60);  // at most the border pixels of a ~55-pixel square
  EXPECT_GT(through_side, 100u);          // the side faces are seen, and checked
}

TEST(DepthSpan, ABodyBehindAnotherDoesNotExtendItsInterval) {
  Renderer renderer;
  const MeshId small = renderer.add_mesh(core::make_box({0.1, 0.1, 0.1}));
  const MeshId large = renderer.add_mesh(core::make_box({0.3, 0.2, 0.2}));
  // A: 10 cm cube at z in [0.95, 1.05]; B: 30 x 20 cm, 20 cm deep at z in [1.4, 1.6] behind it.
  const std::vector<Instance> front_first{{small, at({0, 0, 1.0}), 1}, {large, at({0, 0, 1.5}), 2}};
  const std::vector<Instance> back_first{front_first[1], front_first[0]};
  for (const auto* order : {&front_first, &back_first}) {
    const DepthSpan s = renderer.render_depth_span(ortho_view(), *order);
    EXPECT_EQ(count_label(s, 1), 160u * 160u);
    // B's silhouette is 480 x 320 pixels, A's 160 x 160 of them in front.
    EXPECT_EQ(count_label(s, 2), 480u * 320u - 160u * 160u);
    EXPECT_NEAR(s.near_depth.at(320, 240), 0.95f, 1e-5f);
    EXPECT_NEAR(s.far_depth.at(320, 240), 1.05f, 1e-5f);  // A's back, not B's (1.6)
    EXPECT_EQ(s.labels.at(320, 240), 1u);
    EXPECT_NEAR(s.near_depth.at(100, 240), 1.4f, 1e-5f);  // B alone: 0.1375 m left of centre
    EXPECT_NEAR(s.far_depth.at(100, 240), 1.6f, 1e-5f);
    EXPECT_EQ(s.labels.at(100, 240), 2u);
  }
}

TEST(DepthSpan, NearDepthAndLabelsEqualTheColourRender) {
  Renderer renderer;
  const MeshId sphere = renderer.add_mesh(core::make_sphere(0.1));
  const MeshId box = renderer.add_mesh(core::make_box({0.2, 0.05, 0.3}));
  core::Pose tilted = at({0.05, 0.02, 0.9});
  tilted.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const std::vector<Instance> bodies{{sphere, at({0, 0, 1.0}), 5}, {box, tilted, 6}};
  const View view{kPinhole, core::Pose::Identity()};
  const RenderResult full = renderer.render(view, bodies);
  const DepthSpan s = renderer.render_depth_span(view, bodies);
  ASSERT_EQ(s.labels.data, full.labels.data);
  std::size_t both = 0;
  for (std::size_t i = 0; i < s.labels.data.size(); ++i) {
    if (s.labels.data[i] == 0) continue;
    ASSERT_EQ(s.near_depth.data[i], full.depth.data[i]) << i;  // bit-identical (invariant position)
    ASSERT_GE(s.far_depth.data[i], s.near_depth.data[i]) << i;
    ++both;
  }
  EXPECT_GT(both, 10000u);
  // The renderer's other passes still work after the stencil passes.
  const RenderResult again = renderer.render(view, bodies);
  EXPECT_EQ(again.labels.data, full.labels.data);
  renderer.set_occluders(view, {&bodies[1], 1});
  const auto sphere_px = static_cast<std::uint64_t>(std::count(full.labels.data.begin(), full.labels.data.end(), 5u));
  EXPECT_EQ(renderer.count_visible(bodies[0]), sphere_px);
}

TEST(DepthSpan, SphereThroughItsCentreSpansTheDiameter) {
  Renderer renderer;
  const Instance ball{renderer.add_mesh(core::make_sphere(0.1)), at({0, 0, 1.0}), 1};
  const DepthSpan s = renderer.render_depth_span(ortho_view(), {&ball, 1});
  // Orthographic ray at lateral offset r from the centre: z = 1 ± sqrt(0.1² - r²); the
  // 64 x 32 tessellation lies inside the sphere by at most 0.1·(1 - cos(π/32)) ≈ 0.5 mm.
  for (int u : {320, 300, 260, 200}) {
    const double r = (u + 0.5 - 320) * 0.4 / 640;
    const double half = std::sqrt(0.01 - r * r);
    EXPECT_NEAR(s.near_depth.at(u, 240), 1.0 - half, 1e-3) << u;
    EXPECT_NEAR(s.far_depth.at(u, 240), 1.0 + half, 1e-3) << u;
  }
}

TEST(DepthSpan, BadInputsAreRejected) {
  Renderer renderer;
  const MeshId box = renderer.add_mesh(core::make_box({0.1, 0.1, 0.1}));
  EXPECT_TRUE(renderer.has_mesh(box));
  EXPECT_FALSE(renderer.has_mesh(box + 1000));
  const Instance ghost{box + 1000, core::Pose::Identity(), 1};
  EXPECT_THROW_WITH(renderer.render_depth_span(ortho_view(), {&ghost, 1}), std::invalid_argument, "is not uploaded");
  const std::vector<Instance> many(256, Instance{box, at({0, 0, 1}), 1});
  EXPECT_THROW_WITH(renderer.render_depth_span(ortho_view(), many), std::invalid_argument, "at most 255");
  core::Pose nan = at({0, 0, 1});
  nan.translation().y() = std::nan("");
  const Instance bad{box, nan, 1};
  EXPECT_THROW_WITH(renderer.render_depth_span(ortho_view(), {&bad, 1}), std::invalid_argument, "not finite");
  // No instances: all background; 255 instances are fine.
  const DepthSpan empty = renderer.render_depth_span(ortho_view(), {});
  EXPECT_EQ(count_label(empty, 0), 640u * 480u);
  const std::vector<Instance> most(255, Instance{box, at({0, 0, 1}), 9});
  EXPECT_EQ(count_label(renderer.render_depth_span(ortho_view(), most), 9), 160u * 160u);
  // The renderer still works after the throws.
  const Instance ok{box, at({0, 0, 1}), 3};
  EXPECT_EQ(count_label(renderer.render_depth_span(ortho_view(), {&ok, 1}), 3), 160u * 160u);
  renderer.remove_mesh(box);
  EXPECT_FALSE(renderer.has_mesh(box));
}

TEST(DepthGroups, NearestAndFarthestPerGroupInOnePass) {
  Renderer renderer;
  const MeshId box = renderer.add_mesh(core::make_box({0.1, 0.1, 0.1}));
  // Group 0: a cube 1 m ahead; groups 1, 2: a second cube behind it (z 1.15 ... 1.25) and
  // half a cube to the side, nearest and farthest. Each group sees only its own surfaces.
  const Instance front{box, at({0, 0, 1.0}), 1};
  const Instance back{box, at({0.05, 0, 1.2}), 2};
  const std::vector<DepthGroup> groups{{{&front, 1}, false}, {{&back, 1}, false}, {{&back, 1}, true}};
  const std::vector<core::ImageF32> d = renderer.render_depth_groups(ortho_view(), groups);
  ASSERT_EQ(d.size(), 3u);
  std::size_t front_px = 0, back_px = 0;
  for (std::size_t i = 0; i < d[0].data.size(); ++i) {
    if (!std::isnan(d[0].data[i])) {
      ++front_px;
      ASSERT_NEAR(d[0].data[i], 0.95f, 1e-5f);
    }
    ASSERT_EQ(std::isnan(d[1].data[i]), std::isnan(d[2].data[i])) << i;
    if (!std::isnan(d[1].data[i])) {
      ++back_px;
      ASSERT_NEAR(d[1].data[i], 1.15f, 1e-5f);
      ASSERT_NEAR(d[2].data[i], 1.25f, 1e-5f);
    }
  }
  EXPECT_EQ(front_px, 160u * 160u);  // 0.1 m at 0.625 mm a pixel
  EXPECT_EQ(back_px, 160u * 160u);   // hidden behind the front cube in part, but its own group
  EXPECT_THROW_WITH(renderer.render_depth_groups(ortho_view(), std::vector<DepthGroup>(5)), std::invalid_argument,
                    "must be 1 to 4");
  EXPECT_THROW_WITH(renderer.render_depth_groups(ortho_view(), {}), std::invalid_argument, "must be 1 to 4");
  const Instance ghost{9999, at({0, 0, 1}), 1};
  const DepthGroup bad{{&ghost, 1}, false};
  EXPECT_THROW_WITH(renderer.render_depth_groups(ortho_view(), {&bad, 1}), std::invalid_argument, "is not uploaded");
  // The renderer still renders normally afterwards.
  const DepthSpan s = renderer.render_depth_span(ortho_view(), {&front, 1});
  EXPECT_EQ(count_label(s, 1), 160u * 160u);
}

}  // namespace
}  // namespace wsm::render
