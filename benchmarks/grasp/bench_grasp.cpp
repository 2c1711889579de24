// SPDX-License-Identifier: BSD-3-Clause
// Grasp synthesis speed (issue 13's fast path for unknown clusters, goal 5 ms per cluster):
// primitive fits on noisy surface samples of a box, and parallel-jaw candidates with their
// wrench-space quality on primitives.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <random>

#include "wsm/grasp/parallel_jaw.h"
#include "wsm/grasp/primitives.h"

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

}  // namespace

BENCHMARK_MAIN();
