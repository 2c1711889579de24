// SPDX-License-Identifier: BSD-3-Clause
#include "plane_refinement.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace wsm::registration {

namespace {

struct PlaneTerm {
  Eigen::Vector3d normal;  ///< the target plane n·x + d = 0
  double offset = 0;
  std::vector<Eigen::Vector3d> points;  ///< source plane points, source frame
  double weight = 0;                    ///< per point
};

// Source planes paired with the target plane they lie on at T: normals within the angle (either
// sign: each view orients its planes towards its own sensor) and the source centroid near it.
std::vector<PlaneTerm> pair_planes(const core::Pose& T, std::span<const planes::ExtractedPlane> target_planes,
                                   std::span<const planes::ExtractedPlane> source_planes, const core::Cloud& cloud,
                                   const FeatureRegistrationParams& params) {
  std::vector<PlaneTerm> out;
  const double cos_max = std::cos(params.plane_angle_rad);
  for (const planes::ExtractedPlane& sp : source_planes) {
    if (sp.inliers.size() < 3) continue;
    std::vector<Eigen::Vector3d> pts;
    const std::size_t stride = std::max<std::size_t>(1, sp.inliers.size() / std::max<std::size_t>(1, params.plane_samples));
    Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < sp.inliers.size(); i += stride) {
      const std::uint32_t idx = sp.inliers[i];
      if (idx >= cloud.size() || !cloud.is_finite(idx)) continue;
      pts.push_back(cloud.positions[idx].cast<double>());
      centroid += pts.back();
    }
    if (pts.size() < 3) continue;
    centroid /= static_cast<double>(pts.size());
    const Eigen::Vector3d n = T.linear() * sp.plane.normal;
    const Eigen::Vector3d c = T * centroid;
    double best = params.plane_offset_m;
    const planes::ExtractedPlane* match = nullptr;
    for (const planes::ExtractedPlane& tp : target_planes) {
      if (std::abs(n.dot(tp.plane.normal)) < cos_max) continue;
      const double dist = std::abs(tp.plane.signed_distance(c));
      if (dist < best) {
        best = dist;
        match = &tp;
      }
    }
    if (match == nullptr) continue;
    PlaneTerm term;
    term.normal = match->plane.normal;
    term.offset = match->plane.offset;
    term.weight = params.plane_weight / static_cast<double>(pts.size());
    term.points = std::move(pts);
    out.push_back(std::move(term));
  }
  return out;
}

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

Refinement refine_with_planes(const core::Pose& T0, const std::vector<features::MatchPoint>& pairs,
                              const std::vector<std::uint32_t>& inliers,
                              std::span<const planes::ExtractedPlane> target_planes,
                              std::span<const planes::ExtractedPlane> source_planes, const core::Cloud* source_cloud,
                              const FeatureRegistrationParams& params) {
  Refinement r;
  r.T_target_source = T0;
  std::vector<PlaneTerm> terms;
  if (params.refine_with_planes && source_cloud != nullptr) {
    terms = pair_planes(T0, target_planes, source_planes, *source_cloud, params);
  }
  r.plane_pairs = terms.size();
  core::Pose T = T0;
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  double weighted_sq = 0, weights = 0;
  std::size_t residuals = 0;
  const int rounds = terms.empty() ? 1 : std::max(1, params.refine_iterations);
  for (int it = 0; it <= rounds; ++it) {
    // The last round only linearizes at the result, for the covariance.
    A.setZero();
    Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
    weighted_sq = weights = 0;
    residuals = 0;
    for (const std::uint32_t i : inliers) {
      // Keypoint pair: r = T·b − a, ∂r/∂δ = [−[q]×, I] with q = T·b, δ applied on the left.
      const Eigen::Vector3d q = T * pairs[i].model;
      const Eigen::Vector3d res = q - pairs[i].scene;
      Eigen::Matrix<double, 3, 6> J;
      J.leftCols<3>() = -skew(q);
      J.rightCols<3>() = Eigen::Matrix3d::Identity();
      A += J.transpose() * J;
      g += J.transpose() * res;
      weighted_sq += res.squaredNorm();
      weights += 3;
      residuals += 3;
    }
    for (const PlaneTerm& term : terms) {
      for (const Eigen::Vector3d& p : term.points) {
        // Point on plane: r = n·(T·p) + d, ∂r/∂δ = [q × n, n].
        const Eigen::Vector3d q = T * p;
        const double res = term.normal.dot(q) + term.offset;
        Eigen::Matrix<double, 6, 1> J;
        J.head<3>() = q.cross(term.normal);
        J.tail<3>() = term.normal;
        A += term.weight * J * J.transpose();
        g += term.weight * res * J;
        weighted_sq += term.weight * res * res;
        weights += term.weight;
        ++residuals;
      }
    }
    if (it == rounds || terms.empty()) break;
    const Eigen::Matrix<double, 6, 1> x = A.ldlt().solve(-g);
    if (!x.allFinite()) break;
    core::Pose dT = core::Pose::Identity();
    const double angle = x.head<3>().norm();
    if (angle > 0) dT.linear() = Eigen::AngleAxisd(angle, x.head<3>() / angle).toRotationMatrix();
    dT.translation() = x.tail<3>();
    T = dT * T;
    if (x.norm() < 1e-7) {
      it = rounds - 1;  // converged: one more pass for the covariance
    }
  }
  r.T_target_source = T;
  // σ² per unit weight (keypoint coordinates have weight 1).
  const double dof = static_cast<double>(residuals) - 6;
  const double sigma2 = dof > 0 && weights > 0 ? weighted_sq / weights * static_cast<double>(residuals) / dof : 0;
  const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(A);
  if (lu.isInvertible()) {
    r.covariance = sigma2 * lu.inverse();
  } else {
    r.covariance = Eigen::Matrix<double, 6, 6>::Identity() * std::numeric_limits<double>::infinity();
  }
  return r;
}

}  // namespace wsm::registration
