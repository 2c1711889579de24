// SPDX-License-Identifier: BSD-3-Clause
// Reading a VGA binary_compressed PCD and turning a VGA RGB-D pair into an organized cloud.
#include <benchmark/benchmark.h>

#include "bench_data.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/io/file_access.h"
#include "wsm/io/image_io.h"
#include "wsm/io/pcd.h"

namespace {

using namespace wsm;

void BM_wsm_read_pcd_vga_compressed(benchmark::State& state) {
  const auto path = bench::vga_pcd();
  for (auto _ : state) {
    core::Cloud c = io::read_pcd(path);
    benchmark::DoNotOptimize(c.positions.data());
  }
  state.SetItemsProcessed(state.iterations() * 640 * 480);
}
BENCHMARK(BM_wsm_read_pcd_vga_compressed)->Unit(benchmark::kMillisecond);

// Decoding alone, from bytes already in memory (no file system).
void BM_wsm_parse_pcd_vga_compressed(benchmark::State& state) {
  const std::string bytes = io::read_file(bench::vga_pcd());
  for (auto _ : state) {
    core::Cloud c = io::parse_pcd(bytes, "mem.pcd");
    benchmark::DoNotOptimize(c.positions.data());
  }
  state.SetItemsProcessed(state.iterations() * 640 * 480);
}
BENCHMARK(BM_wsm_parse_pcd_vga_compressed)->Unit(benchmark::kMillisecond);

void BM_wsm_read_rgbd_pair_to_cloud(benchmark::State& state) {
  const bench::RgbdFiles f = bench::vga_rgbd();
  const core::PinholeCamera cam{520.9, 521.0, 325.1, 249.7, 640, 480};
  for (auto _ : state) {
    const core::ImageF32 depth = io::read_depth_image(f.depth, {.metres_per_unit = f.metres_per_unit});
    const core::ImageU8 color = io::read_image(f.color);
    core::Cloud c = core::cloud_from_rgbd(depth, color, cam);
    benchmark::DoNotOptimize(c.positions.data());
  }
  state.SetItemsProcessed(state.iterations() * 640 * 480);
}
BENCHMARK(BM_wsm_read_rgbd_pair_to_cloud)->Unit(benchmark::kMillisecond);

// Back-projection alone (the images already decoded).
void BM_wsm_rgbd_to_cloud_only(benchmark::State& state) {
  const bench::RgbdFiles f = bench::vga_rgbd();
  const core::PinholeCamera cam{520.9, 521.0, 325.1, 249.7, 640, 480};
  const core::ImageF32 depth = io::read_depth_image(f.depth, {.metres_per_unit = f.metres_per_unit});
  const core::ImageU8 color = io::read_image(f.color);
  for (auto _ : state) {
    core::Cloud c = core::cloud_from_rgbd(depth, color, cam);
    benchmark::DoNotOptimize(c.positions.data());
  }
  state.SetItemsProcessed(state.iterations() * 640 * 480);
}
BENCHMARK(BM_wsm_rgbd_to_cloud_only)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
