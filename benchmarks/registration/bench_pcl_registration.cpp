// SPDX-License-Identifier: BSD-3-Clause
// PCL's ICP on the pair's strided clouds (bench_pair.h), for ratios in the same run (built only
// with PCL installed): pcl::IterativeClosestPoint (point-to-point, SVD) and
// pcl::IterativeClosestPointWithNormals (point-to-plane, linear least squares, target normals),
// 5 cm correspondences, 30 iterations at most, stopping as wsm does by default (an iteration
// moving less than IcpParams' tolerances, 0.1 mm and 1e-4 rad). Each iteration of the timing loop
// includes what PCL needs besides the ICP proper: the target's normals (NormalEstimationOMP,
// 12 nearest neighbours, all hardware threads) for point-to-plane, and the kd-trees of the
// target (normals; correspondences). The ICP itself runs on one thread.
#include <benchmark/benchmark.h>

#include <pcl/common/io.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/point_types.h>
#include <pcl/registration/icp.h>
#include <pcl/search/kdtree.h>

#include <cmath>

#include "bench_pair.h"
#include "wsm/registration/icp.h"

namespace wsm::bench {
namespace {

using Xyz = pcl::PointCloud<pcl::PointXYZ>;
using WithNormals = pcl::PointCloud<pcl::PointNormal>;

struct Converted {
  Xyz::Ptr target = std::make_shared<Xyz>(), source = std::make_shared<Xyz>();
  WithNormals::Ptr source_n =
      std::make_shared<WithNormals>();  ///< normals zero: unused by the objective
};

const Converted& converted(const RegistrationPair& p) {
  static const Converted c = [&] {
    Converted out;
    for (const auto& q : p.icp_target.positions)
      out.target->push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
    for (const auto& q : p.icp_source.positions) {
      out.source->push_back(pcl::PointXYZ(q.x(), q.y(), q.z()));
      pcl::PointNormal n;
      n.x = q.x();
      n.y = q.y();
      n.z = q.z();
      n.normal_x = n.normal_y = n.normal_z = 0;
      n.curvature = 0;
      out.source_n->push_back(n);
    }
    return out;
  }();
  return c;
}

template <typename Icp>
void configure(Icp& icp) {
  const registration::IcpParams wsm;  // stop as wsm does by default
  icp.setMaxCorrespondenceDistance(kMaxCorrespondenceM);
  icp.setMaximumIterations(kMaxIterations);
  icp.setTransformationEpsilon(wsm.translation_tolerance_m *
                               wsm.translation_tolerance_m);  // m² per iteration
  icp.setTransformationRotationEpsilon(
      std::cos(wsm.rotation_tolerance_rad));  // cosine of an iteration's rotation
}

core::Pose to_pose(const Eigen::Matrix4f& m) {
  core::Pose T = core::Pose::Identity();
  T.matrix() = m.cast<double>();
  return T;
}

void bm_pcl_point_to_point(benchmark::State& state) {
  const RegistrationPair* p = pair_or_skip(state);
  if (!p) return;
  const Converted& c = converted(*p);
  Eigen::Matrix4f T = Eigen::Matrix4f::Identity();
  bool converged = false;
  for (auto _ : state) {
    pcl::IterativeClosestPoint<pcl::PointXYZ, pcl::PointXYZ> icp;
    configure(icp);
    icp.setInputSource(c.source);
    icp.setInputTarget(c.target);
    Xyz aligned;
    icp.align(aligned);
    T = icp.getFinalTransformation();
    converged = icp.hasConverged();
    benchmark::DoNotOptimize(T);
  }
  error_counters(state, *p, to_pose(T));
  state.counters["ok"] = converged ? 1 : 0;
}

void bm_pcl_point_to_plane(benchmark::State& state) {
  const RegistrationPair* p = pair_or_skip(state);
  if (!p) return;
  const Converted& c = converted(*p);
  Eigen::Matrix4f T = Eigen::Matrix4f::Identity();
  bool converged = false;
  for (auto _ : state) {
    pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne;
    ne.setInputCloud(c.target);
    ne.setSearchMethod(std::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
    ne.setKSearch(kNormalNeighbours);
    pcl::PointCloud<pcl::Normal> normals;
    ne.compute(normals);
    auto target = std::make_shared<WithNormals>();
    pcl::concatenateFields(*c.target, normals, *target);
    pcl::IterativeClosestPointWithNormals<pcl::PointNormal, pcl::PointNormal> icp;
    configure(icp);
    icp.setInputSource(c.source_n);
    icp.setInputTarget(target);
    WithNormals aligned;
    icp.align(aligned);
    T = icp.getFinalTransformation();
    converged = icp.hasConverged();
    benchmark::DoNotOptimize(T);
  }
  error_counters(state, *p, to_pose(T));
  state.counters["ok"] = converged ? 1 : 0;
}

}  // namespace

void register_pcl() {
  benchmark::RegisterBenchmark("icp_point_to_plane/pcl", bm_pcl_point_to_plane)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("icp_point_to_point/pcl", bm_pcl_point_to_point)
      ->Unit(benchmark::kMillisecond);
}

}  // namespace wsm::bench
