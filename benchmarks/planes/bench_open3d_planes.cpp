// SPDX-License-Identifier: BSD-3-Clause
// Open3D on the same clouds, for ratios in the same run (built only with Open3D installed):
// PointCloud::SegmentPlane (1 cm, 3-point samples, 1000 iterations), as many planes extracted in
// turn as wsm finds, and ClusterDBSCAN on the same points above the table (eps 2.5 cm and
// min_points 1, which is single-linkage Euclidean clustering; clusters under 100 points dropped).
#include <benchmark/benchmark.h>

#include <open3d/geometry/PointCloud.h>
#include <open3d/utility/Logging.h>
#include <open3d/utility/Random.h>

#include "bench_scenes.h"

namespace {

using namespace wsm;

struct Converted {
  std::shared_ptr<open3d::geometry::PointCloud> cloud = std::make_shared<open3d::geometry::PointCloud>();
  std::shared_ptr<open3d::geometry::PointCloud> candidates = std::make_shared<open3d::geometry::PointCloud>();
};

const Converted& converted(int k) {
  static std::map<int, Converted> cache;
  if (auto it = cache.find(k); it != cache.end()) return it->second;
  open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
  open3d::utility::random::Seed(1);
  Converted c;
  const bench::BenchScene& s = bench::scene(bench::kSceneNames[k]);
  for (const auto& p : s.cloud.positions) {
    if (p.allFinite()) c.cloud->points_.push_back(p.cast<double>());
  }
  for (std::uint32_t i : s.candidates) c.candidates->points_.push_back(s.cloud.positions[i].cast<double>());
  return cache.emplace(k, std::move(c)).first->second;
}

void BM_open3d_segment_plane(benchmark::State& state) {
  const bench::BenchScene* scene = bench::scene_or_skip(state);
  if (!scene) return;
  const bench::BenchScene& s = *scene;
  const Converted& c = converted(static_cast<int>(state.range(0)));
  std::vector<Eigen::Vector4d> found;
  for (auto _ : state) {
    found.clear();
    std::shared_ptr<open3d::geometry::PointCloud> rest = c.cloud;
    for (int p = 0; p < s.planes; ++p) {
      const auto [model, inliers] = rest->SegmentPlane(0.01, 3, 1000);
      found.push_back(model);
      rest = rest->SelectByIndex(inliers, /*invert=*/true);
    }
    benchmark::DoNotOptimize(rest->points_.size());
  }
  state.counters["planes"] = static_cast<double>(found.size());
  std::vector<std::pair<Eigen::Vector3d, double>> planes;
  for (const auto& f : found) planes.emplace_back(f.head<3>(), f(3));
  bench::table_error_counters(state, s, planes);
}
BENCHMARK(BM_open3d_segment_plane)->DenseRange(0, 2)->ArgName("scene")->Unit(benchmark::kMillisecond);

void BM_open3d_dbscan_clusters(benchmark::State& state) {
  if (!bench::scene_or_skip(state)) return;
  const Converted& c = converted(static_cast<int>(state.range(0)));
  std::size_t kept = 0;
  for (auto _ : state) {
    const std::vector<int> labels = c.candidates->ClusterDBSCAN(0.025, 1);
    std::map<int, std::size_t> sizes;
    for (int l : labels) ++sizes[l];
    kept = 0;
    for (const auto& [l, n] : sizes) kept += (l >= 0 && n >= 100) ? 1 : 0;
    benchmark::DoNotOptimize(kept);
  }
  state.counters["clusters"] = static_cast<double>(kept);
}
BENCHMARK(BM_open3d_dbscan_clusters)->DenseRange(0, 2)->ArgName("scene")->Unit(benchmark::kMillisecond);

}  // namespace
