// SPDX-License-Identifier: BSD-3-Clause
// Unknown objects as bounding volumes (scene::cluster_objects, seed 002 §IV-B) on seed 2's
// simulated table (3 known objects, 4 clutter), three RGB-D views from 1 m:
//  - cluster_objects on every measured point of the views (one cloud, the table, floor and wall
//    included: what `wsm` would give it for a single scan), and on what masking leaves (the
//    points the renderer's labels put on no plane and no known object: the pipeline's input);
//    counters: clusters, the time per cluster (its volume and mesh) and before the volumes;
//  - ModelBuilder::finish on the same views without a database, with the unknown objects off
//    and on: what they add to the end of modelling (the octree's build is the rest).
#include <benchmark/benchmark.h>

#include <numeric>
#include <vector>

#include "wsm/core/depth_to_cloud.h"
#include "wsm/scene/cluster_objects.h"
#include "wsm/scene/pipeline.h"
#include "wsm/scene/workspace_file.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/scene_writer.h"
#include "wsm/sim/sensors.h"

namespace {

using namespace wsm;

struct Table {
  sim::Scene scene = sim::generate_scene({.seed = 2, .known_objects = 3, .clutter_objects = 4});
  std::vector<sim::SensorFrame> frames;
  scene::ViewPoints all, obstacles;
  core::Plane table;
  std::vector<core::Plane> others;
  std::vector<scene::ModelObject> known;

  Table() {
    {
      render::Renderer renderer;
      sim::SceneRenderer sr(renderer, scene);
      frames = sim::target_views(sr, scene, 3, sim::SensorParams{}, 1.0, 2);
    }
    for (std::size_t v = 0; v < frames.size(); ++v) {
      const core::Cloud c = core::cloud_from_depth(frames[v].depth, frames[v].camera);
      for (std::size_t i = 0; i < c.size(); ++i) {
        const Eigen::Vector3f p =
            (frames[v].T_world_camera * c.positions[i].cast<double>()).cast<float>();
        all.positions.push_back(p);
        all.views.push_back(std::uint64_t{1} << v);
        const std::uint32_t label = frames[v].labels.data[i];
        const bool object = label >= sim::kFirstObjectLabel;
        const bool known_object = object && scene.objects[label - sim::kFirstObjectLabel].known;
        if (c.is_finite(i) && object && !known_object) {
          obstacles.positions.push_back(p);
          obstacles.views.push_back(std::uint64_t{1} << v);
        }
      }
    }
    // The true planes and known objects, as a sim folder's ground truth gives them.
    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / "wsm-bench-cluster-objects";
    sim::write_sim_output(dir, scene, {}, {});
    const scene::WorkspaceModel truth = scene::load_sim_ground_truth(dir);
    std::filesystem::remove_all(dir);
    for (const scene::ModelPlane& p : truth.planes) {
      if (p.name == "table") {
        table = p.plane;
      } else {
        others.push_back(p.plane);
      }
    }
    for (const scene::ModelObject& o : truth.objects) {
      if (o.known) known.push_back(o);
    }
  }
};

const Table& table() {
  static const Table t;
  return t;
}

void run(benchmark::State& state, const scene::ViewPoints& points) {
  const Table& t = table();
  double clusters = 0, per_cluster = 0, before = 0;
  for (auto _ : state) {
    const scene::ClusterObjects r = scene::cluster_objects(points, t.table, t.others, t.known, 0);
    benchmark::DoNotOptimize(r.objects.data());
    clusters += static_cast<double>(r.stats.clusters);
    per_cluster += std::accumulate(r.stats.volume_ms.begin(), r.stats.volume_ms.end(), 0.0);
    before += r.stats.clustering_ms;
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["points"] = static_cast<double>(points.positions.size());
  state.counters["clusters"] = clusters / n;
  state.counters["ms_per_cluster"] = clusters > 0 ? per_cluster / clusters : 0.0;
  state.counters["ms_before_volumes"] = before / n;
  state.SetItemsProcessed(static_cast<std::int64_t>(clusters));
}

void BM_cluster_objects_all_points(benchmark::State& state) { run(state, table().all); }
BENCHMARK(BM_cluster_objects_all_points)->Unit(benchmark::kMillisecond);

void BM_cluster_objects_obstacle_points(benchmark::State& state) { run(state, table().obstacles); }
BENCHMARK(BM_cluster_objects_obstacle_points)->Unit(benchmark::kMillisecond);

void BM_pipeline_finish(benchmark::State& state) {
  const Table& t = table();
  scene::PipelineParams params;
  params.unknown_objects = state.range(0) != 0;
  double clusters_ms = 0, octree_ms = 0, clusters = 0;
  for (auto _ : state) {
    state.PauseTiming();
    scene::ModelBuilder builder({}, {}, params);
    for (std::size_t i = 0; i < t.frames.size(); ++i) {
      scene::PipelineView v;
      v.name = "view_" + std::to_string(i);
      v.cloud = core::cloud_from_rgbd(t.frames[i].depth, t.frames[i].color, t.frames[i].camera);
      v.image = t.frames[i].color;
      v.camera = t.frames[i].camera;
      v.T_world_camera = t.frames[i].T_world_camera;
      (void)builder.add_view(std::move(v));
    }
    state.ResumeTiming();
    scene::FinishReport report;
    const scene::WorkspaceModel m = builder.finish(&report);
    benchmark::DoNotOptimize(m.objects.data());
    clusters_ms += report.clusters.total_ms;
    octree_ms += report.octree_build_ms;
    clusters += static_cast<double>(report.clusters.clusters);
  }
  const auto n = static_cast<double>(state.iterations());
  state.counters["clusters"] = clusters / n;
  state.counters["clusters_ms"] = clusters_ms / n;
  state.counters["octree_build_ms"] = octree_ms / n;
}
BENCHMARK(BM_pipeline_finish)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("unknown_objects")
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
