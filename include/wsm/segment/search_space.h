// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/plane.h"
#include "wsm/planes/extract_planes.h"
#include "wsm/segment/export.h"
#include "wsm/segment/table_scene.h"

namespace wsm::segment {

struct SearchSpaceParams {
  double max_height_m = 0.3;      ///< the target object's height (seed 000 §3.2)
  double below_table_m = 0.01;    ///< tolerance below the plane (≈ τ): points on the table count
  /// Keypoints nearer the table than this are the table's own texture, not an object's, and
  /// are dropped when > 0 (a printed cloth holds most of a tabletop view's keypoints; objects
  /// lose only the features of their bottom centimetre). Overrides below_table_m.
  double min_height_m = 0.0;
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

struct TableSearchParams {
  planes::PlaneExtractionParams planes{};
  TableParams table{};
  SearchSpaceParams search{};
};

/// The search space of one view, end to end: planes of the cloud, the table among them, and the
/// keypoints within the object height above it.
struct TableSearch {
  SearchSpace space;          ///< all finite keypoints when no table was found
  TableChoice table;          ///< status not_found when no plane qualifies
  std::optional<core::Plane> table_plane;
  double planes_ms = 0, search_ms = 0;
};

/// Extracts planes (organized clouds: triangle-fan normals; unorganized: k-NN normals), selects
/// the table seen from the cloud's sensor and reduces `keypoints` (positions in the cloud's
/// frame) to its search space. Throws as extract_planes and reduce_search_space do.
[[nodiscard]] WSM_SEGMENT_EXPORT TableSearch table_search_space(const core::Cloud& cloud,
                                                                std::span<const Eigen::Vector3f> keypoints,
                                                                const TableSearchParams& params = {});

}  // namespace wsm::segment
