// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/registration/icp.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

#include "wsm/core/organized_normals.h"

#include "point_tree.h"
#include "wsm/planes/normals.h"

namespace wsm::registration {

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}


}  // namespace

RegistrationResult icp(const core::Cloud& target, const core::Cloud& source, const core::Pose& initial,
                       const IcpParams& params) {
  const auto t0 = std::chrono::steady_clock::now();
  RegistrationResult r;
  r.T_target_source = initial;
  target.check_consistent("wsm::registration::icp");
  source.check_consistent("wsm::registration::icp");
  if (params.max_iterations < 1 || !(params.max_correspondence_m > 0) || params.translation_tolerance_m < 0 ||
      params.rotation_tolerance_rad < 0 || params.reject_factor < 0 || params.max_source_points < 1 || params.max_target_points < 1 ||
      params.normal_neighbours < 3) {
    throw std::invalid_argument("wsm::registration::icp: a parameter is out of range");
  }
  const bool to_plane = params.method == IcpMethod::point_to_plane;
  if (target.count_finite() < 10 || source.count_finite() < 10) {  // before any normal is estimated
    r.status = core::StatusCode::too_few_points;
    r.timing.total_ms = ms_since(t0);
    return r;
  }
  // An even subsample of the target, with normals for point-to-plane.
  PointSet tp;
  std::vector<Eigen::Vector3f> tnormals;
  {
    const std::size_t finite = target.count_finite();
    const std::size_t stride = std::max<std::size_t>(1, (finite + params.max_target_points - 1) / params.max_target_points);
    core::Cloud sample;
    for (std::size_t i = 0, k = 0; i < target.size(); ++i) {
      if (!target.is_finite(i) || k++ % stride != 0) continue;
      Eigen::Vector3f n = Eigen::Vector3f::Constant(std::numeric_limits<float>::quiet_NaN());
      if (to_plane && target.has_normals()) {
        n = target.normals[i];
      } else if (to_plane && target.is_organized()) {
        n = core::organized_normal(target, static_cast<int>(i % target.width), static_cast<int>(i / target.width));
      }
      sample.positions.push_back(target.positions[i]);
      tnormals.push_back(n);
    }
    if (to_plane && !target.has_normals() && !target.is_organized()) {
      sample.width = sample.positions.size();
      sample.height = 1;
      tnormals = planes::knn_normals(sample, {.k = params.normal_neighbours, .max_radius_m = 0.05, .threads = 0});
    }
    for (std::size_t i = 0; i < sample.positions.size(); ++i) {
      if (to_plane && !tnormals[i].allFinite()) continue;
      tp.p.push_back(sample.positions[i]);
      if (to_plane) tnormals[tp.p.size() - 1] = tnormals[i];
    }
    tnormals.resize(to_plane ? tp.p.size() : 0);
  }
  std::vector<Eigen::Vector3d> sp;
  const std::size_t finite = source.count_finite();
  const std::size_t stride = std::max<std::size_t>(1, (finite + params.max_source_points - 1) / params.max_source_points);
  for (std::size_t i = 0, k = 0; i < source.size(); ++i) {
    if (!source.is_finite(i)) continue;
    if (k++ % stride == 0) sp.push_back(source.positions[i].cast<double>());
  }
  if (tp.p.size() < 10 || sp.size() < 10) {
    r.status = core::StatusCode::too_few_points;
    r.timing.total_ms = ms_since(t0);
    return r;
  }
  PointTree tree(3, tp, nanoflann::KDTreeSingleIndexAdaptorParams(12));
  tree.buildIndex();
  const double max_d2 = params.max_correspondence_m * params.max_correspondence_m;
  core::Pose T = initial;
  Eigen::Matrix<double, 6, 6> AtA = Eigen::Matrix<double, 6, 6>::Zero();
  for (int it = 0; it < params.max_iterations; ++it) {
    r.iterations = it + 1;
    std::vector<Eigen::Vector3d> src, dst;
    std::vector<Eigen::Vector3d> nrm;
    double sq = 0;
    std::vector<std::pair<std::uint32_t, float>> pairs(sp.size());
    double sum_d = 0;
    std::size_t within = 0;
    for (std::size_t i = 0; i < sp.size(); ++i) {
      pairs[i] = nearest(tree, (T * sp[i]).cast<float>());
      if (pairs[i].second <= max_d2) {
        sum_d += std::sqrt(static_cast<double>(pairs[i].second));
        ++within;
      }
    }
    // Outlier rejection at a multiple of the mean pair distance (seed 002 §IV-A): pairs across
    // occlusion edges and onto other surfaces bias the pose even inside the distance bound.
    double limit2 = max_d2;
    if (params.reject_factor > 0 && within > 0) {
      const double limit = params.reject_factor * sum_d / static_cast<double>(within);
      limit2 = std::min(max_d2, limit * limit);
    }
    for (std::size_t i = 0; i < sp.size(); ++i) {
      const auto [idx, d2] = pairs[i];
      if (d2 > limit2) continue;
      src.push_back(T * sp[i]);
      dst.push_back(tp.p[idx].cast<double>());
      if (!tnormals.empty()) nrm.push_back(tnormals[idx].cast<double>());
      sq += d2;
    }
    r.inliers = src.size();
    if (src.size() < 6) {
      r.status = core::StatusCode::too_few_points;
      r.T_target_source = T;
      r.timing.total_ms = ms_since(t0);
      return r;
    }
    r.rmse_m = std::sqrt(sq / static_cast<double>(src.size()));
    core::Pose dT = core::Pose::Identity();
    if (params.method == IcpMethod::point_to_point) {
      Eigen::Matrix3Xd a(3, src.size()), b(3, src.size());
      for (std::size_t i = 0; i < src.size(); ++i) {
        a.col(static_cast<Eigen::Index>(i)) = src[i];
        b.col(static_cast<Eigen::Index>(i)) = dst[i];
      }
      dT.matrix() = Eigen::umeyama(a, b, false);
      AtA.setZero();
      for (std::size_t i = 0; i < src.size(); ++i) {
        // d(q + ω × q + t)/d(ω, t) = [−[q]×  I].
        const Eigen::Vector3d& q = src[i];
        Eigen::Matrix<double, 3, 6> J;
        J.leftCols<3>() << 0, q.z(), -q.y(), -q.z(), 0, q.x(), q.y(), -q.x(), 0;
        J.rightCols<3>() = Eigen::Matrix3d::Identity();
        AtA += J.transpose() * J;
      }
    } else {
      // Linearized point-to-plane: r_i = n·(q + ω × q + t − d), unknowns x = (ω, t).
      Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
      for (std::size_t i = 0; i < src.size(); ++i) {
        Eigen::Matrix<double, 6, 1> J;
        J.head<3>() = src[i].cross(nrm[i]);
        J.tail<3>() = nrm[i];
        const double res = nrm[i].dot(src[i] - dst[i]);
        A += J * J.transpose();
        g += J * res;
      }
      const Eigen::Matrix<double, 6, 1> x = A.ldlt().solve(-g);
      if (!x.allFinite()) {
        r.status = core::StatusCode::not_converged;
        r.T_target_source = T;
        r.timing.total_ms = ms_since(t0);
        return r;
      }
      const double angle = x.head<3>().norm();
      dT.linear() = angle > 0 ? Eigen::AngleAxisd(angle, x.head<3>() / angle).toRotationMatrix()
                              : Eigen::Matrix3d::Identity();
      dT.translation() = x.tail<3>();
      AtA = A;
    }
    T = dT * T;
    const double dt = dT.translation().norm();
    const double dr = Eigen::AngleAxisd(dT.linear()).angle();
    if (dt < params.translation_tolerance_m && dr < params.rotation_tolerance_rad) {
      r.converged = true;
      break;
    }
  }
  r.T_target_source = T;
  r.status = r.converged ? core::StatusCode::ok : core::StatusCode::not_converged;
  const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(AtA);
  if (lu.isInvertible()) r.covariance = r.rmse_m * r.rmse_m * lu.inverse();
  r.timing.icp_ms = r.timing.total_ms = ms_since(t0);
  return r;
}

}  // namespace wsm::registration
