// SPDX-License-Identifier: BSD-3-Clause
// CAD matching on simulated textureless tables with known poses (seed 003 §IV-B).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "../support/cad_eval.h"

namespace wsm::recognize {
namespace {

core::Pose view_of(const sim::Scene& scene, std::uint64_t seed, double distance) {
  const Eigen::Vector3d t = scene.target().T_world_object.translation();
  const double az = -1.5708 + 0.6 * (static_cast<double>(seed % 5) - 2) / 2;
  return sim::views_around(t, 1, distance, 0.75, 0, t + Eigen::Vector3d(std::cos(az), std::sin(az), 0)).front();
}

TEST(CadMatcherSim, TexturelessTablesWithClusters) {
  const ObjectDatabase db = test::textureless_database();
  CadRecognizer rec(db, {}, {});
  test::CadOutcome out;
  double gen = 0, search = 0, verify = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const sim::Scene scene = sim::generate_scene({.seed = seed, .known_objects = 3, .clutter_objects = 3, .textureless = true});
    render::Renderer renderer;
    sim::SceneRenderer sr(renderer, scene);
    const test::EvalView v = test::simulate_eval_view(sr, scene, view_of(scene, seed, 0.8), sim::SensorKind::rgbd, seed);
    const test::TableClusters tc = test::table_clusters(v);
    ASSERT_TRUE(tc.table);
    const CadRecognition r = rec.recognize({.image = &v.frame.color, .depth = &v.frame.depth, .camera = v.frame.camera,
                                            .clusters = &tc.scene.clusters, .table = tc.table});
    test::score_cad(scene, v, r.detections, out);
    gen += r.timing.generation_ms, search += r.timing.search_ms, verify += r.timing.verify_ms;
    std::printf("seed %d: %zu clusters, %zu detections, generated %d reused %d, gen %.0f search %.0f verify %.0f ms\n",
                static_cast<int>(seed), tc.scene.clusters.size(), r.detections.size(), r.timing.views_generated,
                r.timing.views_reused, r.timing.generation_ms, r.timing.search_ms, r.timing.verify_ms);
  }
  std::printf("detected %d of %d, false positives %d, median t %.4f upright %.2f deg\n", out.detected, out.objects,
              out.false_positives, test::median_of(out.t_err), test::median_of(out.upright_err_deg));
  // 8 known objects at least half visible in the 4 views; all 8 were found when this was written,
  // with 2 false positives. The catalog's two cans differ by 4 mm in radius and 1 mm
  // in height, and the clutter holds plain cylinders: a can found in place of the other, or on
  // a cylinder, counts as a false positive here.
  ASSERT_GE(out.objects, 6);
  EXPECT_GE(out.detected, out.objects * 7 / 8) << out.detected << " of " << out.objects;
  EXPECT_LE(out.false_positives, 3);
  EXPECT_LT(test::median_of(out.t_err), 0.005);
  EXPECT_LT(test::median_of(out.upright_err_deg), 3.0);
}

// A simulated view and its cluster searches, once for the tests below.
struct OneView {
  sim::Scene scene = sim::generate_scene({.seed = 3, .known_objects = 3, .clutter_objects = 3, .textureless = true});
  test::EvalView view;
  std::vector<CadSearch> searches;
  OneView() {
    render::Renderer renderer;
    sim::SceneRenderer sr(renderer, scene);
    view = test::simulate_eval_view(sr, scene, view_of(scene, 3, 0.8), sim::SensorKind::rgbd, 3);
    const test::TableClusters tc = test::table_clusters(view);
    searches = cluster_searches(tc.scene.clusters, *tc.table, core::Pose::Identity(), view.frame.camera);
  }
};
const OneView& one_view() {
  static const OneView v;
  return v;
}

const core::Mesh& target_mesh(const OneView& v) {
  for (const sim::ObjectModel& m : sim::textureless_catalog()) {
    if (m.name == v.scene.target().model) return m.mesh;
  }
  throw std::logic_error("target not in the catalog");
}

TEST(CadMatcher, FindsTheTargetInItsClusterAndReusesViews) {
  const OneView& v = one_view();
  ASSERT_FALSE(v.searches.empty());
  CadMatcher matcher({target_mesh(v)});
  const CadScene scene{.image = &v.view.frame.color, .depth = &v.view.frame.depth, .camera = v.view.frame.camera};
  const CadResult first = matcher.detect(scene, 0, v.searches);
  ASSERT_EQ(first.status, core::StatusCode::ok);
  EXPECT_GT(first.timing.views_generated, 0);
  // The target (a mug) stands 0.8 m in front of the camera on its axis (view_of looks at it).
  // Its origin is the centre of its footprint, handle included, so a yaw error of a quarter
  // turn (the handle mostly hidden behind the body) moves it by 2 cm: the evaluation's 3 cm.
  const core::Pose gt = v.view.frame.T_world_camera.inverse() * v.scene.target().T_world_object;
  EXPECT_LT((first.detections.front().T_camera_object.translation() - gt.translation()).norm(), 0.03);
  const Eigen::Vector3d up = first.detections.front().T_camera_object.linear().col(2);
  EXPECT_GT(up.dot(gt.linear().col(2)), std::cos(3.0 * 3.14159265 / 180));
  EXPECT_GT(first.detections.front().depth_agreement, 0.8);
  // The same searches again: every view comes from the cache, and the result is the same.
  const CadResult second = matcher.detect(scene, 0, v.searches);
  EXPECT_EQ(second.timing.views_generated, 0);
  EXPECT_GT(second.timing.views_reused, 0);
  ASSERT_EQ(second.detections.size(), first.detections.size());
  EXPECT_TRUE(second.detections.front().T_camera_object.isApprox(first.detections.front().T_camera_object, 1e-9));
  // Without depth: the same place from the edges alone, within the template grid's accuracy.
  const CadResult no_depth = matcher.detect({.image = &v.view.frame.color, .depth = nullptr, .camera = v.view.frame.camera},
                                            0, v.searches);
  ASSERT_EQ(no_depth.status, core::StatusCode::ok);
  EXPECT_LT((no_depth.detections.front().T_camera_object.translation() - gt.translation()).norm(), 0.06);
  EXPECT_EQ(no_depth.detections.front().depth_agreement, -1);
}

TEST(CadMatcher, SameResultAtAnyThreadCount) {
  const OneView& v = one_view();
  const CadScene scene{.image = &v.view.frame.color, .depth = &v.view.frame.depth, .camera = v.view.frame.camera};
  CadMatchParams one, two;
  one.threads = 1;
  two.threads = 2;
  CadMatcher a({target_mesh(v)}, one), b({target_mesh(v)}, two);
  const CadResult ra = a.detect(scene, 0, v.searches), rb = b.detect(scene, 0, v.searches);
  ASSERT_EQ(ra.detections.size(), rb.detections.size());
  for (std::size_t i = 0; i < ra.detections.size(); ++i) {
    EXPECT_TRUE(ra.detections[i].T_camera_object.isApprox(rb.detections[i].T_camera_object, 1e-12));
    EXPECT_EQ(ra.detections[i].score, rb.detections[i].score);
  }
}

TEST(CadMatcher, BadAndDegenerateInput) {
  const OneView& v = one_view();
  const CadScene scene{.image = &v.view.frame.color, .depth = &v.view.frame.depth, .camera = v.view.frame.camera};
  CadMatcher matcher({target_mesh(v)});
  // An RoI entirely outside the image, and an empty one: nothing to search.
  CadSearch outside = v.searches.front();
  outside.roi = {700, 500, 40, 40};
  EXPECT_EQ(matcher.detect(scene, 0, std::vector<CadSearch>{outside}).status, core::StatusCode::too_few_points);
  EXPECT_EQ(matcher.detect(scene, 0, std::vector<CadSearch>{}).status, core::StatusCode::too_few_points);
  // An RoI reaching past the image border is clipped, not an error.
  CadSearch border = v.searches.front();
  border.roi = {-50, -50, 200, 200};
  EXPECT_NO_THROW((void)matcher.detect(scene, 0, std::vector<CadSearch>{border}));
  // Depth that is missing everywhere: no detection can pass the depth check, and no crash.
  core::ImageF32 no_depth(v.view.frame.depth.width, v.view.frame.depth.height, 1, std::nanf(""));
  const CadResult r = matcher.detect({.image = &v.view.frame.color, .depth = &no_depth, .camera = v.view.frame.camera},
                                     0, v.searches);
  EXPECT_TRUE(r.detections.empty());
  EXPECT_EQ(r.status, core::StatusCode::not_found);
  // Bad arguments.
  EXPECT_THROW((void)matcher.detect(scene, 1, v.searches), std::invalid_argument);
  EXPECT_THROW((void)matcher.detect({.image = nullptr, .depth = nullptr, .camera = v.view.frame.camera}, 0, v.searches),
               std::invalid_argument);
  core::ImageF32 small(10, 10, 1, 1.0f);
  EXPECT_THROW((void)matcher.detect({.image = &v.view.frame.color, .depth = &small, .camera = v.view.frame.camera}, 0,
                                    v.searches),
               std::invalid_argument);
  CadSearch inverted = v.searches.front();
  std::swap(inverted.views.r_min_m, inverted.views.r_max_m);
  EXPECT_THROW((void)matcher.detect(scene, 0, std::vector<CadSearch>{inverted}), std::invalid_argument);
  EXPECT_THROW(CadMatcher({core::Mesh{}}), std::invalid_argument);
  CadMatchParams bad;
  bad.views.scale_step = 1.0;
  EXPECT_THROW(CadMatcher({target_mesh(v)}, bad), std::invalid_argument);
  EXPECT_THROW((void)whole_image_search(1.0, 0.5), std::invalid_argument);
}

TEST(CadMatcher, RotationalSymmetryAboutUp) {
  // The catalog in order: cereal box, can, mug, cereal box, can, mug. A box turns into itself
  // every half turn (18 of the 36 ten-degree cells), a can at every cell, a mug (its handle)
  // only after a whole turn.
  std::vector<core::Mesh> meshes;
  for (const sim::ObjectModel& m : sim::textureless_catalog()) meshes.push_back(m.mesh);
  const CadMatcher matcher(meshes);
  const std::vector<int> expected{18, 1, 36, 18, 1, 36};
  for (std::size_t i = 0; i < meshes.size(); ++i) {
    EXPECT_EQ(matcher.longitude_period(static_cast<int>(i)), expected[i]) << sim::textureless_catalog()[i].name;
  }
}

TEST(CadMatcher, ModelWithoutEdgesFromAnyView) {
  // A triangle of 0.1 mm: under a pixel from every view, so no view has edges to match.
  const OneView& v = one_view();
  core::Mesh speck;
  speck.vertices = {{0, 0, 0}, {0.0001f, 0, 0}, {0, 0, 0.0001f}};
  speck.triangles = {{0, 1, 2}};
  CadMatcher matcher({speck});
  const CadResult r = matcher.detect({.image = &v.view.frame.color, .depth = &v.view.frame.depth,
                                      .camera = v.view.frame.camera}, 0, v.searches);
  EXPECT_EQ(r.status, core::StatusCode::too_few_points);
  EXPECT_TRUE(r.detections.empty());
}

}  // namespace
}  // namespace wsm::recognize

