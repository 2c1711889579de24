// SPDX-License-Identifier: BSD-3-Clause
// CAD matching on simulated textureless tables with known poses (seed 003 §IV-B).
#include <gtest/gtest.h>

#include <cstdio>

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
