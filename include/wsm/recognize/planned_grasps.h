// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The grasp database of seed 002 §IV-C ("good grasps go into a grasp database that is searched at
// run time"): parallel-jaw grasps planned offline on an object's shape primitives, scored by
// their wrench-space epsilon and stored with the object (ObjectEntry::grasps) in the gripper
// frame that the accessibility analysis moves (access::GripperParams: origin midway between the
// fingertips). The same conversion gives the on-the-fly grasps of an unknown cluster's bounding
// volume (the fast path: primitives only).

#include <cstdint>
#include <vector>

#include "wsm/core/mesh.h"
#include "wsm/grasp/parallel_jaw.h"
#include "wsm/grasp/primitives.h"
#include "wsm/recognize/export.h"
#include "wsm/recognize/object_database.h"

namespace wsm::recognize {

struct GraspPlanParams {
  grasp::ParallelJawHand hand{};        ///< the jaws (max_opening_m: the arm's gripper's stroke)
  grasp::GraspGenParams generation{};
  grasp::PrimitiveFitParams fit{};
  std::size_t surface_samples = 3000;   ///< points sampled on a mesh to fit its primitives
  std::uint64_t seed = 1;               ///< of the surface samples
  std::size_t max_grasps = 20;          ///< the best N are kept
  /// Keep only grasps in force closure (a database of grasps that cannot resist every
  /// disturbance would hand the planner grasps that may drop the object).
  bool force_closure_only = true;
};

/// The fast path's preset, for an unknown cluster's bounding volume at run time (seed 002 §IV-B):
/// friction cones of 4 edges instead of 8 — the 6D hull of a two-pad pinch has 12 wrenches
/// instead of 20, about 8 times faster here, with an epsilon 3 % lower (the pyramid inscribed in
/// the cone is smaller) — and one position per free edge or axis instead of three. A bounding
/// volume is centimetres off the object it stands for; finer sampling of it buys nothing.
[[nodiscard]] WSM_RECOGNIZE_EXPORT GraspPlanParams fast_grasp_params();

/// The planned grasps on `primitive` (given in the object frame), best epsilon first, at most
/// params.max_grasps: T_object_gripper with the gripper origin at the fingertips (half a pad
/// beyond the pads' contact midpoint along the approach), width_m the gap at contact, quality
/// the epsilon over the best one's (1 for the best), and epsilon, volume, force closure and
/// preshape from the wrench space. Empty when the primitive is wider than the jaws everywhere.
/// Throws std::invalid_argument for invalid hand or generation parameters (see
/// grasp::parallel_jaw_grasps) or max_grasps = 0.
[[nodiscard]] WSM_RECOGNIZE_EXPORT std::vector<Grasp> grasps_on_primitive(const grasp::Primitive& primitive,
                                                                          const GraspPlanParams& params = {});

/// Offline planning for a mesh (object frame): its surface sampled, the primitives fitted
/// (grasp::fit_primitives), the grasps on the best-fitting one (grasps_on_primitive). The
/// primitives, best first, go to `primitives` when given. Throws std::invalid_argument for an
/// empty mesh or bad parameters.
[[nodiscard]] WSM_RECOGNIZE_EXPORT std::vector<Grasp> plan_object_grasps(const core::Mesh& mesh,
                                                                         const GraspPlanParams& params = {},
                                                                         std::vector<grasp::Primitive>* primitives = nullptr);

}  // namespace wsm::recognize
