// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// wsm's own arm, so that the planner and its tests need no robot files.

#include <string_view>

#include "wsm/robot/export.h"

namespace wsm::robot {

/// URDF of "wsm_arm": a 7-DOF arm with the public kinematic parameters of the KUKA LBR iiwa 14
/// (base → shoulder 0.36 m, shoulder → elbow 0.42 m, elbow → wrist 0.40 m, wrist → flange
/// 0.126 m; axes z, y, z, y, z, y, z, all link frames parallel to the base at q = 0, so the arm
/// stands straight up; limits ±170°, ±120°, ±170°, ±120°, ±170°, ±120°, ±175°), primitive
/// collision shapes (cylinders and spheres of radius 0.065-0.09 m around the links), and the
/// parallel-jaw gripper of wsm::access::GripperParams' defaults: a 0.07 × 0.07 × 0.10 m wrist
/// box on the flange, a 0.06 × 0.105 × 0.04 m palm, two 0.02 × 0.01 × 0.05 m fingers on
/// prismatic joints along ±y (0 to 42.5 mm each: an 85 mm stroke; the inner faces touch at
/// 0). Link "wsm_hand" has +z along the approach; the TCP is 0.19 m in front of the flange.
[[nodiscard]] WSM_ROBOT_EXPORT std::string_view builtin_urdf();

}  // namespace wsm::robot
