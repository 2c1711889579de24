// SPDX-License-Identifier: BSD-3-Clause
// Accessibility analysis timings (access::analyze_access): one target of a tabletop scene of
// realistic size, its five default accessible directions, 10 gripper samples per closing axis
// (AccessParams defaults), on whatever GL the renderer gets (Mesa llvmpipe without a GPU).
//
// Scene: sim seed 12, 3 known + 2 clutter objects on the 1.2 × 0.8 m table; the target is the
// can can_4 (7.5 × 7.5 × 11.9 cm bounds: ±x, ±y and +z fit the 85 mm jaws, so five default
// directions). The two clutter objects stand 0.26 and 0.35 m from it (centre to centre), inside
// the locality sphere. The model holds the planes (table top, floor, wall, bounded by the
// rectangles the simulator builds), the three known objects as their meshes at their true
// poses, and the clutter either
//   octree        as an obstacle octree from simulated 640x480 RGB-D views of the target
//                 (Kinect-like noise, 0.9 m, 34° down; the middle one of 3 views over 1.2 rad
//                 of azimuth, or all 3),
//                 the clutter's pixels as obstacle points (support/octree_eval.h), finest leaf
//                 20, 10 or 5 mm, built for a locality sphere r = 0.4 m at the target;
//   ground_truth  as the clutter's meshes at their true poses, no octree;
//   target_only   not at all, nor the other known objects: planes and target alone, the fixed
//                 cost of the renders and tests.
// Every model carries the same locality sphere (0.4 m at the target), so that the cases differ
// only in their obstacles. Each octree is built once (per leaf and view count), untimed.
//
// Cases: `octree_unknown/<leaf>/<n>view` the defaults (unknown cells are obstacles);
// `octree_occupied/...` unknown_is_obstacle = false; `.../no_line_pass` line_pass = false (no
// edge drawing, the boundary offset of seed 000 §4.2 off); `.../1sample` samples_per_axis = 1,
// so that the difference to the same case at 10 is the grasp search's share (the directions'
// renders and visibility tests do not depend on the samples); `ground_truth`, `target_only`;
// `ground_truth/untextured` the same meshes without their textures (the simulator's objects
// carry printed textures of up to 768 × 512 px; the depth renders do not need them, but a
// mesh is uploaded as given on every call).
// `planned/...`: the target carries its planned grasps (recognize::plan_object_grasps on its mesh
// with access::planning_hand of the default gripper, as `wsm db build` plans them: the can is a
// cylinder, 20 force-closure grasps around its side and down its axis), tested instead of
// samples (seed 002 §IV-C at run time); `volume/...`: the target is an unknown cluster modelled
// by that best-fitting primitive (its mesh the primitive's surface), whose grasps the analysis
// plans on the fly (the fast path), counted in the time.
// Each iteration is one whole analyze_access call, wall time; one renderer serves all of them,
// warmed up (shaders compiled) before the first case, and each case makes one untimed call
// first.
//
// Counters (per call): cells = AccessResult::obstacle_cells (octree cells drawn), dirs,
// accessible, grasps; prepare_ms (locality, environment meshes built and uploaded),
// directions_ms (all directions' renders and tests); dir_ms = directions_ms / dirs;
// open_dir_ms / blocked_dir_ms = mean time of an accessible direction (renders, visibility
// test, grasp search) and of a blocked one (renders and visibility test only: no grasp search);
// samples = accessible × 2 × samples_per_axis, the gripper samples the grasp search considers
// (an upper bound: samples across a part wider than the jaws are dropped before their test);
// sample_ms = directions_ms / samples, the "time per sample" (all of the directions'
// time spread over the samples); planned cases: planned (grasps tested), accepted,
// not_accessible, collides, palm (palm_meets_target: the filtered ones by reason), volume_ms (the on-the-fly planning). The two per-direction means do not give a sample's own cost:
// the directions differ more in what they render than in their samples (a blocked direction
// looks into the clutter); the `1sample` cases do.
//   bench_access --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
//   bench_access --benchmark_filter=octree_occupied/
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "support/octree_eval.h"
#include "wsm/access/accessibility.h"
#include "wsm/octree/build.h"
#include "wsm/grasp/primitive_mesh.h"
#include "wsm/octree/octree.h"
#include "wsm/recognize/planned_grasps.h"
#include "wsm/scene/workspace_model.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace {

