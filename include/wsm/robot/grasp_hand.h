// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A robot's own parallel gripper as a grasp-planning hand (issue 13: "hand geometry from simple
// shapes or a URDF"), so that the grasps seed 002 §IV-C simulates are those of the hand the arm
// carries: the palm and each finger become boxes bounding their URDF collision shapes.

#include "wsm/grasp/hand.h"
#include "wsm/robot/export.h"
#include "wsm/robot/robot_model.h"

namespace wsm::robot {

/// The gripper of `model` (GripperInfo: the finger joints at its tip) as a grasp::Hand named
/// after the robot with one preshape "pinch": each non-finger gripper link (the hand) is a palm
/// box, each finger link a finger box — the boxes bound the links' collision shapes at the
/// model's configured opening (load the model fully open, RobotLoadParams::finger_opening_m
/// < 0, the default) and are aligned with the TCP's axes. Each finger closes across the TCP's y
/// toward its midplane, where the fingers meet. Hand frame: the TCP's axes, origin on the TCP's
/// z axis at the palm boxes' face toward the fingers. Throws std::invalid_argument naming the
/// robot when it has no gripper, a finger without collision shapes, a finger whose box reaches
/// across the midplane, or the hand no shapes behind the fingers.
[[nodiscard]] WSM_ROBOT_EXPORT grasp::Hand grasp_hand(const RobotModel& model, double friction = 0.5);

}  // namespace wsm::robot
