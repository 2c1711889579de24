// SPDX-License-Identifier: BSD-3-Clause
// PCL's RANSAC plane segmentation on the same cloud, for ratios in the same run (built only with
// PCL installed): the same threshold (1 cm), 1000 iterations, and the same number of planes
// extracted in turn as wsm finds.
#include <benchmark/benchmark.h>
#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/point_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <filesystem>

#include "wsm/io/pcd.h"

namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr pcl_cloud() {
  const char* env = std::getenv("WSM_DATA_DIR");
  const std::filesystem::path data = env ? env : WSM_BENCH_DATA_DIR;
  auto out = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  const auto mug = data / "pcl_table_scenes/table_scene_mug_stereo_textured.pcd";
  if (!std::filesystem::exists(mug)) return out;
  const wsm::core::Cloud c = wsm::io::read_pcd(mug);
  for (const auto& p : c.positions) {
    if (p.allFinite()) out->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));  // PCL's SAC needs finite points
  }
  return out;
}

void BM_pcl_sac_segmentation_2_planes(benchmark::State& state) {
  const auto cloud = pcl_cloud();
  if (cloud->empty()) {
    state.SkipWithError("shared data absent");
    return;
  }
  for (auto _ : state) {
    pcl::PointCloud<pcl::PointXYZ>::Ptr rest = cloud;
    for (int k = 0; k < 2; ++k) {
      pcl::SACSegmentation<pcl::PointXYZ> seg;
      seg.setOptimizeCoefficients(true);
      seg.setModelType(pcl::SACMODEL_PLANE);
      seg.setMethodType(pcl::SAC_RANSAC);
      seg.setDistanceThreshold(0.01);
      seg.setMaxIterations(1000);
      seg.setInputCloud(rest);
      pcl::PointIndices inliers;
      pcl::ModelCoefficients coefficients;
      seg.segment(inliers, coefficients);
      pcl::ExtractIndices<pcl::PointXYZ> extract;
      extract.setInputCloud(rest);
      extract.setIndices(std::make_shared<pcl::PointIndices>(inliers));
      extract.setNegative(true);
      auto next = std::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
      extract.filter(*next);
      rest = next;
    }
    benchmark::DoNotOptimize(rest->size());
  }
}
BENCHMARK(BM_pcl_sac_segmentation_2_planes)->Unit(benchmark::kMillisecond);

}  // namespace
