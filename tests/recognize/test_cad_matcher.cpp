// SPDX-License-Identifier: BSD-3-Clause
// CAD matching on simulated textureless tables with known poses (seed 003 §IV-B).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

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
  const char* only = std::getenv("WSM_SEED");
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    if (only && std::to_string(seed) != only) continue;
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
    for (const Detection& d : r.detections) {
      std::printf("   %s score %.2f t %.3f %.3f %.3f\n", d.model.c_str(), d.score, d.T_scene_object.translation().x(),
                  d.T_scene_object.translation().y(), d.T_scene_object.translation().z());
    }
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
      const auto gt = v.frame.T_world_camera.inverse() * scene.objects[i].T_world_object;
      std::printf("   truth %s vis %.2f t %.3f %.3f %.3f\n", scene.objects[i].model.c_str(), v.visible[i],
                  gt.translation().x(), gt.translation().y(), gt.translation().z());
    }
  }
  std::printf("detected %d of %d, false positives %d, median t %.4f upright %.2f deg\n", out.detected, out.objects,
              out.false_positives, test::median_of(out.t_err), test::median_of(out.upright_err_deg));
  EXPECT_GE(out.detected, out.objects * 7 / 10);
}

}  // namespace
}  // namespace wsm::recognize

namespace wsm::recognize {
namespace {
TEST(CadMatcherSim, DebugScale) {
  const sim::Scene scene = sim::generate_scene({.seed = 4, .known_objects = 3, .clutter_objects = 3, .textureless = true});
  render::Renderer renderer;
  sim::SceneRenderer sr(renderer, scene);
  const test::EvalView v = test::simulate_eval_view(sr, scene, view_of(scene, 4, 0.8), sim::SensorKind::rgbd, 4);
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    const auto& o = scene.objects[i];
    int u0 = 9999, u1 = -1, v0 = 9999, v1 = -1;
    for (int y = 0; y < 480; ++y) for (int x = 0; x < 640; ++x) if (v.frame.labels.at(x, y) == o.label()) { u0 = std::min(u0, x); u1 = std::max(u1, x); v0 = std::min(v0, y); v1 = std::max(v1, y); }
    const auto gt = v.frame.T_world_camera.inverse() * o.T_world_object;
    const auto vp = segment::view_from_camera(gt.inverse());
    const auto px = v.frame.camera.project(gt.translation());
    if (o.known) {
      const auto& mesh = sim::textureless_catalog()[0].mesh;  // placeholder, replaced below
      (void)mesh;
      for (const auto& m : sim::textureless_catalog()) {
        if (m.name != o.model) continue;
        render::Renderer r2;
        const auto id = r2.add_mesh(m.mesh);
        core::PinholeCamera cam = v.frame.camera;
        const render::Instance inst{.mesh = id, .T_world_object = core::Pose::Identity(), .label = 1, .outline = false};
        const auto rr = r2.render({.camera = cam, .T_world_camera = gt.inverse()}, std::span(&inst, 1), {});
        int a0 = 9999, a1 = -1, b0 = 9999, b1 = -1;
        for (int y = 0; y < 480; ++y) for (int x = 0; x < 640; ++x) if (rr.labels.at(x, y)) { a0 = std::min(a0, x); a1 = std::max(a1, x); b0 = std::min(b0, y); b1 = std::max(b1, y); }
        const auto Tv = segment::camera_from_view(vp.lon_rad, vp.lat_rad, vp.roll_rad, vp.r_m);
        cam.cx = 320; cam.cy = 240;
        const auto rv = r2.render({.camera = cam, .T_world_camera = Tv}, std::span(&inst, 1), {});
        int c0 = 9999, c1 = -1, d0 = 9999, d1 = -1;
        for (int y = 0; y < 480; ++y) for (int x = 0; x < 640; ++x) if (rv.labels.at(x, y)) { c0 = std::min(c0, x); c1 = std::max(c1, x); d0 = std::min(d0, y); d1 = std::max(d1, y); }
        std::printf("   alone at gt: u %d-%d v %d-%d; from view params on axis: w %d h %d\n", a0, a1, b0, b1, c1 - c0, d1 - d0);
      }
    }
    std::printf("%s box u %d-%d v %d-%d (w %d h %d) origin px %.1f %.1f view lon %.2f lat %.2f roll %.2f r %.3f\n", o.model.c_str(), u0, u1, v0, v1, u1 - u0, v1 - v0, px ? px->x() : -1, px ? px->y() : -1, vp.lon_rad, vp.lat_rad, vp.roll_rad, vp.r_m);
  }
}
}  // namespace
}  // namespace wsm::recognize
