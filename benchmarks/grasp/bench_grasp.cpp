// SPDX-License-Identifier: BSD-3-Clause
// Grasp synthesis speed (issue 13's fast path for unknown clusters, goal 5 ms per cluster):
// primitive fits on noisy surface samples of a box, parallel-jaw candidates with their
// wrench-space quality on primitives, the decomposition of a mug into primitives, and the
// bounding volumes of a one-sided cluster.
// Offline planning on meshes (seed 002 §IV-C): one grasp simulated against a mesh, the mesh's
// collision hierarchy, and plan_mesh_grasps on the YCB meshes of ../shared/data (skipped when
// absent) with both hands.
#include <benchmark/benchmark.h>

#include <cmath>

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <random>

#include "wsm/core/mesh_primitives.h"
#include "wsm/grasp/cluster_volume.h"
#include "wsm/recognize/planned_grasps.h"
#include "wsm/grasp/decomposition.h"
#include "wsm/grasp/mesh_grasp.h"
#include "wsm/grasp/parallel_jaw.h"
#include "wsm/grasp/primitives.h"
#include "wsm/grasp/surface_samples.h"
#include "wsm/io/mesh_io.h"
#include "wsm/sim/objects.h"

namespace {

using namespace wsm;

// A 0.16 × 0.06 × 0.21 m box (a cracker box), `n` points uniform over its faces, 1 mm noise.
std::vector<Eigen::Vector3d> box_cluster(int n) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::normal_distribution<double> noise(0, 0.001);
  const Eigen::Vector3d size(0.16, 0.06, 0.21);
  const double a[3] = {size.y() * size.z(), size.x() * size.z(), size.x() * size.y()};
  std::discrete_distribution<int> face({a[0], a[0], a[1], a[1], a[2], a[2]});
  const core::Pose T(Eigen::AngleAxisd(0.5, Eigen::Vector3d(0.2, 0.3, 1).normalized()));
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < n; ++k) {
    const int f = face(rng);
    Eigen::Vector3d q(u(rng) * size.x(), u(rng) * size.y(), u(rng) * size.z());
    q[f / 2] = (f % 2 == 0 ? 0.5 : -0.5) * size[f / 2];
    pts.push_back(T * q + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  return pts;
}

void BM_FitBox(benchmark::State& state) {
  const auto pts = box_cluster(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(grasp::fit_box(pts));
}
BENCHMARK(BM_FitBox)->Arg(500)->Arg(2000)->Arg(8000)->Unit(benchmark::kMillisecond);

void BM_FitPrimitives(benchmark::State& state) {
  const auto pts = box_cluster(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(grasp::fit_primitives(pts));
}
BENCHMARK(BM_FitPrimitives)->Arg(500)->Arg(2000)->Arg(8000)->Unit(benchmark::kMillisecond);

void BM_ParallelJawGrasps(benchmark::State& state) {
  grasp::Primitive p;
  p.type = state.range(0) == 0 ? grasp::PrimitiveType::box : grasp::PrimitiveType::cylinder;
  p.size = state.range(0) == 0 ? Eigen::Vector3d(0.16, 0.06, 0.21) : Eigen::Vector3d(0.068, 0.068, 0.1);
  std::size_t n = 0;
  for (auto _ : state) {
    const auto g = grasp::parallel_jaw_grasps(p);
    n = g.size();
    benchmark::DoNotOptimize(g);
  }
  state.SetLabel(std::string(grasp::to_string(p.type)) + ", " + std::to_string(n) + " candidates");
}
BENCHMARK(BM_ParallelJawGrasps)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// A hand pose from its x and z axes, at `at`.
core::Pose hand_pose(const Eigen::Vector3d& x, const Eigen::Vector3d& z, const Eigen::Vector3d& at) {
  core::Pose T = core::Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = z.cross(x);
  T.linear().col(2) = z;
  T.translation() = at;
  return T;
}

// One grasp simulated on a mesh of about YCB density: 0 = the parallel jaw down onto a
// 4 x 5 x 10 cm box (12 triangles), 1 = the three-finger tripod onto a 4 cm ball of 128 x 64
// facets (16 256 triangles, like a YCB mesh), 2 = the three-finger cylindrical grasp around a
// 256-sided can. Each includes the wrench-space quality.
void BM_SimulateGrasp(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  const core::Mesh mesh = which == 0   ? core::make_box({0.04, 0.05, 0.10})
                          : which == 1 ? core::make_sphere(0.04, 128, 64)
                                       : core::make_cylinder(0.034, 0.10, 256);
  const grasp::MeshGraspTarget target(mesh);
  const grasp::Hand hand = which == 0 ? grasp::parallel_jaw_hand() : grasp::three_finger_hand();
  const char* preshape = which == 0 ? "pinch" : which == 1 ? "tripod" : "basic";
  const core::Pose start = which == 2 ? hand_pose(Eigen::Vector3d::UnitZ(), -Eigen::Vector3d::UnitX(), {0.3, 0, 0.05})
                                      : hand_pose(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ(), {0, 0, 0.3});
  bool closure = false;
  for (auto _ : state) {
    const grasp::MeshGrasp g = grasp::simulate_grasp(target, hand, preshape, start);
    closure = g.quality.force_closure;
    benchmark::DoNotOptimize(g);
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::string(preshape) + ", " + std::to_string(mesh.triangles.size()) + " triangles" +
                 (closure ? ", force closure" : ""));
}
BENCHMARK(BM_SimulateGrasp)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

const char* const kYcb[] = {"003_cracker_box", "004_sugar_box", "005_tomato_soup_can", "006_mustard_bottle"};

std::filesystem::path ycb_path(int object) {
  return std::filesystem::path(WSM_BENCH_DATA_DIR) / "ycb_meshes_untextured" /
         (std::string(kYcb[object]) + "_textured.obj");
}

// The collision hierarchy of a YCB mesh (built once per object).
void BM_MeshGraspTarget(benchmark::State& state) {
  const auto path = ycb_path(static_cast<int>(state.range(0)));
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("shared data absent: " + path.string()).c_str());
    return;
  }
  io::MeshLoadParams load;
  load.load_texture = false;
  const core::Mesh mesh = io::load_mesh(path, load);
  for (auto _ : state) benchmark::DoNotOptimize(grasp::MeshGraspTarget(mesh));
  state.SetLabel(std::string(kYcb[state.range(0)]) + ", " + std::to_string(mesh.triangles.size()) + " triangles");
}
BENCHMARK(BM_MeshGraspTarget)->DenseRange(0, 3)->Unit(benchmark::kMillisecond);

// Offline planning of one YCB object: the mesh's hierarchy, primitives fitted to 3000 surface
// samples (the best one), every approach x preshape simulated. Args: object, hand (0 parallel
// jaw, 1 three-finger).
void BM_PlanMeshGrasps(benchmark::State& state) {
  const int object = static_cast<int>(state.range(0));
  const auto path = ycb_path(object);
  if (!std::filesystem::exists(path)) {
    state.SkipWithError(("shared data absent: " + path.string()).c_str());
    return;
  }
  io::MeshLoadParams load;
  load.load_texture = false;
  const core::Mesh mesh = io::load_mesh(path, load);
  const grasp::Hand hand = state.range(1) == 0 ? grasp::parallel_jaw_hand() : grasp::three_finger_hand();
  grasp::MeshGraspPlan plan;
  for (auto _ : state) {
    const grasp::MeshGraspTarget target(mesh);
    const std::vector<grasp::Primitive> prims = {grasp::fit_primitives(grasp::surface_samples(mesh, 3000)).front()};
    plan = grasp::plan_mesh_grasps(target, prims, hand);
    benchmark::DoNotOptimize(plan);
  }
  char label[160];
  std::snprintf(label, sizeof label, "%s %s: %zu candidates, %zu grasps, %zu force closure, best epsilon %.4f",
                kYcb[object], hand.name.c_str(), plan.candidates, plan.grasps.size(), plan.force_closure,
                plan.grasps.empty() ? 0.0 : plan.grasps.front().quality.epsilon);
  state.SetLabel(label);
  state.counters["candidates"] = static_cast<double>(plan.candidates);
  state.counters["force_closure"] = static_cast<double>(plan.force_closure);
}
BENCHMARK(BM_PlanMeshGrasps)->ArgsProduct({{0, 1, 2, 3}, {0, 1}})->Unit(benchmark::kMillisecond);

// Decomposition (seed 002 §IV-C, offline per database object): the simulator's mug, 4000
// surface samples, into its body cylinder and handle.
void BM_DecomposeMug(benchmark::State& state) {
  sim::Random rng(7);
  const auto pts = grasp::surface_samples(sim::make_mug_object("mug", 0.041, 0.095, false, rng).mesh,
                                          static_cast<std::size_t>(state.range(0)), 1);
  std::size_t parts = 0;
  for (auto _ : state) {
    const auto d = grasp::decompose(pts);
    parts = d.parts.size();
    benchmark::DoNotOptimize(d);
  }
  state.SetLabel(std::to_string(parts) + " parts");
}
BENCHMARK(BM_DecomposeMug)->Arg(2000)->Arg(4000)->Unit(benchmark::kMillisecond);

// A can (r 34 mm, h 100 mm) on a table seen from one side, above: its top and the front half
// of its side, `n` points with 1 mm noise, in a camera-like frame (table normal tilted).
std::vector<Eigen::Vector3d> one_sided_can(int n, core::Plane& table) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> u(0, 1);
  std::normal_distribution<double> noise(0, 0.001);
  const double r = 0.034, h = 0.1;
  core::Pose T_cloud_table = core::Pose::Identity();
  T_cloud_table.linear() = Eigen::AngleAxisd(2.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  T_cloud_table.translation() = Eigen::Vector3d(0.05, 0.1, 0.8);
  table = core::Plane::from_point_normal(T_cloud_table.translation(), T_cloud_table.linear().col(2));
  const Eigen::Vector3d camera(-0.5, 0, 0.4);  // in the table frame
  std::vector<Eigen::Vector3d> pts;
  while (static_cast<int>(pts.size()) < n) {
    const double a = 2 * M_PI * u(rng);
    Eigen::Vector3d q, normal;
    if (u(rng) < 0.75) {
      normal = Eigen::Vector3d(std::cos(a), std::sin(a), 0);
      q = Eigen::Vector3d(r * normal.x(), r * normal.y(), h * u(rng));
    } else {
      const double rr = r * std::sqrt(u(rng));
      q = Eigen::Vector3d(rr * std::cos(a), rr * std::sin(a), h);
      normal = Eigen::Vector3d::UnitZ();
    }
    if (normal.dot(camera - q) <= 0) continue;
    pts.push_back(T_cloud_table * q + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  return pts;
}

// The fast path for unknown clusters (§IV-B; issue 13's goal: 5 ms per cluster).
void BM_ClusterVolume(benchmark::State& state) {
  core::Plane table;
  const auto pts = one_sided_can(static_cast<int>(state.range(0)), table);
  grasp::PrimitiveType best = grasp::PrimitiveType::box;
  for (auto _ : state) {
    const auto v = grasp::fit_cluster_volume(pts, table);
    best = v.best().type;
    benchmark::DoNotOptimize(v);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
  state.SetLabel(std::string("best: ") + std::string(grasp::to_string(best)));
}
BENCHMARK(BM_ClusterVolume)->Arg(500)->Arg(2000)->Arg(8000)->Unit(benchmark::kMillisecond);

// The whole fast path for an unknown cluster at run time (seed 002 §IV-B): its upright bounding
// volume, then the parallel-jaw grasps on it with the fast preset (recognize::fast_grasp_params).
void BM_ClusterFastPath(benchmark::State& state) {
  core::Plane table;
  const auto pts = one_sided_can(static_cast<int>(state.range(0)), table);
  const recognize::GraspPlanParams params = recognize::fast_grasp_params();
  std::size_t grasps = 0;
  double width = 0, surface = 0;
  for (auto _ : state) {
    const auto v = grasp::fit_cluster_volume(pts, table);
    // On the fitted surface, as the access analysis plans them: the volume holds every point,
    // so the noise widens it (the can is 68 mm across) past the 80 mm jaws' reach.
    const auto g = recognize::grasps_on_primitive(v.best_surface(), params);
    grasps = g.size();
    width = v.best().size.x();
    surface = v.best_surface().size.x();
    benchmark::DoNotOptimize(g);
  }
  const auto mm = [](double m) {
    return std::to_string(static_cast<int>(std::lround(m * 10000)) / 10) + "." + std::to_string(static_cast<int>(std::lround(m * 10000)) % 10);
  };
  state.SetLabel(std::to_string(grasps) + " grasps on the " + mm(surface) + " mm surface, volume " + mm(width) + " mm across");
}
BENCHMARK(BM_ClusterFastPath)->Arg(500)->Arg(2000)->Arg(8000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
