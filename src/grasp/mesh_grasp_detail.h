// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What simulate_grasp and plan_mesh_grasps share: the parameter checks and the simulation
// itself, without re-validating the hand for every candidate.

#include "wsm/grasp/mesh_grasp.h"

namespace wsm::grasp::detail {

/// Throws std::invalid_argument naming `where` for a parameter out of range.
void validate_mesh_grasp_params(const MeshGraspParams& params, const char* where);

/// simulate_grasp on a validated hand, preshape and rigid start pose. `score_partial`: also
/// score a grasp that some finger missed (the planner drops those unscored: the wrench hull is
/// most of a simulation's time).
[[nodiscard]] MeshGrasp simulate(const MeshGraspTarget& target, const Hand& hand,
                                 const Preshape& preshape, const core::Pose& T_start,
                                 const MeshGraspParams& params, bool score_partial);

}  // namespace wsm::grasp::detail
