// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Which of several feature hypotheses the points agree with: the share of source points that
// land on a target point. Repeated texture fools descriptors, not geometry. Private to
// registration.

#include <memory>
#include <span>

#include "point_tree.h"
#include "wsm/core/cloud.h"
#include "wsm/core/pose.h"
#include "wsm/planes/extract_planes.h"

namespace wsm::registration {

class OverlapCheck {
 public:
  /// Even subsamples of both clouds' finite points: `source_samples` to test, `target_points`
  /// in the kd-tree. The source samples are taken off its planes when at least 200 points are:
  /// a transform shifted along a tiled table keeps the table on the table, not the objects on it.
  OverlapCheck(const core::Cloud& target, const core::Cloud& source,
               std::span<const planes::ExtractedPlane> source_planes, std::size_t source_samples = 1500,
               std::size_t target_points = 20000);
  [[nodiscard]] bool usable() const { return samples_.size() >= 10 && targets_.p.size() >= 10; }
  /// Share of the source samples within distance_m + noise_per_m2 × range² of a target point at T.
  [[nodiscard]] double score(const core::Pose& T_target_source, double distance_m, double noise_per_m2) const;

 private:
  std::vector<Eigen::Vector3f> samples_;
  PointSet targets_;
  std::unique_ptr<PointTree> tree_;
};

}  // namespace wsm::registration
