// SPDX-License-Identifier: BSD-3-Clause
// The whole cycle of seed 000 (Table 1) on the simulator's default cluttered table (`wsm demo`:
// seed 2, five 640 × 480 RGB-D views of the target, three known objects, three unknown ones):
// one view through the modelling pipeline (keypoints, planes, registration, recognition,
// masking, octree), and on the fused model the accessibility analysis and the pick plan. Each
// stage's time is a counter (mean over the views of one iteration); the keypoint stage is
// also split into SIFT detection and lifting with depth, which dominate it.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>
#include <vector>

#include "wsm/core/depth_to_cloud.h"
#include "wsm/core/memory_policy.h"
#include "wsm/cycle/cycle.h"
#include "wsm/recognize/object_database.h"
#include "wsm/robot/robot_model.h"
#include "wsm/sim/objects.h"
#include "wsm/sim/sensors.h"

namespace {

using namespace wsm;

struct Demo {
  sim::Scene scene = sim::generate_scene({.seed = 2});
  std::vector<sim::SensorFrame> frames;
  recognize::ObjectDatabase db;
  robot::RobotModel robot = robot::RobotModel::builtin();

  Demo() {
    render::Renderer renderer;
    sim::SceneRenderer scene_renderer(renderer, scene);
    frames = sim::target_views(scene_renderer, scene, 5, {}, 0.75, 2);
    for (const sim::ObjectModel& m : sim::known_catalog()) db.objects.push_back(recognize::build_object_entry(m.name, m.mesh, {}));
  }

  [[nodiscard]] scene::PipelineView view(std::size_t i) const {
    const sim::SensorFrame& f = frames[i];
    scene::PipelineView v;
    v.name = "view_" + std::to_string(i);
    v.cloud = core::cloud_from_rgbd(f.depth, f.color, f.camera);
    v.image = f.color;
    v.camera = f.camera;
    v.T_world_camera = f.T_world_camera;
    return v;
  }
};

const Demo& demo() {
  static const Demo d;
  return d;
}

void BM_CycleDemoScene(benchmark::State& state) {
  const Demo& d = demo();
  std::vector<scene::PipelineView> views;
  for (std::size_t i = 0; i < d.frames.size(); ++i) views.push_back(d.view(i));
  render::Renderer renderer;
  scene::ViewTimings sum;
  double access = 0, plan = 0, build = 0;
  int runs = 0, success = 0;
  for (auto _ : state) {
    scene::TargetChoice target;
    target.model = d.scene.target().model;
    scene::ModelBuilder builder(d.db, target);
    for (const scene::PipelineView& v : views) {
      const scene::ViewTimings t = builder.add_view(v).timing;
      sum.keypoints_ms += t.keypoints_ms;
      sum.planes_ms += t.planes_ms;
      sum.recognition_ms += t.recognition_ms;
      sum.masking_ms += t.masking_ms;
      sum.octree_ms += t.octree_ms;
      sum.registration_ms += t.registration_ms;
      sum.total_ms += t.total_ms;
    }
    scene::FinishReport fr;
    const scene::WorkspaceModel model = builder.finish(&fr);
    plan::PickTaskParams params;
    params.access.unknown_is_obstacle = false;  // as wsm demo: the arm's start volume is never seen
    const cycle::PickOutcome pick = cycle::plan_target_pick(renderer, model, d.robot, params);
    build += fr.octree_build_ms;
    access += pick.result.access_ms;
    plan += pick.result.world_ms + pick.result.plan.planning_ms;
    success += pick.success() ? 1 : 0;
    ++runs;
  }
  const double n = runs * static_cast<double>(views.size());
  state.counters["keypoints_ms"] = sum.keypoints_ms / n;
  state.counters["planes_ms"] = sum.planes_ms / n;
  state.counters["recognition_ms"] = sum.recognition_ms / n;
  state.counters["masking_ms"] = sum.masking_ms / n;
  state.counters["octree_ms"] = sum.octree_ms / n;
  state.counters["registration_ms"] = sum.registration_ms / n;
  state.counters["view_ms"] = sum.total_ms / n;
  state.counters["octree_build_ms"] = build / runs;
  state.counters["access_ms"] = access / runs;
  state.counters["plan_ms"] = plan / runs;
  state.counters["plan_success"] = success / static_cast<double>(runs);
}
BENCHMARK(BM_CycleDemoScene)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_SiftDetect(benchmark::State& state) {
  const sim::SensorFrame& f = demo().frames[2];
  std::size_t n = 0;
  for (auto _ : state) n = features::detect_sift(f.color).size();
  state.counters["keypoints"] = static_cast<double>(n);
}
BENCHMARK(BM_SiftDetect)->Unit(benchmark::kMillisecond);

void BM_RgbdKeypoints(benchmark::State& state) {
  const Demo& d = demo();
  const scene::PipelineView v = d.view(2);
  std::size_t n = 0;
  for (auto _ : state) n = features::rgbd_keypoints(v.image, v.cloud, {}, {.focal_px = v.camera->fx}).size();
  state.counters["keypoints"] = static_cast<double>(n);
}
BENCHMARK(BM_RgbdKeypoints)->Unit(benchmark::kMillisecond);

}  // namespace

// As wsm demo and wsm model run: freed memory kept (core/memory_policy.h); WSM_BENCH_DEFAULT_MALLOC=1
// measures glibc's default policy instead.
int main(int argc, char** argv) {
  if (std::getenv("WSM_BENCH_DEFAULT_MALLOC") == nullptr) wsm::core::retain_freed_memory(std::size_t{256} << 20);
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
