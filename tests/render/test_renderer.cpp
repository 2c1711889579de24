// SPDX-License-Identifier: BSD-3-Clause
// The renderer against analytic truth: plane depths, projected areas, and label/query agreement.
#include <cmath>
#include <numbers>

#include "support/test_support.h"
#include "wsm/core/mesh_primitives.h"
#include "wsm/render/renderer.h"

namespace wsm::render {
namespace {

const core::PinholeCamera kPinhole{525, 525, 319.5, 239.5, 640, 480, 0.05, 20.0};

core::Pose at(const Eigen::Vector3d& t, const Eigen::Matrix3d& r = Eigen::Matrix3d::Identity()) {
  core::Pose p = core::Pose::Identity();
  p.linear() = r;
  p.translation() = t;
  return p;
}

// An orthographic camera at the origin looking along +z; 640 x 480 pixels over 0.4 x 0.3 m, so a
// pixel is 0.625 mm square.
View ortho_view() {
  return View{OrthographicCamera{640, 480, 0.4, 0.3, 0.01, 10.0}, core::Pose::Identity()};
}
constexpr double kOrthoPixel = 0.4 / 640;

std::size_t count_label(const RenderResult& r, std::uint32_t label) {
  return static_cast<std::size_t>(std::count(r.labels.data.begin(), r.labels.data.end(), label));
}

TEST(Renderer, FrontoParallelPlaneHasItsDistanceAtEveryPixel) {
  Renderer renderer;
  const MeshId plane = renderer.add_mesh(core::make_rectangle(10, 10));
  const Instance inst{plane, at({0, 0, 1.0}), 7};
  const RenderResult r = renderer.render(View{kPinhole, core::Pose::Identity()}, {&inst, 1});
  ASSERT_EQ(r.depth.width, 640);
  ASSERT_EQ(r.depth.height, 480);
  for (float z : r.depth.data) ASSERT_NEAR(z, 1.0f, 1e-4f);
  EXPECT_EQ(count_label(r, 7), 640u * 480u);
}

TEST(Renderer, TiltedPlaneMatchesTheRayPlaneIntersection) {
  Renderer renderer;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d p0(0, 0, 1.5);
  const Instance inst{renderer.add_mesh(core::make_rectangle(20, 20)), at(p0, R), 1};
  const RenderResult r = renderer.render(View{kPinhole, core::Pose::Identity()}, {&inst, 1});
  // Pixel (u, v) sees along d = ((u - cx)/fx, (v - cy)/fy, 1); the plane n·x = n·p0 meets it at
  // depth z = n·p0 / n·d.
  const Eigen::Vector3d n = R.col(2);
  std::size_t checked = 0;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const Eigen::Vector3d d((u - kPinhole.cx) / kPinhole.fx, (v - kPinhole.cy) / kPinhole.fy, 1);
      const double z = n.dot(p0) / n.dot(d);
      if (z < 0.1 || z > 15) continue;
      ASSERT_NEAR(r.depth.at(u, v), z, 1e-4 * std::max(1.0, z)) << u << "," << v;
      ++checked;
    }
  }
  EXPECT_GT(checked, 250000u);
}

TEST(Renderer, BackgroundIsNaNDepthAndLabelZero) {
  Renderer renderer;
  const Instance inst{renderer.add_mesh(core::make_box({0.1, 0.1, 0.1})), at({0, 0, 1}), 3};
  const RenderResult r = renderer.render(View{kPinhole, core::Pose::Identity()}, {&inst, 1},
                                         {.background = {10, 20, 30}});
  EXPECT_TRUE(std::isnan(r.depth.at(0, 0)));
  EXPECT_EQ(r.labels.at(0, 0), 0u);
  EXPECT_EQ(r.color.at(0, 0, 2), 30);
  // The box's front face is 5 cm nearer than its centre.
  EXPECT_NEAR(r.depth.at(320, 240), 0.95f, 1e-4f);
  EXPECT_EQ(r.labels.at(320, 240), 3u);
}

