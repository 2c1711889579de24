// SPDX-License-Identifier: BSD-3-Clause
// Open3D's ICP on the pair's strided clouds (bench_pair.h), for ratios in the same run (built
// only with Open3D installed): pipelines::registration::RegistrationICP with
// TransformationEstimationPointToPlane / PointToPoint, 5 cm correspondences, 30 iterations at
// most (Open3D stops earlier when fitness and inlier RMSE change by less than 1e-6, relative).
// Each iteration of the timing loop includes what Open3D needs besides the ICP proper: the
// target's normals (EstimateNormals, 12 neighbours within 5 cm, on a fresh copy of the target)
// for point-to-plane, and the target kd-tree RegistrationICP builds. Open3D runs its loops on
// all hardware threads (OpenMP).
#include <benchmark/benchmark.h>

#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#include <open3d/utility/Logging.h>

#include "bench_pair.h"

namespace wsm::bench {
namespace {

namespace o3r = open3d::pipelines::registration;

struct Converted {
  open3d::geometry::PointCloud target, source;
};

const Converted& converted(const RegistrationPair& p) {
  static const Converted c = [&] {
    open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
    Converted out;
    for (const auto& q : p.icp_target.positions) out.target.points_.push_back(q.cast<double>());
    for (const auto& q : p.icp_source.positions) out.source.points_.push_back(q.cast<double>());
    return out;
  }();
  return c;
}

void bm_open3d_icp(benchmark::State& state, bool point_to_plane) {
  const RegistrationPair* p = pair_or_skip(state);
  if (!p) return;
  const Converted& c = converted(*p);
  const o3r::ICPConvergenceCriteria criteria(1e-6, 1e-6, kMaxIterations);
  o3r::RegistrationResult r;
  for (auto _ : state) {
    if (point_to_plane) {
      open3d::geometry::PointCloud target = c.target;
      target.EstimateNormals(
          open3d::geometry::KDTreeSearchParamHybrid(kNormalRadiusM, kNormalNeighbours));
      r = o3r::RegistrationICP(c.source, target, kMaxCorrespondenceM, Eigen::Matrix4d::Identity(),
                               o3r::TransformationEstimationPointToPlane(), criteria);
    } else {
      r = o3r::RegistrationICP(c.source, c.target, kMaxCorrespondenceM, Eigen::Matrix4d::Identity(),
                               o3r::TransformationEstimationPointToPoint(false), criteria);
    }
    benchmark::DoNotOptimize(r.transformation_);
  }
  core::Pose T = core::Pose::Identity();
  T.matrix() = r.transformation_;
  error_counters(state, *p, T);
  state.counters["inliers"] = static_cast<double>(r.correspondence_set_.size());
}

}  // namespace

void register_open3d() {
  benchmark::RegisterBenchmark("icp_point_to_plane/open3d", bm_open3d_icp, true)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark("icp_point_to_point/open3d", bm_open3d_icp, false)
      ->Unit(benchmark::kMillisecond);
}

}  // namespace wsm::bench
