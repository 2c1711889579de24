// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The URDF as read (private): every link with its collision shapes, every joint, the tree, and
// Drake's collision filter groups. robot_model.cpp cuts the arm out of it.

#include <Eigen/Core>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wsm/robot/robot_model.h"

namespace wsm::robot::detail {

enum class UrdfJointType { fixed, revolute, continuous, prismatic, floating, planar };

struct UrdfJoint {
  std::string name;
  UrdfJointType type = UrdfJointType::fixed;
  int parent = -1;  ///< link index
  int child = -1;   ///< link index
  core::Pose T_parent_joint = core::Pose::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  ///< unit, in the joint (child) frame
  double lower = 0, upper = 0;
};

struct UrdfLink {
  std::string name;
  std::vector<CollisionShape> shapes;
  int parent_joint = -1;          ///< joint index, -1 for the root
  std::vector<int> child_joints;  ///< joint indices, in document order
};

struct UrdfTree {
  std::string source;  ///< the file name, or "<urdf text>"
  std::string name;
  std::vector<UrdfLink> links;
  std::vector<UrdfJoint> joints;
  int root = -1;
  /// Link-name pairs whose collisions a <drake:collision_filter_group> ignores.
  std::vector<std::pair<std::string, std::string>> ignored_pairs;
};

/// Reads URDF text (urdfdom for the model, TinyXML first for well-formedness and the structure
/// urdfdom would only log about, and for the Drake filter groups). Collision meshes are loaded
/// as RobotModel::parse_urdf documents. Throws io::FileError naming `source`.
[[nodiscard]] UrdfTree read_urdf(std::string_view xml, const std::filesystem::path& mesh_root,
                                 const std::string& source);

}  // namespace wsm::robot::detail
