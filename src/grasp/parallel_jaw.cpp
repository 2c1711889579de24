// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/grasp/parallel_jaw.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "wsm/grasp/approaches.h"

namespace wsm::grasp {

namespace {

// Contacts on the primitive where the jaws, closing along the approach's y onto surfaces
// half_width either side of its centre, touch; the normals point back toward the centre line.
GraspCandidate candidate(const Approach& a, const Primitive& primitive, const ParallelJawHand& hand,
                         const GraspGenParams& params) {
  GraspCandidate g;
  g.T_primitive_grasp = a.T_primitive_grasp;
  const Eigen::Vector3d centre = a.T_primitive_grasp.translation();
  const Eigen::Vector3d y = a.T_primitive_grasp.linear().col(1);
  g.opening_m = 2 * a.half_width_m;
  g.preshape = "pinch-" + std::string(to_string(a.kind));
  g.contacts = {{centre - a.half_width_m * y, y}, {centre + a.half_width_m * y, -y}};
  WrenchSpaceParams wp;
  wp.model = ContactModel::soft_finger;
  wp.friction = hand.friction;
  wp.torsion_per_force_m = hand.torsion_per_force_m;
  wp.cone_edges = params.cone_edges;
  wp.center = Eigen::Vector3d::Zero();  // the primitive's centre (its frame's origin)
  wp.torque_scale_m = 0.5 * primitive.size.norm();
  g.quality = grasp_quality(g.contacts, wp);
  return g;
}

}  // namespace

std::vector<GraspCandidate> parallel_jaw_grasps(const Primitive& primitive, const ParallelJawHand& hand,
                                                const GraspGenParams& params) {
  if (!(hand.max_opening_m > 0) || !(hand.finger_length_m > 0) || !(hand.pad_depth_m > 0) ||
      hand.pad_depth_m > hand.finger_length_m || !(hand.friction >= 0) || !(hand.torsion_per_force_m >= 0) ||
      !std::isfinite(hand.max_opening_m + hand.finger_length_m + hand.friction + hand.torsion_per_force_m)) {
    throw std::invalid_argument(
        "[wsm::grasp::parallel_jaw_grasps] the hand needs max_opening_m, finger_length_m, pad_depth_m > 0 "
        "(pad_depth_m <= finger_length_m), friction and torsion_per_force_m >= 0, all finite");
  }
  if (params.around_steps < 1 || params.offset_steps < 1 || params.cone_edges < 3 || !(params.clearance_m >= 0)) {
    throw std::invalid_argument(
        "[wsm::grasp::parallel_jaw_grasps] around_steps and offset_steps must be >= 1, cone_edges >= 3, clearance_m >= 0");
  }
  if (!primitive.size.allFinite() || (primitive.size.array() < 0).any() || !primitive.T_frame_primitive.matrix().allFinite()) {
    throw std::invalid_argument("[wsm::grasp::parallel_jaw_grasps] the primitive's size and pose must be finite, size >= 0");
  }
  // The pads' middle sits half a pad inside the surface the palm approaches, and positions
  // along an edge or axis keep the whole pad on the primitive.
  ApproachParams ap;
  ap.around_steps = params.around_steps;
  ap.offset_steps = params.offset_steps;
  ap.offset_margin_m = hand.pad_depth_m / 2;
  ap.grip_depth_m = hand.pad_depth_m / 2;
  std::vector<GraspCandidate> out;
  for (const Approach& a : primitive_approaches(primitive, ap)) {
    // The jaws open `clearance_m` wider than the object before closing.
    if (!(a.half_width_m > 0) || 2 * a.half_width_m + params.clearance_m > hand.max_opening_m) continue;
    out.push_back(candidate(a, primitive, hand, params));
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const GraspCandidate& a, const GraspCandidate& c) { return a.quality.epsilon > c.quality.epsilon; });
  return out;
}

}  // namespace wsm::grasp
