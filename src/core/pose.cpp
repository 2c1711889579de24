// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/core/pose.h"

#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::core {

Pose make_pose(const Eigen::Vector3d& translation, const Eigen::Quaterniond& rotation) {
  if (!translation.allFinite() || !rotation.coeffs().allFinite() || rotation.norm() < 1e-12) {
    throw std::invalid_argument(
        format_message("wsm::core::make_pose", "translation or quaternion is not finite/zero"));
  }
  Pose pose = Pose::Identity();
  pose.linear() = rotation.normalized().toRotationMatrix();
  pose.translation() = translation;
  return pose;
}

Pose make_pose(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& translation) {
  const double det = rotation.determinant();
  if (!rotation.allFinite() || !translation.allFinite() || std::abs(det - 1.0) > 0.1) {
    throw std::invalid_argument(format_message(
        "wsm::core::make_pose", "rotation is not a rotation matrix (det=", det, ")"));
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(rotation, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Pose pose = Pose::Identity();
  pose.linear() = svd.matrixU() * svd.matrixV().transpose();
  pose.translation() = translation;
  return pose;
}

double rotation_error_rad(const Pose& a, const Pose& b) {
  const Eigen::Matrix3d r = a.linear().transpose() * b.linear();
  const double c = std::clamp((r.trace() - 1.0) / 2.0, -1.0, 1.0);
  return std::acos(c);
}

double translation_error_m(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}

bool is_rigid(const Pose& pose, double tolerance) {
  if (!pose.matrix().allFinite()) return false;
  const Eigen::Matrix3d r = pose.linear();
  return (r.transpose() * r - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= tolerance &&
         std::abs(r.determinant() - 1.0) <= tolerance;
}

Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  const Eigen::Vector3d z = (target - eye).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());
  if (x.norm() < 1e-9) x = Eigen::Vector3d::UnitX();  // looking straight down or up
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Pose T = Pose::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

}  // namespace wsm::core
