// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Approach directions and starting positions generated from a shape primitive (seed 002 §IV-C:
// "starting positions and approach directions are generated from these primitive shapes"), the
// ones a person would use: across a box's faces with the hand aligned to its edges, around a
// cylinder's side and down its axis from either cap, radially on a sphere. One generator for
// every hand: the analytic parallel-jaw candidates (parallel_jaw.h) and the grasps simulated
// against a mesh (mesh_grasp.h) both start from these.

#include <string_view>
#include <vector>

#include "wsm/core/pose.h"
#include "wsm/grasp/export.h"
#include "wsm/grasp/primitives.h"

namespace wsm::grasp {

enum class ApproachKind { box_face, cylinder_side, cylinder_top, sphere };

/// "box-face", "cylinder-side", "cylinder-top", "sphere".
[[nodiscard]] WSM_GRASP_EXPORT std::string_view to_string(ApproachKind kind);

struct ApproachParams {
  int around_steps = 8;  ///< directions around a cylinder's axis or a sphere's equator (>= 1)
  int offset_steps = 3;  ///< positions along a box's free edge or a cylinder's axis (>= 1)
  /// Those positions stay this far inside the edge's or the axis's ends (the middle alone when
  /// the primitive is shorter than twice this).
  double offset_margin_m = 0.009;
  /// The grasp centre sits this far inside the face or cap the palm approaches (at most half
  /// the primitive's extent along the approach).
  double grip_depth_m = 0.009;
};

/// One approach. Grasp frame (as GraspCandidate's): z the approach direction (palm toward the
/// object), y the closing direction, x = y × z; origin the grasp centre inside the primitive.
struct Approach {
  core::Pose T_primitive_grasp = core::Pose::Identity();
  /// Distance from the centre to the primitive's surface along ±y (half the width to close on).
  double half_width_m = 0;
  ApproachKind kind = ApproachKind::box_face;
};

/// The approaches to one primitive, in its own frame, in a fixed order:
/// - box: for each closing axis and each other axis as the approach, both signs of the
///   approach, `offset_steps` positions along the remaining (free) edge — x of the grasp frame
///   then runs along that edge;
/// - cylinder: `around_steps` radial directions, each at `offset_steps` heights (closing
///   tangential, x along the axis); and down the axis from either cap with the closing along
///   the first ⌈around_steps / 2⌉ radial directions (a half turn covers every closing line);
/// - sphere: radial from `around_steps` azimuths at elevations −0.6, 0, +0.6 rad.
/// A zero extent gives approaches with half_width_m = 0 (the caller decides whether a flat
/// primitive is graspable). Throws std::invalid_argument for steps < 1, a negative or
/// non-finite margin or depth, or a primitive of non-finite or negative size or non-finite pose.
[[nodiscard]] WSM_GRASP_EXPORT std::vector<Approach> primitive_approaches(
    const Primitive& primitive, const ApproachParams& params = {});

}  // namespace wsm::grasp
