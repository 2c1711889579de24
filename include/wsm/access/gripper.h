// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The parallel-jaw gripper that the accessibility analysis moves along straight lines (seed 000
// §4: "the gripper should be fully visible at a grasp point").

#include "wsm/access/export.h"
#include "wsm/core/mesh.h"
#include "wsm/grasp/parallel_jaw.h"

namespace wsm::access {

/// A parallel-jaw gripper made of boxes. Gripper frame: origin midway between the fingertips,
/// +z the approach (from the palm toward the fingertips, into the object), +y the closing
/// axis, +x across the fingers. The fingers span z ∈ [−finger_length_m, 0]; the palm lies
/// behind them, the wrist (the arm's last link, which follows the hand down the same line)
/// behind the palm. Defaults: an 85 mm stroke (a Robotiq 2F-85; the Franka hand has 80 mm, and
/// the object database's default directions assume 85 mm), fingers 2 cm wide and 5 cm long.
struct GripperParams {
  double max_opening_m = 0.085;     ///< jaw stroke: widest gap between the fingers
  double finger_length_m = 0.05;    ///< along z
  double finger_width_m = 0.02;     ///< along x
  double finger_thickness_m = 0.01; ///< along y
  double palm_width_m = 0.06;       ///< along x (along y it spans the open fingers)
  double palm_depth_m = 0.04;       ///< along z
  double wrist_size_m = 0.07;       ///< square cross-section
  double wrist_length_m = 0.10;     ///< along z, behind the palm (0: no wrist)

  /// Throws std::invalid_argument naming `where` unless every size is finite and > 0
  /// (wrist_length_m ≥ 0).
  void validate(const char* where) const;
  /// z of the palm's face toward the fingers (the fingers' root), in the gripper frame.
  [[nodiscard]] double palm_face_z() const { return -finger_length_m; }
};

/// The gripper's boxes as one mesh in the gripper frame, fingers `opening_m` apart (inner
/// faces at y = ±opening_m / 2). Throws std::invalid_argument for invalid params or an
/// opening outside (0, max_opening_m].
[[nodiscard]] WSM_ACCESS_EXPORT core::Mesh parallel_jaw_mesh(const GripperParams& params, double opening_m);

/// The hand that plans grasps for this gripper (seed 002 §IV-C, the on-the-fly grasps of a
/// bounding volume): the same stroke and finger length; the pads, which the boxes do not
/// describe, are the planner's defaults (grasp::ParallelJawHand: 18 mm deep, friction 0.5,
/// soft-finger torsion), the pad depth at most the finger length. Throws
/// std::invalid_argument for invalid params.
[[nodiscard]] WSM_ACCESS_EXPORT grasp::ParallelJawHand planning_hand(const GripperParams& params);

}  // namespace wsm::access
