// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/planes/plane_statistics.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace wsm::planes {

PlaneStatistics PlaneStatistics::of(const core::Cloud& cloud, std::span<const std::uint32_t> indices) {
  PlaneStatistics s;
  for (std::uint32_t i : indices) {
    const Eigen::Vector3f& p = cloud.positions.at(i);
    if (!p.allFinite()) continue;
    s.mean += p.cast<double>();
    s.count += 1;
  }
  if (s.count == 0) return s;
  s.mean /= s.count;
  for (std::uint32_t i : indices) {  // second pass about the mean: no cancellation far from the origin
    const Eigen::Vector3f& p = cloud.positions[i];
    if (!p.allFinite()) continue;
    const Eigen::Vector3d d = p.cast<double>() - s.mean;
    s.scatter += d * d.transpose();
  }
  return s;
}

void PlaneStatistics::merge(const PlaneStatistics& o) {
  if (o.count == 0) return;
  if (count == 0) {
    *this = o;
    return;
  }
  const double n = count + o.count;
  const Eigen::Vector3d delta = o.mean - mean;
  scatter += o.scatter + (count * o.count / n) * delta * delta.transpose();
  mean += (o.count / n) * delta;
  count = n;
}

bool PlaneStatistics::fit(const Eigen::Vector3d& viewpoint, core::Plane& plane, double& rmse_m) const {
  if (count < 3) return false;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter / count);
  const Eigen::Vector3d ev = eig.eigenvalues();
  if (!(ev(2) > 0) || ev(1) < 1e-12 * ev(2)) return false;  // collinear or coincident
  core::Plane p;
  p.normal = eig.eigenvectors().col(0).normalized();
  p.offset = -p.normal.dot(mean);
  plane = p.oriented_towards(viewpoint);
  rmse_m = std::sqrt(std::max(0.0, ev(0)));
  return true;
}

Eigen::Vector3d PlaneStatistics::major_axis() const {
  if (count < 2) return Eigen::Vector3d::Zero();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(scatter);
  return eig.eigenvectors().col(2);
}

}  // namespace wsm::planes
