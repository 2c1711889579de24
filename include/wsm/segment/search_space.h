// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "wsm/core/plane.h"
#include "wsm/segment/export.h"

namespace wsm::segment {

struct SearchSpaceParams {
  double max_height_m = 0.3;      ///< the target object's height (seed 000 §3.2)
  double below_table_m = 0.01;    ///< tolerance below the plane (≈ τ): points on the table count
  double margin_m = 0.05;         ///< the table polygon grown by this
};

struct SearchSpace {
  std::vector<std::uint32_t> kept;  ///< indices into the keypoints, ascending
  std::size_t total = 0;            ///< keypoints given
};

/// Search-space reduction (seed 000 §3.2, seed 001 §IV step 1): keeps the 3D keypoints (their
/// positions, NaN allowed and dropped) that lie within the target's height above some bounded
/// table — height in [−below_table_m, max_height_m], projection inside the table polygon grown
/// by margin_m. Tables without a hull of 3 vertices are skipped. Throws std::invalid_argument
/// for negative heights or margin.
[[nodiscard]] WSM_SEGMENT_EXPORT SearchSpace reduce_search_space(std::span<const Eigen::Vector3f> keypoints,
                                                                 std::span<const core::Plane> tables,
                                                                 const SearchSpaceParams& params = {});

}  // namespace wsm::segment
