// SPDX-License-Identifier: BSD-3-Clause
// PCL on the same clouds, for ratios in the same run (built only with PCL installed): RANSAC
// planes by SACSegmentation (1 cm, 1000 iterations, least-squares refinement on, as many planes
// extracted in turn as wsm finds), EuclideanClusterExtraction on the same points above the
// table (2.5 cm, at least 100 points), and PCL's tabletop pipeline (plane, convex hull, points
// in the prism above it, clusters).
#include <benchmark/benchmark.h>
#include <pcl/ModelCoefficients.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/project_inliers.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/extract_polygonal_prism_data.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/surface/convex_hull.h>

#include "bench_scenes.h"

namespace {

using namespace wsm;
using PclCloud = pcl::PointCloud<pcl::PointXYZ>;

// The finite points (PCL's SAC needs them), and for each its index in the wsm cloud.
struct Converted {
  PclCloud::Ptr cloud = std::make_shared<PclCloud>();
  PclCloud::Ptr candidates = std::make_shared<PclCloud>();
};

const Converted& converted(int k) {
  static std::map<int, Converted> cache;
  if (auto it = cache.find(k); it != cache.end()) return it->second;
  Converted c;
  const bench::BenchScene& s = bench::scene(bench::kSceneNames[k]);
  for (const auto& p : s.cloud.positions) {
    if (p.allFinite()) c.cloud->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  for (std::uint32_t i : s.candidates) {
    const auto& p = s.cloud.positions[i];
    c.candidates->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
  }
  return cache.emplace(k, std::move(c)).first->second;
}

// One plane by SACSegmentation; returns its coefficients, fills the rest of the cloud.
pcl::ModelCoefficients sac_plane(const PclCloud::Ptr& in, PclCloud::Ptr& rest, pcl::PointIndices::Ptr& inliers) {
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(0.01);
  seg.setMaxIterations(1000);
  seg.setInputCloud(in);
  inliers = std::make_shared<pcl::PointIndices>();
  pcl::ModelCoefficients coefficients;
  seg.segment(*inliers, coefficients);
  pcl::ExtractIndices<pcl::PointXYZ> extract;
  extract.setInputCloud(in);
  extract.setIndices(inliers);
  extract.setNegative(true);
  rest = std::make_shared<PclCloud>();
  extract.filter(*rest);
  return coefficients;
}

void BM_pcl_sac_planes(benchmark::State& state) {
  const bench::BenchScene* scene = bench::scene_or_skip(state);
  if (!scene) return;
  const bench::BenchScene& s = *scene;
  const Converted& c = converted(static_cast<int>(state.range(0)));
  std::vector<pcl::ModelCoefficients> found;
  for (auto _ : state) {
    found.clear();
    PclCloud::Ptr rest = c.cloud;
    for (int p = 0; p < s.planes; ++p) {
      PclCloud::Ptr next;
      pcl::PointIndices::Ptr inliers;
      found.push_back(sac_plane(rest, next, inliers));
      rest = next;
    }
    benchmark::DoNotOptimize(rest->size());
  }
  state.counters["planes"] = static_cast<double>(found.size());
  std::vector<std::pair<Eigen::Vector3d, double>> planes;
  for (const auto& f : found) {
    if (f.values.size() == 4) planes.emplace_back(Eigen::Vector3d(f.values[0], f.values[1], f.values[2]), f.values[3]);
  }
  bench::table_error_counters(state, s, planes);
}
BENCHMARK(BM_pcl_sac_planes)->DenseRange(0, 2)->ArgName("scene")->Unit(benchmark::kMillisecond);

std::vector<pcl::PointIndices> pcl_clusters(const PclCloud::Ptr& points) {
  auto tree = std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  tree->setInputCloud(points);
  pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
  ec.setClusterTolerance(0.025);
  ec.setMinClusterSize(100);
  ec.setMaxClusterSize(1 << 24);
  ec.setSearchMethod(tree);
  ec.setInputCloud(points);
  std::vector<pcl::PointIndices> clusters;
  ec.extract(clusters);
  return clusters;
}

void BM_pcl_euclidean_clusters(benchmark::State& state) {
  if (!bench::scene_or_skip(state)) return;
  const Converted& c = converted(static_cast<int>(state.range(0)));
  std::size_t n = 0;
  for (auto _ : state) {
    n = pcl_clusters(c.candidates).size();  // the kd-tree build is part of the job
    benchmark::DoNotOptimize(n);
  }
  state.counters["clusters"] = static_cast<double>(n);
  state.counters["points"] = static_cast<double>(c.candidates->size());
}
BENCHMARK(BM_pcl_euclidean_clusters)->DenseRange(0, 2)->ArgName("scene")->Unit(benchmark::kMillisecond);

// PCL's tabletop recipe: the largest plane, its inliers projected and their convex hull, the
// points in the prism 1-50 cm above it, and their Euclidean clusters.
void BM_pcl_table_and_clusters(benchmark::State& state) {
  if (!bench::scene_or_skip(state)) return;
  const Converted& c = converted(static_cast<int>(state.range(0)));
  std::size_t n = 0;
  for (auto _ : state) {
    PclCloud::Ptr rest;
    pcl::PointIndices::Ptr inliers;
    auto coefficients = std::make_shared<pcl::ModelCoefficients>(sac_plane(c.cloud, rest, inliers));
    pcl::ProjectInliers<pcl::PointXYZ> project;
    project.setModelType(pcl::SACMODEL_PLANE);
    project.setInputCloud(c.cloud);
    project.setIndices(inliers);
    project.setModelCoefficients(coefficients);
    auto projected = std::make_shared<PclCloud>();
    project.filter(*projected);
    pcl::ConvexHull<pcl::PointXYZ> hull;
    hull.setInputCloud(projected);
    hull.setDimension(2);
    auto polygon = std::make_shared<PclCloud>();
    hull.reconstruct(*polygon);
    pcl::ExtractPolygonalPrismData<pcl::PointXYZ> prism;
    prism.setInputCloud(c.cloud);
    prism.setInputPlanarHull(polygon);
    prism.setHeightLimits(0.01, 0.5);
    pcl::PointIndices above;
    prism.segment(above);
    auto objects = std::make_shared<PclCloud>();
    pcl::copyPointCloud(*c.cloud, above, *objects);
    n = objects->empty() ? 0 : pcl_clusters(objects).size();
    benchmark::DoNotOptimize(n);
  }
  state.counters["clusters"] = static_cast<double>(n);
}
BENCHMARK(BM_pcl_table_and_clusters)->DenseRange(0, 2)->ArgName("scene")->Unit(benchmark::kMillisecond);

}  // namespace
