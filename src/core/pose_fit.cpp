// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/core/pose_fit.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <limits>

namespace wsm::core {

std::optional<core::Pose> horn_pose(std::span<const Eigen::Vector3d> model, std::span<const Eigen::Vector3d> scene) {
  const std::size_t n = model.size();
  if (n < 3 || scene.size() != n) return std::nullopt;
  Eigen::Vector3d cm = Eigen::Vector3d::Zero(), cs = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    if (!model[i].allFinite() || !scene[i].allFinite()) return std::nullopt;
    cm += model[i];
    cs += scene[i];
  }
  cm /= static_cast<double>(n);
  cs /= static_cast<double>(n);
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();  // Σ (m − m̄)(s − s̄)ᵀ
  Eigen::Matrix3d Cm = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d a = model[i] - cm, b = scene[i] - cs;
    S += a * b.transpose();
    Cm += a * a.transpose();
  }
  // Collinear (or coincident) model points: the second-largest spread is ~0.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> spread(Cm);
  const double scale2 = spread.eigenvalues()(2);
  if (!(scale2 > 0) || spread.eigenvalues()(1) < 1e-10 * scale2 + 1e-16) return std::nullopt;
  // Horn's symmetric 4 × 4 matrix; its dominant eigenvector is the rotation quaternion (w, x, y, z).
  Eigen::Matrix4d N;
  N << S(0, 0) + S(1, 1) + S(2, 2), S(1, 2) - S(2, 1), S(2, 0) - S(0, 2), S(0, 1) - S(1, 0),
      S(1, 2) - S(2, 1), S(0, 0) - S(1, 1) - S(2, 2), S(0, 1) + S(1, 0), S(2, 0) + S(0, 2),
      S(2, 0) - S(0, 2), S(0, 1) + S(1, 0), -S(0, 0) + S(1, 1) - S(2, 2), S(1, 2) + S(2, 1),
      S(0, 1) - S(1, 0), S(2, 0) + S(0, 2), S(1, 2) + S(2, 1), -S(0, 0) - S(1, 1) + S(2, 2);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> es(N);
  const Eigen::Vector4d q = es.eigenvectors().col(3);
  const Eigen::Quaterniond rot(q(0), q(1), q(2), q(3));
  core::Pose T = core::Pose::Identity();
  T.linear() = rot.normalized().toRotationMatrix();
  T.translation() = cs - T.linear() * cm;
  return T;
}

Eigen::Matrix<double, 6, 6> pose_covariance(const core::Pose& T, std::span<const Eigen::Vector3d> model,
                                            std::span<const Eigen::Vector3d> scene) {
  Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
  double sum2 = 0;
  const std::size_t n = std::min(model.size(), scene.size());
  // Rotations about the pairs' centroid: about the scene origin (a metre away) the rotation's
  // lever arm would fold into the translation's uncertainty.
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) c += T * model[i];
  if (n > 0) c /= static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = T * model[i] - c;
    Eigen::Matrix<double, 3, 6> J;
    J.leftCols<3>() << 0, p.z(), -p.y(), -p.z(), 0, p.x(), p.y(), -p.x(), 0;  // −[p]×
    J.rightCols<3>().setIdentity();
    H += J.transpose() * J;
    sum2 += (p + c - scene[i]).squaredNorm();
  }
  const double dof = 3.0 * static_cast<double>(n) - 6.0;
  Eigen::Matrix<double, 6, 6> cov = Eigen::Matrix<double, 6, 6>::Zero();
  const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(H);
  if (dof <= 0 || lu.rank() < 6) {
    cov.diagonal().setConstant(std::numeric_limits<double>::infinity());
    return cov;
  }
  return (sum2 / dof) * lu.inverse();
}

}  // namespace wsm::core