using namespace wsm;

constexpr std::uint64_t kSeed = 12;
constexpr int kViews = 3;
constexpr double kSphereRadius_m = 0.4;

// One renderer for every case: a context per case would put the shader compilation and the
// driver's start-up into the first iterations.
render::Renderer& renderer() {
  static render::Renderer r;
  return r;
}

// The plane bounded by the rectangle its static mesh (world frame) covers. The simulator's
// floor, wall and table are axis-aligned, so the mesh's bounding box spans the rectangle along
// the two axes other than the normal's.
scene::ModelPlane bounded_plane(std::string name, core::Plane plane, const core::Mesh& mesh) {
  const core::Bounds3 b = mesh.bounds();
  int n_axis = 0;
  plane.normal.cwiseAbs().maxCoeff(&n_axis);
  const Eigen::Vector3d extent = b.max - b.min;
  // PlaneBounds: the box's x along the longer side.
  Eigen::Vector3d x = Eigen::Vector3d::Unit((n_axis + 1) % 3);
  const Eigen::Vector3d other = Eigen::Vector3d::Unit((n_axis + 2) % 3);
  if (std::abs(extent.dot(other)) > std::abs(extent.dot(x))) x = other;
  const Eigen::Vector3d y = plane.normal.cross(x);  // x × y = normal: counter-clockwise hull
  const Eigen::Vector2d half(0.5 * std::abs(extent.dot(x)), 0.5 * std::abs(extent.dot(y)));
  const Eigen::Vector3d centre = plane.project(0.5 * (b.min + b.max));
  core::PlaneBounds& pb = plane.bounds;
  pb.T_frame_box.linear().col(0) = x;
  pb.T_frame_box.linear().col(1) = y;
  pb.T_frame_box.linear().col(2) = plane.normal;
  pb.T_frame_box.translation() = centre;
  pb.half_extents_m = half;
  pb.hull.clear();
  for (const auto& [sx, sy] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
    pb.hull.push_back(centre + sx * half.x() * x + sy * half.y() * y);
  }
  pb.area_m2 = 4 * half.x() * half.y();
  plane.has_bounds = true;
  return {std::move(name), std::move(plane)};
}

struct SceneData {
  sim::Scene scene;
  octree::LocalitySphere sphere;
  std::vector<octree::ObservedView> views;  ///< views[0] the middle one, then the others
  scene::WorkspaceModel known;              ///< planes and known objects (target flagged)
  scene::WorkspaceModel ground_truth;       ///< known plus the clutter's meshes
  scene::WorkspaceModel target_only;        ///< planes and the target
  std::size_t target = 0;                   ///< the target's index in `known` and `ground_truth`
};

scene::ModelObject model_object(const sim::Scene& s, std::size_t i) {
  scene::ModelObject o;
  o.id = s.objects[i].id;
  o.name = s.objects[i].model;
  o.mesh = s.models[i].mesh;
  o.T_world_object = s.objects[i].T_world_object;
  o.known = s.objects[i].known;
  o.target = s.objects[i].target;
  return o;
}

const SceneData& scene_data() {
  static const SceneData d = [] {
    SceneData x;
    x.scene = sim::generate_scene({.seed = kSeed, .known_objects = 3, .clutter_objects = 2});
    const sim::Scene& s = x.scene;
    x.sphere = {s.target().T_world_object.translation(), kSphereRadius_m};
    {
      // The simulated views get their own renderer, gone before anything is timed.
      render::Renderer sim_renderer;
      sim::SceneRenderer sr(sim_renderer, s);
      auto views = test::simulate_octree_views(sr, s, kViews, 0.9, 1.2, 11);
      for (const int i : {1, 0, 2}) {
        x.views.push_back(std::move(views[static_cast<std::size_t>(i)].view));
      }
    }
    scene::WorkspaceModel base;
    base.planes = {bounded_plane("table", s.table_plane, s.table),
                   bounded_plane("floor", s.floor_plane, s.floor),
                   bounded_plane("wall", s.wall_plane, s.wall)};
    base.locality = x.sphere;
    x.known = x.ground_truth = x.target_only = base;
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      if (s.objects[i].target) {
        x.target = x.known.objects.size();
        x.target_only.objects.push_back(model_object(s, i));
      }
      if (s.objects[i].known) x.known.objects.push_back(model_object(s, i));
    }
    x.ground_truth.objects = x.known.objects;  // the target keeps its index
    for (std::size_t i = 0; i < s.objects.size(); ++i) {
      if (!s.objects[i].known) x.ground_truth.objects.push_back(model_object(s, i));
    }
    // The first renders compile the shaders and size the driver's buffers.
    for (int i = 0; i < 2; ++i) {
      benchmark::DoNotOptimize(access::analyze_access(renderer(), x.ground_truth, x.target));
    }
    return x;
  }();
  return d;
}