TEST(Renderer, ProjectedAreasOfASphereAndABoxMatchAnalyticValues) {
  Renderer renderer;
  const Instance sphere{renderer.add_mesh(core::make_sphere(0.1, 256, 128)), at({0, 0, 2}), 1};
  const Instance box{renderer.add_mesh(core::make_box({0.2, 0.1, 0.05})), at({0, 0, 2}), 2};
  const View view = ortho_view();
  renderer.set_occluders(view, {});
  const double px2 = kOrthoPixel * kOrthoPixel;
  // Orthographic: the sphere's silhouette is a disc of area π r²; the box face-on is w × h.
  EXPECT_NEAR(double(renderer.count_unoccluded(sphere)), std::numbers::pi * 0.01 / px2, 0.01 * std::numbers::pi * 0.01 / px2);
  EXPECT_NEAR(double(renderer.count_unoccluded(box)), 0.02 / px2, 0.01 * 0.02 / px2);
  // Perspective, sphere on the optical axis at distance D: a disc of image radius
  // f·r / sqrt(D² − r²).
  const double D = 1.0, rr = 0.1, rad = kPinhole.fx * rr / std::sqrt(D * D - rr * rr);
  const Instance near_sphere{sphere.mesh, at({0, 0, D}), 1};
  renderer.set_occluders(View{kPinhole, core::Pose::Identity()}, {});
  const double area = std::numbers::pi * rad * rad;
  EXPECT_NEAR(double(renderer.count_unoccluded(near_sphere)), area, 0.01 * area);
}

TEST(Renderer, VisibleCountsEqualLabelCountsInTheFullRender) {
  Renderer renderer;
  const MeshId box = renderer.add_mesh(core::make_box({0.2, 0.2, 0.2}));
  const MeshId ball = renderer.add_mesh(core::make_sphere(0.08, 64, 32));
  const MeshId can = renderer.add_mesh(core::make_cylinder(0.04, 0.12, 48));
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  const std::vector<Instance> scene{{box, at({0.05, 0, 1.2}, tilt), 1},
                                    {ball, at({-0.03, 0.02, 0.95}), 2},
                                    {can, at({0.1, -0.05, 0.9}, tilt), 3}};
  const View view{kPinhole, at({0, 0, 0}, Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()).toRotationMatrix())};
  const RenderResult full = renderer.render(view, scene);
  for (std::size_t i = 0; i < scene.size(); ++i) {
    std::vector<Instance> others;
    for (std::size_t j = 0; j < scene.size(); ++j) if (j != i) others.push_back(scene[j]);
    renderer.set_occluders(view, others);
    const std::uint64_t n = renderer.count_visible(scene[i]);
    EXPECT_EQ(n, count_label(full, scene[i].label)) << "instance " << i;
    EXPECT_GT(n, 0u);
    EXPECT_LE(n, renderer.count_unoccluded(scene[i]));
  }
  // The ball is in front of the box and partly hides it.
  renderer.set_occluders(view, {&scene[1], 1});
  EXPECT_LT(renderer.count_visible(scene[0]), renderer.count_unoccluded(scene[0]));
}

TEST(Renderer, LinePassSeesAThinObstacleThatFillMisses) {
  // Seed 000 Fig. 13b: an obstacle thinner than a pixel, lying between pixel centres, covers no
  // pixel when filled, so plain rasterization calls the target fully visible. With a 0.3-pixel
  // wide strip centred on x = 0 (a boundary between pixel columns 319 and 320; the nearest
  // centres are half a pixel away), only the edge (line) pass makes it occlude.
  Renderer renderer;
  const Instance target{renderer.add_mesh(core::make_rectangle(0.2, 0.2)), at({0, 0, 1}), 1};
  const Instance strip{renderer.add_mesh(core::make_rectangle(0.3 * kOrthoPixel, 0.25)), at({0, 0, 0.9}), 2};
  const View view = ortho_view();
  renderer.set_occluders(view, {&strip, 1}, {.line_pass = false});
  EXPECT_EQ(renderer.count_visible(target), renderer.count_unoccluded(target));
  renderer.set_occluders(view, {&strip, 1}, {.line_pass = true});
  const std::uint64_t visible = renderer.count_visible(target);
  const std::uint64_t all = renderer.count_unoccluded(target);
  EXPECT_LT(visible, all);
  // The strip spans the target's 320 rows: at least one column of pixels is hidden.
  EXPECT_GE(all - visible, 300u);
}

