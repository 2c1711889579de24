// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What of the workspace model is an obstacle to a hand reaching the target: the planes as solid
// slabs, and which octree leaves count (the policy for unknown space, the locality sphere, the
// target's own cells). Shared by the accessibility analysis (module access), which renders
// them, and the collision world of the planner (module plan), which checks them, so that the
// straight lines the first guarantees are checked against the same obstacles by the second.
#include <Eigen/Geometry>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/mesh.h"
#include "wsm/core/plane.h"
#include "wsm/core/pose.h"
#include "wsm/octree/build.h"
#include "wsm/octree/octree.h"
#include "wsm/scene/export.h"

namespace wsm::scene {

/// A solid slab for a plane: the bounded hull (or, for an unbounded plane, a square of side
/// `2·half_size_m` around the projection of `near_point`) extruded `thickness_m` against the
/// normal, so that a gripper pushed into a table meets the table's front face. A closed convex
/// prism, counter-clockwise seen from outside.
[[nodiscard]] WSM_SCENE_EXPORT core::Mesh plane_slab(const core::Plane& plane, double thickness_m,
                                                     const Eigen::Vector3d& near_point, double half_size_m);

/// How much of an octree leaf is an obstacle.
enum class CellUse { none, whole, part };

/// Which octree leaves are obstacles around a target: leaves in `states` (occupied, plus unknown
/// when unknown space counts as an obstacle) that overlap the locality `sphere`, except those
/// wholly inside the target's box grown by the pose's uncertainty (`exclude_occupied` for
/// occupied leaves, `exclude_unknown` — larger, as free-space carving leaves an unknown shell
/// around every measured surface — for unknown ones; boxes in the target's frame). Those are the
/// target's own: its points the masking missed and its hidden inside. A leaf straddling the box
/// is `part`: split() gives its pieces outside.
struct WSM_SCENE_EXPORT ObstacleCellFilter {
  octree::StateMask states;
  octree::LocalitySphere sphere;
  core::Pose T_target_world = core::Pose::Identity();
  core::Bounds3 exclude_occupied, exclude_unknown;

  /// The filter for `target_bounds` (object frame) at `T_world_target`, each box grown by its
  /// margin; `unknown_is_obstacle` adds the unknown leaves to the occupied ones.
  [[nodiscard]] static ObstacleCellFilter around_target(const core::Bounds3& target_bounds,
                                                        const core::Pose& T_world_target,
                                                        const octree::LocalitySphere& sphere,
                                                        bool unknown_is_obstacle, double occupied_margin_m,
                                                        double unknown_margin_m);

  [[nodiscard]] const core::Bounds3& exclude(octree::CellState s) const {
    return s == octree::CellState::occupied ? exclude_occupied : exclude_unknown;
  }
  /// 0 when the world box `b` is outside `box` (target frame), 1 when it straddles it, 2 inside.
  [[nodiscard]] int inside(const Eigen::AlignedBox3d& b, const core::Bounds3& box) const;
  [[nodiscard]] CellUse use(const octree::Cell& c) const;
  /// The pieces of a `part` leaf box `b` (state `state`) that are obstacles: split down to
  /// cells of edge `finest_m`, those wholly inside the excluded box left out, the rest clipped
  /// to `clip` and appended to `out`.
  void split(const Eigen::AlignedBox3d& b, octree::CellState state, double finest_m, const Eigen::AlignedBox3d& clip,
             std::vector<Eigen::AlignedBox3d>& out) const;
};

}  // namespace wsm::scene
