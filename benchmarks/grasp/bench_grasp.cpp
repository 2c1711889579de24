// SPDX-License-Identifier: BSD-3-Clause
// Grasp synthesis speed (issue 13's fast path for unknown clusters, goal 5 ms per cluster):
// primitive fits on noisy surface samples of a box, parallel-jaw candidates with their
// wrench-space quality on primitives, the decomposition of a mug into primitives, and the
// bounding volumes of a one-sided cluster.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <random>

#include "wsm/grasp/cluster_volume.h"
#include "wsm/grasp/decomposition.h"
#include "wsm/grasp/parallel_jaw.h"
#include "wsm/grasp/primitives.h"
#include "wsm/grasp/surface_samples.h"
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

}  // namespace

BENCHMARK_MAIN();
