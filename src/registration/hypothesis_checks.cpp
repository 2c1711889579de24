// SPDX-License-Identifier: BSD-3-Clause
#include "hypothesis_checks.h"

#include <algorithm>
#include <cmath>

namespace wsm::registration {

namespace {

std::vector<Eigen::Vector3f> even_sample(const core::Cloud& c, std::size_t count, const std::vector<std::uint8_t>* skip) {
  std::vector<Eigen::Vector3f> out;
  std::size_t usable = 0;
  for (std::size_t i = 0; i < c.size(); ++i) usable += c.is_finite(i) && (skip == nullptr || (*skip)[i] == 0) ? 1 : 0;
  if (usable == 0 || count == 0) return out;
  const std::size_t stride = std::max<std::size_t>(1, usable / count);
  for (std::size_t i = 0, k = 0; i < c.size(); ++i) {
    if (!c.is_finite(i) || (skip != nullptr && (*skip)[i] != 0)) continue;
    if (k++ % stride == 0) out.push_back(c.positions[i]);
  }
  return out;
}

}  // namespace

std::vector<Eigen::Vector3f> off_plane_samples(const core::Cloud& source, std::span<const planes::ExtractedPlane> planes,
                                               std::size_t count) {
  std::vector<std::uint8_t> on_plane(source.size(), 0);
  std::size_t off_plane = source.count_finite();
  for (const planes::ExtractedPlane& p : planes) {
    for (const std::uint32_t i : p.inliers) {
      if (i < on_plane.size() && on_plane[i] == 0 && source.is_finite(i)) {
        on_plane[i] = 1;
        --off_plane;
      }
    }
  }
  return off_plane >= 200 ? even_sample(source, count, &on_plane) : even_sample(source, count, nullptr);
}

FreeSpaceCheck::FreeSpaceCheck(const DepthReference& reference, std::vector<Eigen::Vector3f> samples)
    : ref_(reference), samples_(std::move(samples)) {}

double FreeSpaceCheck::violations(const core::Pose& T, double distance_m, double noise_per_m2) const {
  const core::Cloud& depth = *ref_.cloud;
  const core::Pose T_camera_source = ref_.T_target_camera.inverse() * T;
  const Eigen::Matrix3f R = T_camera_source.linear().cast<float>();
  const Eigen::Vector3f t = T_camera_source.translation().cast<float>();
  std::size_t seen = 0, through = 0;
  for (const Eigen::Vector3f& p : samples_) {
    const Eigen::Vector3f q = R * p + t;
    if (!(q.z() > 0.05f)) continue;
    const long u = std::lround(ref_.camera.fx * q.x() / q.z() + ref_.camera.cx);
    const long v = std::lround(ref_.camera.fy * q.y() / q.z() + ref_.camera.cy);
    if (u < 0 || v < 0 || u >= static_cast<long>(depth.width) || v >= static_cast<long>(depth.height)) continue;
    const Eigen::Vector3f& m = depth.positions[static_cast<std::size_t>(v) * depth.width + static_cast<std::size_t>(u)];
    if (!m.allFinite()) continue;
    ++seen;
    const double tol = distance_m + noise_per_m2 * static_cast<double>(q.squaredNorm());
    if (static_cast<double>(q.z()) < static_cast<double>(m.z()) - tol) ++through;
  }
  return seen == 0 ? -1.0 : static_cast<double>(through) / static_cast<double>(seen);
}

OverlapCheck::OverlapCheck(const core::Cloud& target, std::vector<Eigen::Vector3f> samples, std::size_t target_points)
    : samples_(std::move(samples)) {
  targets_.p = even_sample(target, target_points, nullptr);
  if (!usable()) return;
  tree_ = std::make_unique<PointTree>(3, targets_, nanoflann::KDTreeSingleIndexAdaptorParams(12));
  tree_->buildIndex();
}

double OverlapCheck::score(const core::Pose& T, double distance_m, double noise_per_m2) const {
  if (!usable()) return 0;
  const Eigen::Matrix3f R = T.linear().cast<float>();
  const Eigen::Vector3f t = T.translation().cast<float>();
  std::size_t hits = 0;
  for (const Eigen::Vector3f& p : samples_) {
    const double tol = distance_m + noise_per_m2 * static_cast<double>(p.squaredNorm());
    if (nearest(*tree_, R * p + t).second <= tol * tol) ++hits;
  }
  return static_cast<double>(hits) / static_cast<double>(samples_.size());
}

}  // namespace wsm::registration
