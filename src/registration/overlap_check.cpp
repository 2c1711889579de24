// SPDX-License-Identifier: BSD-3-Clause
#include "overlap_check.h"

#include <algorithm>

namespace wsm::registration {

namespace {

std::vector<Eigen::Vector3f> even_sample(const core::Cloud& c, std::size_t count, const std::vector<std::uint8_t>* skip = nullptr) {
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

OverlapCheck::OverlapCheck(const core::Cloud& target, const core::Cloud& source,
                           std::span<const planes::ExtractedPlane> source_planes, std::size_t source_samples,
                           std::size_t target_points) {
  std::vector<std::uint8_t> on_plane(source.size(), 0);
  std::size_t off_plane = source.count_finite();
  for (const planes::ExtractedPlane& p : source_planes) {
    for (const std::uint32_t i : p.inliers) {
      if (i < on_plane.size() && on_plane[i] == 0 && source.is_finite(i)) {
        on_plane[i] = 1;
        --off_plane;
      }
    }
  }
  samples_ = off_plane >= 200 ? even_sample(source, source_samples, &on_plane) : even_sample(source, source_samples);
  targets_.p = even_sample(target, target_points);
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