TEST(Renderer, DepthGroupIsTheNearestSurfaceAndHonoursOutline) {
  // A depth group: the nearest depth per pixel, as render_depth_span's near depth; the thin
  // strip between pixel centres shows only with the line pass, and not for an instance whose
  // outline is off (geometry grown by the boundary offset instead).
  Renderer renderer;
  const Instance target{renderer.add_mesh(core::make_rectangle(0.2, 0.2)), at({0, 0, 1}), 1};
  Instance strip{renderer.add_mesh(core::make_rectangle(0.3 * kOrthoPixel, 0.25)), at({0, 0, 0.9}), 2};
  const View view = ortho_view();
  const std::vector<Instance> both{target, strip};
  auto nearest = [&](const std::vector<Instance>& list, const VisibilityParams& p) {
    const DepthGroup g{list, false};
    return renderer.render_depth_groups(view, {&g, 1}, p).front();
  };
  const core::ImageF32 d = nearest(both, {});
  const DepthSpan span = renderer.render_depth_span(view, both);
  ASSERT_EQ(d.data.size(), span.near_depth.data.size());
  std::size_t at_strip = 0, at_target = 0;
  for (std::size_t i = 0; i < d.data.size(); ++i) {
    const float a = d.data[i], b = span.near_depth.data[i];
    ASSERT_TRUE((std::isnan(a) && std::isnan(b)) || a == b) << i;
    at_strip += std::abs(a - 0.9f) < 1e-5f;
    at_target += std::abs(a - 1.0f) < 1e-5f;
  }
  EXPECT_EQ(at_strip, 0u);  // filled, the strip covers no pixel centre
  EXPECT_GT(at_target, 300u * 300u);
  auto strip_pixels = [](const core::ImageF32& img) {
    return std::count_if(img.data.begin(), img.data.end(), [](float z) { return std::abs(z - 0.9f) < 1e-5f; });
  };
  EXPECT_GE(strip_pixels(nearest(both, {.line_pass = true})), 300);
  strip.outline = false;
  EXPECT_EQ(strip_pixels(nearest({target, strip}, {.line_pass = true})), 0);
  Instance nan_pose = target;
  nan_pose.T_world_object.translation().x() = std::nan("");
  EXPECT_THROW(nearest({nan_pose}, {}), std::invalid_argument);
}

TEST(Renderer, TexturesAreSampledUprightAndVertexColoursUsed) {
  Renderer renderer;
  core::Mesh quad = core::make_rectangle(0.2, 0.2);
  // 64 x 64 texture in quadrants, rows top to bottom: red green / blue white (large enough
  // that bilinear filtering leaves the quadrants' insides pure). uv has v up, so the image's
  // top row is at v = 1: the quad's +y side. The camera's +y is down, so rotate the quad by pi
  // about x to see the texture upright.
  quad.texture = core::ImageU8(64, 64, 3);
  for (int v = 0; v < 64; ++v) {
    for (int u = 0; u < 64; ++u) {
      const bool right = u >= 32, bottom = v >= 32;
      const std::array<std::uint8_t, 3> c = !bottom ? (right ? std::array<std::uint8_t, 3>{0, 255, 0} : std::array<std::uint8_t, 3>{255, 0, 0})
                                                    : (right ? std::array<std::uint8_t, 3>{255, 255, 255} : std::array<std::uint8_t, 3>{0, 0, 255});
      for (int k = 0; k < 3; ++k) quad.texture.at(u, v, k) = c[k];
    }
  }
  const Instance inst{renderer.add_mesh(quad), at({0, 0, 1}, Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitX()).toRotationMatrix()), 1};
  const RenderResult r = renderer.render(ortho_view(), {&inst, 1});
  // Quad spans 320 x 320 px around the centre (320, 240): sample inside each quadrant.
  auto rgb = [&](int u, int v) { return std::array<int, 3>{r.color.at(u, v, 0), r.color.at(u, v, 1), r.color.at(u, v, 2)}; };
  EXPECT_EQ(rgb(250, 130), (std::array<int, 3>{255, 0, 0}));     // top left: red
  EXPECT_EQ(rgb(390, 130), (std::array<int, 3>{0, 255, 0}));     // top right: green
  EXPECT_EQ(rgb(250, 350), (std::array<int, 3>{0, 0, 255}));     // bottom left: blue
  EXPECT_EQ(rgb(390, 350), (std::array<int, 3>{255, 255, 255})); // bottom right: white
  core::Mesh coloured = core::make_box({0.1, 0.1, 0.1});
  coloured.colors.assign(coloured.vertices.size(), core::Rgb8{12, 200, 99});
  const Instance c{renderer.add_mesh(coloured), at({0, 0, 1}), 2};
  const RenderResult rc = renderer.render(ortho_view(), {&c, 1});
  EXPECT_EQ(rc.color.at(320, 240, 0), 12);
  EXPECT_EQ(rc.color.at(320, 240, 1), 200);
}

