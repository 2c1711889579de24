// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Parallel-jaw grasp candidates on shape primitives (seed 002 §IV-C: "starting positions and
// approach directions are generated from these primitive shapes"): for each primitive type the
// approaches a person would use — across a box's faces with the jaws aligned to its edges,
// around a cylinder's side and down its axis, radially on a sphere — with the jaws closed until
// they touch the primitive, and each grasp scored by its wrench-space epsilon (wrench_space.h)
// with finger-pad (soft-finger) contacts.

#include <string>
#include <vector>

#include "wsm/core/pose.h"
#include "wsm/grasp/export.h"
#include "wsm/grasp/primitives.h"
#include "wsm/grasp/wrench_space.h"

namespace wsm::grasp {

/// A two-finger parallel gripper (the defaults: Franka Emika's hand).
struct ParallelJawHand {
  double max_opening_m = 0.08;    ///< widest gap between the pads
  double finger_length_m = 0.045; ///< how far the pads reach beyond the palm
  double pad_depth_m = 0.018;     ///< pad extent along the approach; contacts sit at its middle
  double friction = 0.5;
  double torsion_per_force_m = 0.005;  ///< pad torsional friction (soft finger)
};

struct GraspGenParams {
  int around_steps = 8;     ///< approach directions around a cylinder's axis or a sphere's equator
  int offset_steps = 3;     ///< positions along the free edge or the axis
  int cone_edges = 8;
  double clearance_m = 0.005;  ///< the jaws open this much wider than the object before closing
};

/// A grasp in the primitive's frame. Grasp frame: z is the approach (from the palm toward the
/// object), y the closing direction (from one pad to the other), origin midway between the pads'
/// contact points.
struct GraspCandidate {
  core::Pose T_primitive_grasp = core::Pose::Identity();
  double opening_m = 0;  ///< gap between the pads at contact
  std::string preshape;  ///< "pinch-box-face", "pinch-cylinder-side", "pinch-cylinder-top", "pinch-sphere"
  std::vector<Contact> contacts;
  GraspQuality quality;
};

/// The candidates for one primitive, best epsilon first; empty when the primitive is wider
/// than the hand opens everywhere (or the pads cannot reach a graspable part). Throws
/// std::invalid_argument for bad hand or generation parameters or a primitive of non-finite or
/// negative size.
[[nodiscard]] WSM_GRASP_EXPORT std::vector<GraspCandidate> parallel_jaw_grasps(const Primitive& primitive,
                                                                               const ParallelJawHand& hand = {},
                                                                               const GraspGenParams& params = {});

}  // namespace wsm::grasp
