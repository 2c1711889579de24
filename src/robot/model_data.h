// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// RobotModel's shared immutable data (private).

#include <string>
#include <vector>

#include "wsm/robot/robot_model.h"

namespace wsm::robot {

/// One movable joint of the chain base → tip, for the TCP-only forward kinematics:
/// T_base_child = T_base_parent * T_fixed * M(q[i]), where T_fixed gathers the fixed joints
/// since the previous movable joint.
struct ChainStep {
  core::Pose T_fixed = core::Pose::Identity();
  JointType type = JointType::revolute;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
};

struct RobotModel::Data {
  std::string name;
  std::string source;
  std::vector<RobotLink> links;
  std::vector<std::string> joint_names;
  std::vector<JointType> joint_types;
  Eigen::VectorXd lower, upper, reference;
  std::vector<ChainStep> chain;                    ///< one per joint of q
  core::Pose T_last_tip = core::Pose::Identity();  ///< last movable joint's child → tip
  int tip = 0;
  core::Pose T_tip_tcp = core::Pose::Identity();
  GripperInfo gripper;
  std::vector<std::pair<int, int>> self_pairs;
};

/// The motion of a joint: rotation about `axis` by q, or translation along it.
inline core::Pose joint_motion(JointType type, const Eigen::Vector3d& axis, double q) {
  core::Pose M = core::Pose::Identity();
  if (type == JointType::prismatic) {
    M.translation() = q * axis;
  } else if (type != JointType::fixed) {
    M.linear() = Eigen::AngleAxisd(q, axis).toRotationMatrix();
  }
  return M;
}

}  // namespace wsm::robot