TEST(Renderer, BadInputsAreRejected) {
  Renderer renderer;
  EXPECT_THROW_WITH(renderer.add_mesh(core::Mesh{}), std::invalid_argument, "no triangles");
  core::Mesh bad = core::make_box({1, 1, 1});
  bad.triangles.push_back({0, 1, 999});
  EXPECT_THROW(renderer.add_mesh(bad), std::invalid_argument);
  const Instance ghost{12345, core::Pose::Identity(), 1};
  EXPECT_THROW_WITH(renderer.render(View{kPinhole, core::Pose::Identity()}, {&ghost, 1}), std::invalid_argument, "mesh id 12345");
  EXPECT_THROW(renderer.remove_mesh(12345), std::invalid_argument);
  EXPECT_THROW_WITH(renderer.count_visible(ghost), std::logic_error, "set_occluders first");
  core::PinholeCamera zero = kPinhole;
  zero.width = 0;
  EXPECT_THROW(renderer.render(View{zero, core::Pose::Identity()}, {}), std::invalid_argument);
  const MeshId box = renderer.add_mesh(core::make_box({1, 1, 1}));
  core::Pose nan = core::Pose::Identity();
  nan.translation().x() = std::nan("");
  const Instance bad_pose{box, nan, 1};
  EXPECT_THROW_WITH(renderer.render(View{kPinhole, core::Pose::Identity()}, {&bad_pose, 1}), std::invalid_argument, "not finite");
  EXPECT_THROW(renderer.render(View{OrthographicCamera{10, 10, -1, 1}, core::Pose::Identity()}, {}), std::invalid_argument);
  renderer.remove_mesh(box);
  EXPECT_THROW(renderer.remove_mesh(box), std::invalid_argument);
}

TEST(Renderer, TwoRenderersInOneProcess) {
  Renderer a;
  Renderer b;
  const Instance ia{a.add_mesh(core::make_rectangle(10, 10)), at({0, 0, 2}), 1};
  const Instance ib{b.add_mesh(core::make_rectangle(10, 10)), at({0, 0, 3}), 1};
  EXPECT_NEAR(a.render(View{kPinhole, core::Pose::Identity()}, {&ia, 1}).depth.at(5, 5), 2.0f, 1e-4f);
  EXPECT_NEAR(b.render(View{kPinhole, core::Pose::Identity()}, {&ib, 1}).depth.at(5, 5), 3.0f, 1e-4f);
  EXPECT_NEAR(a.render(View{kPinhole, core::Pose::Identity()}, {&ia, 1}).depth.at(5, 5), 2.0f, 1e-4f);
  EXPECT_NE(a.description().find(':'), std::string::npos);
}

}  // namespace
}  // namespace wsm::render
