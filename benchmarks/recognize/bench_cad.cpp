// SPDX-License-Identifier: BSD-3-Clause
// CAD matching timings (seed 003 §V-A, Figs. 8-9): per object and frame within the clusters'
// RoIs — view generation uncached and cached, search — against the whole image, and the
// orientation maps alone. One simulated textureless RGB-D view (seed 3: a mug, a can and clutter
// on the table), the mug as the model.
#include <benchmark/benchmark.h>

#include "support/cad_eval.h"

using namespace wsm;

namespace {

core::Pose view_pose(const sim::Scene& scene) {
  const Eigen::Vector3d t = scene.target().T_world_object.translation();
  return sim::views_around(t, 1, 0.8, 0.75, 0, t + Eigen::Vector3d(0, -1, 0)).front();
}

struct Fixture {
  sim::Scene scene = sim::generate_scene({.seed = 3, .known_objects = 3, .clutter_objects = 3, .textureless = true});
  test::EvalView view;
  test::TableClusters clusters;
  std::vector<recognize::CadSearch> searches;
  recognize::ObjectDatabase db = test::textureless_database();
  int model = -1;
  Fixture() {
    render::Renderer renderer;
    sim::SceneRenderer sr(renderer, scene);
    view = test::simulate_eval_view(sr, scene, view_pose(scene), sim::SensorKind::rgbd, 3);
    clusters = test::table_clusters(view);
    searches = recognize::cluster_searches(clusters.scene.clusters, *clusters.table, core::Pose::Identity(),
                                           view.frame.camera);
    model = db.find(scene.target().model);
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

recognize::CadScene cad_scene(const Fixture& f) {
  return {.image = &f.view.frame.color, .depth = &f.view.frame.depth, .camera = f.view.frame.camera};
}

void report(benchmark::State& state, const recognize::CadResult& r, std::size_t searches) {
  state.counters["generation_ms"] = r.timing.generation_ms;
  state.counters["search_ms"] = r.timing.search_ms;
  state.counters["verify_ms"] = r.timing.verify_ms;
  state.counters["rendered"] = r.timing.views_generated;
  state.counters["templates"] = r.timing.templates_searched;
  state.counters["searches"] = static_cast<double>(searches);
  state.counters["detections"] = static_cast<double>(r.detections.size());
}

void BM_cad_clusters_uncached(benchmark::State& state) {
  const Fixture& f = fixture();
  std::vector<core::Mesh> meshes{f.db.objects[static_cast<std::size_t>(f.model)].mesh};
  recognize::CadMatcher matcher(meshes);
  recognize::CadResult r;
  for (auto _ : state) {
    matcher.clear_cache();
    r = matcher.detect(cad_scene(f), 0, f.searches);
  }
  report(state, r, f.searches.size());
}
BENCHMARK(BM_cad_clusters_uncached)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly(true);

void BM_cad_clusters_cached(benchmark::State& state) {
  const Fixture& f = fixture();
  std::vector<core::Mesh> meshes{f.db.objects[static_cast<std::size_t>(f.model)].mesh};
  recognize::CadMatcher matcher(meshes);
  recognize::CadResult r = matcher.detect(cad_scene(f), 0, f.searches);  // warms the cache
  for (auto _ : state) r = matcher.detect(cad_scene(f), 0, f.searches);
  report(state, r, f.searches.size());
}
BENCHMARK(BM_cad_clusters_cached)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);

void BM_cad_whole_image_cached(benchmark::State& state) {
  // No clusters: the whole image over the distances of the table (0.5-1.3 m) and the views from
  // above that an upright object on it allows.
  const Fixture& f = fixture();
  std::vector<core::Mesh> meshes{f.db.objects[static_cast<std::size_t>(f.model)].mesh};
  recognize::CadMatcher matcher(meshes);
  const std::vector<recognize::CadSearch> whole{recognize::whole_image_search(0.5, 1.3, 0.2, 1.3, 0.35)};
  recognize::CadResult r = matcher.detect(cad_scene(f), 0, whole);
  for (auto _ : state) r = matcher.detect(cad_scene(f), 0, whole);
  report(state, r, 1);
}
BENCHMARK(BM_cad_whole_image_cached)->Unit(benchmark::kMillisecond)->Repetitions(3)->ReportAggregatesOnly(true);

void BM_orientation_maps_vga(benchmark::State& state) {
  const Fixture& f = fixture();
  for (auto _ : state) {
    const recognize::OrientationMap m = recognize::image_orientations(f.view.frame.color);
    benchmark::DoNotOptimize(recognize::response_maps(recognize::spread_orientations(m, 4)));
  }
}
BENCHMARK(BM_orientation_maps_vga)->Unit(benchmark::kMillisecond)->Repetitions(9)->ReportAggregatesOnly(true);

}  // namespace

BENCHMARK_MAIN();
