// SPDX-License-Identifier: BSD-3-Clause
// Normals and two-stage RANSAC planes of VGA organized clouds: the PCL mug scene when present,
// else an analytic floor + wall.
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "wsm/core/depth_to_cloud.h"
#include "wsm/io/pcd.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/planes/normals.h"

namespace {

using namespace wsm;

core::Cloud vga_cloud() {
  const char* env = std::getenv("WSM_DATA_DIR");
  const std::filesystem::path data = env ? env : WSM_BENCH_DATA_DIR;
  const auto mug = data / "pcl_table_scenes/table_scene_mug_stereo_textured.pcd";
  if (std::filesystem::exists(mug)) return io::read_pcd(mug);
  const core::PinholeCamera cam{525, 525, 319.5, 239.5, 640, 480, 0.1, 10.0};
  core::ImageF32 depth(640, 480, 1);
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const double ry = (v - cam.cy) / cam.fy;
      depth.at(u, v) = static_cast<float>(ry > 0 ? std::min(3.0, 0.5 / ry) : 3.0);
    }
  return core::cloud_from_depth(depth, cam);
}

void BM_organized_normals_vga(benchmark::State& state) {
  const core::Cloud cloud = vga_cloud();
  for (auto _ : state) benchmark::DoNotOptimize(planes::organized_normals(cloud).data());
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(cloud.size()));
}
BENCHMARK(BM_organized_normals_vga)->Unit(benchmark::kMillisecond);

void BM_extract_planes_vga(benchmark::State& state) {
  const core::Cloud cloud = vga_cloud();
  const auto normals = planes::organized_normals(cloud);
  std::size_t found = 0;
  for (auto _ : state) {
    const planes::PlaneExtraction r = planes::extract_planes(cloud, normals);
    found = r.planes.size();
    benchmark::DoNotOptimize(r.planes.data());
  }
  state.counters["planes"] = static_cast<double>(found);
}
BENCHMARK(BM_extract_planes_vga)->Unit(benchmark::kMillisecond);

// The whole job from the cloud alone: normals only for the sampled points (the default).
void BM_extract_planes_vga_sampled_normals(benchmark::State& state) {
  const core::Cloud cloud = vga_cloud();
  std::size_t found = 0;
  for (auto _ : state) {
    const planes::PlaneExtraction r = planes::extract_planes(cloud, {});
    found = r.planes.size();
    benchmark::DoNotOptimize(r.planes.data());
  }
  state.counters["planes"] = static_cast<double>(found);
}
BENCHMARK(BM_extract_planes_vga_sampled_normals)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