// The obstacle octree of the first `views` views at `finest_m`, built once per pair.
const octree::Octree& obstacles(double finest_m, int views) {
  static std::map<std::pair<long, int>, octree::Octree> built;
  const std::pair<long, int> key{std::lround(finest_m * 1e4), views};
  if (auto it = built.find(key); it != built.end()) return it->second;
  const SceneData& d = scene_data();
  octree::OctreeParams p;
  p.finest_leaf_m = finest_m;
  octree::OctreeBuilder b(p, d.sphere);
  for (int i = 0; i < views; ++i) (void)b.add_view(d.views[static_cast<std::size_t>(i)]);
  return built.emplace(key, b.build()).first->second;
}

enum class Obstacles { octree, ground_truth, target_only };
enum class Grasps { sampled, planned, volume };

// The target's planned grasps and best-fitting primitive, planned once as `wsm db build` does.
struct TargetPlan {
  std::vector<recognize::Grasp> grasps;
  grasp::Primitive primitive;
};

const TargetPlan& target_plan() {
  static const TargetPlan p = [] {
    const SceneData& d = scene_data();
    recognize::GraspPlanParams gp;
    gp.hand = access::planning_hand(access::GripperParams{});
    std::vector<grasp::Primitive> primitives;
    TargetPlan t;
    t.grasps = recognize::plan_object_grasps(d.known.objects[d.target].mesh, gp, &primitives);
    t.primitive = primitives.front();
    return t;
  }();
  return p;
}

struct Case {
  Obstacles obstacles = Obstacles::octree;
  double finest_m = 0.01;
  int views = kViews;
  bool unknown_is_obstacle = true;
  bool line_pass = true;
  int samples_per_axis = 10;
  bool textures = true;
  Grasps grasps = Grasps::sampled;
};

