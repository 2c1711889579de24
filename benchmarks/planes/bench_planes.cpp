// SPDX-License-Identifier: BSD-3-Clause
// wsm's planes and table segmentation on VGA organized clouds: the PCL mug and milk scenes and
// a synthetic cluttered table (bench_scenes.h). Counters: planes found, and on the synthetic
// scene the table's normal error (degrees) and offset error (mm) against ground truth.
#include <benchmark/benchmark.h>

#include "bench_scenes.h"
#include "wsm/planes/normals.h"
#include "wsm/segment/euclidean_clusters.h"

namespace {

using namespace wsm;

using bench::scene_or_skip;

void table_error_counters(benchmark::State& state, const bench::BenchScene& s, const planes::PlaneExtraction& r) {
  std::vector<std::pair<Eigen::Vector3d, double>> found;
  for (const auto& p : r.planes) found.emplace_back(p.plane.normal, p.plane.offset);
  bench::table_error_counters(state, s, found);
}

void BM_wsm_organized_normals(benchmark::State& state) {
  const bench::BenchScene* s = scene_or_skip(state);
  if (!s) return;
  for (auto _ : state) benchmark::DoNotOptimize(planes::organized_normals(s->cloud, {.threads = 1}).data());
}
BENCHMARK(BM_wsm_organized_normals)->DenseRange(0, 2)->Unit(benchmark::kMillisecond);

// All dominant planes of the frame, bounded (hull, box, components), from the cloud alone.
void BM_wsm_planes(benchmark::State& state) {
  const bench::BenchScene* s = scene_or_skip(state);
  if (!s) return;
  const planes::PlaneExtractionParams params{.threads = static_cast<int>(state.range(1))};
  planes::PlaneExtraction r;
  for (auto _ : state) {
    r = planes::extract_planes(s->cloud, {}, params);
    benchmark::DoNotOptimize(r.planes.data());
  }
  state.counters["planes"] = static_cast<double>(r.planes.size());
  table_error_counters(state, *s, r);
}
BENCHMARK(BM_wsm_planes)->ArgsProduct({{0, 1, 2}, {1, 2}})->ArgNames({"scene", "threads"})->Unit(benchmark::kMillisecond);

// Table selection and the clusters on it, given the planes.
void BM_wsm_table_and_clusters(benchmark::State& state) {
  const bench::BenchScene* s = scene_or_skip(state);
  if (!s) return;
  const planes::PlaneExtraction r = planes::extract_planes(s->cloud, {});
  segment::TableScene t;
  for (auto _ : state) {
    t = segment::segment_table_scene(s->cloud, r.planes, {.threads = static_cast<int>(state.range(1))});
    benchmark::DoNotOptimize(t.clusters.data());
  }
  state.counters["clusters"] = static_cast<double>(t.clusters.size());
}
BENCHMARK(BM_wsm_table_and_clusters)
    ->ArgsProduct({{0, 1, 2}, {1, 2}})
    ->ArgNames({"scene", "threads"})
    ->Unit(benchmark::kMillisecond);

// Euclidean clustering alone, on the points above the table (the peers cluster the same set).
void BM_wsm_euclidean_clusters(benchmark::State& state) {
  const bench::BenchScene* s = scene_or_skip(state);
  if (!s) return;
  std::size_t n = 0;
  for (auto _ : state) {
    n = segment::euclidean_clusters(s->cloud, s->candidates, {.tolerance_m = 0.025, .min_points = 100}).size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["clusters"] = static_cast<double>(n);
  state.counters["points"] = static_cast<double>(s->candidates.size());
}
BENCHMARK(BM_wsm_euclidean_clusters)->DenseRange(0, 2)->ArgName("scene")->Unit(benchmark::kMillisecond);

// The whole job of the issue: planes, table and clusters from the cloud.
void BM_wsm_planes_table_clusters(benchmark::State& state) {
  const bench::BenchScene* s = scene_or_skip(state);
  if (!s) return;
  for (auto _ : state) {
    const planes::PlaneExtraction r = planes::extract_planes(s->cloud, {});
    const segment::TableScene t = segment::segment_table_scene(s->cloud, r.planes);
    benchmark::DoNotOptimize(t.clusters.data());
  }
}
BENCHMARK(BM_wsm_planes_table_clusters)->DenseRange(0, 2)->ArgName("scene")->Unit(benchmark::kMillisecond);

}  // namespace
