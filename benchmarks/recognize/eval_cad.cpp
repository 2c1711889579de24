// SPDX-License-Identifier: BSD-3-Clause
// CAD matching of textureless objects against the simulator's ground truth, with and without
// the search space of the 3D clusters (seed 003 Table I and Figs. 8-9): simulated RGB-D views of
// textureless tables, few and many objects; detection rate, false positives, pose error, and
// the time of view generation (first frame, nothing cached) against search.
//   eval_cad [--scenes N] [--threads T] [--clusters-only]
#include <chrono>
#include <cstdio>
#include <cstring>
#include <numbers>

#include "support/cad_eval.h"

using namespace wsm;

namespace {

core::Pose eval_pose(const sim::Scene& s, std::uint64_t seed) {
  const Eigen::Vector3d t = s.target().T_world_object.translation();
  const double az = -std::numbers::pi / 2 + 0.5 * std::sin(1.7 * static_cast<double>(seed));
  const double el = 0.65 + 0.25 * std::fabs(std::cos(2.3 * static_cast<double>(seed)));
  return sim::views_around(t, 1, 0.8, el, 0, t + Eigen::Vector3d(std::cos(az), std::sin(az), 0)).front();
}

struct Run {
  test::CadOutcome outcome;
  std::vector<double> generation_ms, search_ms, verify_ms, frame_ms;
};

void print(const char* name, const Run& r) {
  const test::CadOutcome& o = r.outcome;
  std::printf("  %-22s %3d/%-3d = %.2f  fp %2d  t_err %5.1f mm  up_err %4.1f deg  gen %6.0f  search %6.0f  verify %5.0f  "
              "frame %6.0f ms (medians)\n",
              name, o.detected, o.objects, o.objects ? 1.0 * o.detected / o.objects : 0.0, o.false_positives,
              1e3 * test::median_of(o.t_err), test::median_of(o.upright_err_deg), test::median_of(r.generation_ms),
              test::median_of(r.search_ms), test::median_of(r.verify_ms), test::median_of(r.frame_ms));
  for (const std::string& m : o.missed) std::printf("      missed: %s\n", m.c_str());
}

}  // namespace

int main(int argc, char** argv) {
  int scenes = 6, threads = 0;
  bool whole_image = true;
  for (int i = 1; i < argc; ++i) {
    if (i + 1 < argc && std::strcmp(argv[i], "--scenes") == 0) scenes = std::atoi(argv[i + 1]);
    if (i + 1 < argc && std::strcmp(argv[i], "--threads") == 0) threads = std::atoi(argv[i + 1]);
    if (std::strcmp(argv[i], "--clusters-only") == 0) whole_image = false;  // skip the slow whole-image runs
  }
  const recognize::ObjectDatabase db = test::textureless_database();
  struct Config {
    const char* name;
    int known, clutter;
  };
  for (const Config& config : {Config{"few objects (3 known, 1 clutter)", 3, 1},
                               Config{"cluttered (3 known, 6 clutter)", 3, 6}}) {
    Run with, without;
    for (int seed = 1; seed <= scenes; ++seed) {
      const sim::Scene scene = sim::generate_scene({.seed = static_cast<std::uint64_t>(100 + seed),
                                                    .known_objects = config.known,
                                                    .clutter_objects = config.clutter,
                                                    .textureless = true});
      render::Renderer renderer;
      sim::SceneRenderer sr(renderer, scene);
      const test::EvalView v = test::simulate_eval_view(sr, scene, eval_pose(scene, static_cast<std::uint64_t>(seed)),
                                                        sim::SensorKind::rgbd, static_cast<std::uint64_t>(seed));
      const test::TableClusters tc = test::table_clusters(v);
      for (const bool clusters : {true, false}) {
        if (!clusters && !whole_image) continue;
        // A fresh recognizer per frame: the generation time is that of a first frame.
        recognize::CadRecognizeParams params;
        params.match.threads = threads;
        params.r_min_m = 0.5, params.r_max_m = 1.3;  // the table's distances from the camera
        recognize::CadRecognizer rec(db, {}, params);
        const auto t0 = std::chrono::steady_clock::now();
        const recognize::CadRecognition r =
            rec.recognize({.image = &v.frame.color, .depth = &v.frame.depth, .camera = v.frame.camera,
                           .clusters = clusters && tc.table ? &tc.scene.clusters : nullptr,
                           .table = clusters ? tc.table : std::nullopt});
        Run& run = clusters ? with : without;
        run.frame_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
        run.generation_ms.push_back(r.timing.generation_ms);
        run.search_ms.push_back(r.timing.search_ms);
        run.verify_ms.push_back(r.timing.verify_ms);
        test::score_cad(scene, v, r.detections, run.outcome);
      }
      std::fprintf(stderr, ".");
    }
    std::fprintf(stderr, "\n");
    std::printf("%s, %d scenes, 6 textureless models, RGB-D at 0.8 m:\n", config.name, scenes);
    print("with cluster RoIs", with);
    if (whole_image) print("whole image", without);
  }
  return 0;
}
