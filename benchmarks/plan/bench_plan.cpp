// SPDX-License-Identifier: BSD-3-Clause
// The pick plan (seed 000 §4.4-4.5, Table 2) over 20 generated cluttered workspaces, with and
// without the accessibility analysis, for the built-in arm and the Franka Panda (when
// ../shared/data holds its URDF).
//
// Workspaces: sim::generate_scene seeds 1..20, 3 known + 4 clutter objects on the 1.2 × 0.8 m
// table; the workspace model is the scene's ground truth (planes bounded, every object as its
// mesh at its true pose, no octree), the target the scene's. The robot stands beside the table
// edge nearest the target (plan::base_beside_table: 0.5 m from the target, at table height,
// facing it) and starts at RobotModel::reference_configuration(); the goal is the start.
//
// Modes, one benchmark each per robot:
//   access     plan::run_pick_task: the accessibility analysis with the robot's hand, then
//              start → access (planner) → grasp → removal (straight lines) → goal, grasps best
//              first;
//   no_access  the seed's baseline: the database's grasps in direction order, unranked, the
//              planner straight to the grasp, a lift, the planner to the goal.
// One iteration runs all 20 workspaces once. Counters over the workspaces:
//   solved      plans found; solvable: workspaces where either mode found a plan that the
//               independent ground-truth check passes (the same in both benchmarks of a robot
//               once both have run: the second one to run reports it); success = solved /
//               solvable of this mode's clean plans.
//   median_ms, p90_ms   total time per workspace of the successful ones: the collision world's
//               construction and the plan, and for access the analysis too; for no_access
//               not the analysis (its grasps stand for a database lookup, though the program
//               gets them from the same renderer);
//   plan_median_ms      plan alone (access: without the analysis);
//   calls       mean planner calls; ik  mean IK calls; tried  mean grasps tried;
//   gt_collisions       states of returned paths in collision with the true meshes, by the
//               independent dense check of tests/support/plan_eval.h (2 mm steps).
//   bench_plan --benchmark_filter=builtin
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "support/plan_eval.h"
#include "wsm/plan/pick_task.h"
#include "wsm/scene/workspace_file.h"
#include "wsm/sim/scene_writer.h"

namespace {

using namespace wsm;

struct Workspace {
  sim::Scene scene;
  scene::WorkspaceModel model;
  std::size_t target = 0;
};

const std::vector<Workspace>& workspaces() {
  static const std::vector<Workspace> all = [] {
    std::vector<Workspace> w;
    const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("wsm-bench-plan-" + std::to_string(::getpid()));
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      Workspace ws;
      ws.scene = sim::generate_scene({.seed = seed, .known_objects = 3, .clutter_objects = 4});
      sim::write_sim_output(dir / std::to_string(seed), ws.scene, {}, {});
      ws.model = scene::load_sim_ground_truth(dir / std::to_string(seed));
      for (std::size_t i = 0; i < ws.model.objects.size(); ++i) {
        if (ws.model.objects[i].target) ws.target = i;
      }
      w.push_back(std::move(ws));
    }
    std::filesystem::remove_all(dir);
    return w;
  }();
  return all;
}

render::Renderer& renderer() {
  static render::Renderer r;
  return r;
}

// Workspaces with a ground-truth-clean plan, per robot, from either mode.
std::map<std::string, std::vector<bool>>& clean_plans() {
  static std::map<std::string, std::vector<bool>> m;
  return m;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  const double x = p * static_cast<double>(v.size() - 1);
  const auto i = static_cast<std::size_t>(x);
  const double f = x - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

void run_mode(benchmark::State& state, const robot::RobotModel& arm, const std::string& robot_name, bool use_access) {
  const std::vector<Workspace>& all = workspaces();
  std::vector<bool>& clean = clean_plans()[robot_name];
  clean.resize(all.size(), false);
  std::vector<double> total_ms, plan_ms;
  double calls = 0, ik = 0, tried = 0;
  int solved = 0, gt_collisions = 0, clean_here = 0;
  for (auto _ : state) {
    total_ms.clear();
    plan_ms.clear();
    solved = gt_collisions = clean_here = 0;
    calls = ik = tried = 0;
    for (std::size_t k = 0; k < all.size(); ++k) {
      const Workspace& w = all[k];
      const core::Pose T_world_base = plan::base_beside_table(w.model, w.target);
      plan::PickTaskParams params;
      params.pick.use_access = use_access;
      const plan::PickTaskResult r =
          plan::run_pick_task(renderer(), w.model, w.target, arm, T_world_base, arm.reference_configuration(), params);
      calls += r.plan.planner_calls;
      ik += r.plan.ik_calls;
      tried += r.plan.grasps_tried;
      if (r.plan.status != plan::PickStatus::ok) continue;
      ++solved;
      total_ms.push_back(r.world_ms + r.plan.planning_ms + (use_access ? r.access_ms : 0.0));
      plan_ms.push_back(r.plan.planning_ms);
      state.PauseTiming();
      const test::PlanCheck check = test::check_plan_against_truth(w.scene, arm, T_world_base, r.plan);
      state.ResumeTiming();
      gt_collisions += check.collisions;
      if (check.collisions == 0) {
        clean[k] = true;
        ++clean_here;
      }
    }
  }
  const auto solvable = static_cast<double>(std::count(clean.begin(), clean.end(), true));
  const auto n = static_cast<double>(all.size());
  state.counters["solved"] = solved;
  state.counters["solvable"] = solvable;
  state.counters["success"] = solvable > 0 ? clean_here / solvable : 0.0;
  state.counters["median_ms"] = percentile(total_ms, 0.5);
  state.counters["p90_ms"] = percentile(total_ms, 0.9);
  state.counters["plan_median_ms"] = percentile(plan_ms, 0.5);
  state.counters["calls"] = calls / n;
  state.counters["ik"] = ik / n;
  state.counters["tried"] = tried / n;
  state.counters["gt_collisions"] = gt_collisions;
}

void register_robot(const std::string& name, std::shared_ptr<const robot::RobotModel> arm) {
  for (const bool use_access : {true, false}) {
    benchmark::RegisterBenchmark(("pick/" + name + (use_access ? "/access" : "/no_access")).c_str(),
                                 [arm, name, use_access](benchmark::State& s) { run_mode(s, *arm, name, use_access); })
        ->Iterations(1)
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_robot("builtin", std::make_shared<const robot::RobotModel>(robot::RobotModel::builtin()));
  const std::filesystem::path panda =
      std::filesystem::path(WSM_BENCH_DATA_DIR) / "robot_franka_panda/drake_models/urdf/panda_arm_hand.urdf";
  if (std::filesystem::exists(panda)) {
    register_robot("panda", std::make_shared<const robot::RobotModel>(robot::RobotModel::load_urdf(panda)));
  } else {
    std::fprintf(stderr, "bench_plan: %s absent: the Panda is left out\n", panda.c_str());
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
