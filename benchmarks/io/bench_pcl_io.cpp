// SPDX-License-Identifier: BSD-3-Clause
// PCL's reader on the same file, for the ratio in the same run (built only with PCL installed).
#include <benchmark/benchmark.h>
#include <pcl/io/pcd_io.h>
#include <pcl/point_types.h>

#include "bench_data.h"

namespace {

void BM_pcl_loadPCDFile_xyzrgba_vga_compressed(benchmark::State& state) {
  const std::string path = wsm::bench::vga_pcd().string();
  for (auto _ : state) {
    pcl::PointCloud<pcl::PointXYZRGBA> cloud;
    if (pcl::io::loadPCDFile(path, cloud) != 0) state.SkipWithError("PCL could not read the file");
    benchmark::DoNotOptimize(cloud.points.data());
  }
  state.SetItemsProcessed(state.iterations() * 640 * 480);
}
BENCHMARK(BM_pcl_loadPCDFile_xyzrgba_vga_compressed)->Unit(benchmark::kMillisecond);

void BM_pcl_loadPCDFile_blob_vga_compressed(benchmark::State& state) {
  const std::string path = wsm::bench::vga_pcd().string();
  for (auto _ : state) {
    pcl::PCLPointCloud2 blob;
    if (pcl::io::loadPCDFile(path, blob) != 0) state.SkipWithError("PCL could not read the file");
    benchmark::DoNotOptimize(blob.data.data());
  }
  state.SetItemsProcessed(state.iterations() * 640 * 480);
}
BENCHMARK(BM_pcl_loadPCDFile_blob_vga_compressed)->Unit(benchmark::kMillisecond);

}  // namespace
