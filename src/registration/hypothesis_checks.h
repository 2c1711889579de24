// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Which of several feature hypotheses the points agree with. Repeated texture (a tiled floor, a
// printed cloth, a row of equal boxes) fools descriptors, not geometry: a transform shifted by a
// tile puts the source's objects where the target saw through to the table behind them.
// Private to registration.

#include <memory>
#include <span>
#include <vector>

#include "point_tree.h"
#include "wsm/core/cloud.h"
#include "wsm/core/pose.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/registration/register_views.h"

namespace wsm::registration {

/// An even subsample of about `count` finite source points, taken off its planes when at least
/// 200 points are (a shift along a tiled table keeps the table on the table, not the objects on it).
[[nodiscard]] std::vector<Eigen::Vector3f> off_plane_samples(const core::Cloud& source,
                                                             std::span<const planes::ExtractedPlane> planes,
                                                             std::size_t count);

/// Free-space test against a depth view of the target: the share of the samples that, moved by
/// T, lie in front of the surface the target's camera measured along their ray (it saw through
/// them: a contradiction), among those inside its image with a measurement there.
class FreeSpaceCheck {
 public:
  FreeSpaceCheck(const DepthReference& reference, std::vector<Eigen::Vector3f> samples);
  /// −1 when no sample projects onto a measured pixel.
  [[nodiscard]] double violations(const core::Pose& T_target_source, double distance_m, double noise_per_m2) const;

 private:
  DepthReference ref_;
  std::vector<Eigen::Vector3f> samples_;
};

/// Without a depth view of the target: the share of the samples that land within a distance of
/// a target point (kd-tree over an even subsample of `target_points` of them).
class OverlapCheck {
 public:
  OverlapCheck(const core::Cloud& target, std::vector<Eigen::Vector3f> samples, std::size_t target_points = 20000);
  [[nodiscard]] bool usable() const { return samples_.size() >= 10 && targets_.p.size() >= 10; }
  [[nodiscard]] double score(const core::Pose& T_target_source, double distance_m, double noise_per_m2) const;

 private:
  std::vector<Eigen::Vector3f> samples_;
  PointSet targets_;
  std::unique_ptr<PointTree> tree_;
};

}  // namespace wsm::registration