void bm_access(benchmark::State& state, Case c) {
  const SceneData& d = scene_data();
  scene::WorkspaceModel model;
  std::size_t target = d.target;
  switch (c.obstacles) {
    case Obstacles::octree:
      model = d.known;
      model.obstacles = obstacles(c.finest_m, c.views);
      break;
    case Obstacles::ground_truth:
      model = d.ground_truth;
      break;
    case Obstacles::target_only:
      model = d.target_only;
      target = 0;
      break;
  }
  scene::ModelObject& t = model.objects[target];
  if (c.grasps == Grasps::planned) t.grasps = target_plan().grasps;
  if (c.grasps == Grasps::volume) {
    t.volume = target_plan().primitive;
    t.mesh = grasp::primitive_mesh(*t.volume);
    t.known = false;
  }
  if (!c.textures) {
    for (scene::ModelObject& o : model.objects) {
      o.mesh.texture = {};
      o.mesh.uvs.clear();
    }
  }
  access::AccessParams params;
  params.unknown_is_obstacle = c.unknown_is_obstacle;
  params.line_pass = c.line_pass;
  params.samples_per_axis = c.samples_per_axis;
  access::AccessResult r = access::analyze_access(renderer(), model, target, params);  // untimed

  double prepare = 0, dirs_ms = 0, open_ms = 0, blocked_ms = 0, volume_ms = 0;
  int open_n = 0, blocked_n = 0;
  for (auto _ : state) {
    r = access::analyze_access(renderer(), model, target, params);
    benchmark::DoNotOptimize(r.grasps.data());
    prepare += r.timing.prepare_ms;
    dirs_ms += r.timing.directions_ms;
    volume_ms += r.timing.volume_grasps_ms;
    for (const access::DirectionResult& dr : r.directions) {
      (dr.accessible ? open_ms : blocked_ms) += dr.time_ms;
      ++(dr.accessible ? open_n : blocked_n);
    }
  }
  // The analysis is deterministic: every call finds the same directions and grasps.
  const double iterations = static_cast<double>(state.iterations());
  const double dirs = static_cast<double>(r.directions.size());
  int accessible = 0;
  for (const access::DirectionResult& dr : r.directions) accessible += dr.accessible ? 1 : 0;
  const double per_direction_samples = 2.0 * params.samples_per_axis;
  const double samples = accessible * per_direction_samples;
  using benchmark::Counter;
  state.counters["cells"] = static_cast<double>(r.obstacle_cells);
  state.counters["dirs"] = dirs;
  state.counters["accessible"] = accessible;
  state.counters["grasps"] = static_cast<double>(r.grasps.size());
  state.counters["samples"] = samples;
  state.counters["prepare_ms"] = Counter(prepare, Counter::kAvgIterations);
  state.counters["directions_ms"] = Counter(dirs_ms, Counter::kAvgIterations);
  if (dirs > 0) state.counters["dir_ms"] = dirs_ms / iterations / dirs;
  if (open_n > 0) state.counters["open_dir_ms"] = open_ms / open_n;
  if (blocked_n > 0) state.counters["blocked_dir_ms"] = blocked_ms / blocked_n;
  if (samples > 0 && c.grasps == Grasps::sampled) state.counters["sample_ms"] = dirs_ms / iterations / samples;
  if (c.grasps != Grasps::sampled) {
    using S = access::PlannedGraspStatus;
    state.counters["planned"] = static_cast<double>(r.planned.size());
    state.counters["accepted"] = r.planned_count(S::accepted);
    state.counters["not_accessible"] = r.planned_count(S::not_accessible);
    state.counters["collides"] = r.planned_count(S::collides);
    state.counters["palm"] = r.planned_count(S::palm_meets_target);
    state.counters["volume_ms"] = Counter(volume_ms, Counter::kAvgIterations);
    state.counters["samples"] = 0;
  }
}

void register_all() {
  auto add = [](const std::string& name, const Case& c) {
    benchmark::RegisterBenchmark(name.c_str(), bm_access, c)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
  };
  for (const bool unknown : {true, false}) {
    const std::string kind = unknown ? "octree_unknown/" : "octree_occupied/";
    for (const double finest : {0.02, 0.01, 0.005}) {
      const std::string leaf = std::to_string(std::lround(finest * 1e3)) + "mm/";
      for (const int views : {1, kViews}) {
        add(kind + leaf + std::to_string(views) + "view",
            {.finest_m = finest, .views = views, .unknown_is_obstacle = unknown});
      }
    }
    add(kind + "10mm/" + std::to_string(kViews) + "view/no_line_pass",
        {.finest_m = 0.01, .unknown_is_obstacle = unknown, .line_pass = false});
  }
  add("octree_occupied/10mm/" + std::to_string(kViews) + "view/1sample",
      {.finest_m = 0.01, .unknown_is_obstacle = false, .samples_per_axis = 1});
  add("ground_truth", {.obstacles = Obstacles::ground_truth});
  add("ground_truth/no_line_pass", {.obstacles = Obstacles::ground_truth, .line_pass = false});
  add("ground_truth/1sample", {.obstacles = Obstacles::ground_truth, .samples_per_axis = 1});
  add("ground_truth/untextured", {.obstacles = Obstacles::ground_truth, .textures = false});
  add("target_only", {.obstacles = Obstacles::target_only});
  add("target_only/no_line_pass", {.obstacles = Obstacles::target_only, .line_pass = false});
  for (const Grasps g : {Grasps::planned, Grasps::volume}) {
    const std::string kind = g == Grasps::planned ? "planned/" : "volume/";
    add(kind + "octree_unknown/10mm/" + std::to_string(kViews) + "view", {.finest_m = 0.01, .grasps = g});
    add(kind + "octree_occupied/10mm/" + std::to_string(kViews) + "view",
        {.finest_m = 0.01, .unknown_is_obstacle = false, .grasps = g});
    add(kind + "ground_truth", {.obstacles = Obstacles::ground_truth, .grasps = g});
    add(kind + "target_only", {.obstacles = Obstacles::target_only, .grasps = g});
  }
}

}  // namespace

int main(int argc, char** argv) {
  register_all();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::AddCustomContext("renderer", renderer().description());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
