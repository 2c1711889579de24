// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A robot arm read from URDF: the kinematic chain from a base link to a tip link, the links'
// collision shapes, and the parallel-jaw gripper hanging from the tip. The arm planner of seed
// 000 §4.4 moves this model between the access poses that wsm::access finds.

#include <Eigen/Core>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "wsm/core/mesh.h"
#include "wsm/core/pose.h"
#include "wsm/robot/export.h"

namespace wsm::robot {

/// Kinds of collision shape (URDF <sphere>, <box>, <cylinder>, <mesh>).
enum class ShapeKind { sphere, box, cylinder, mesh };

/// One collision shape of a link, in the link frame.
struct CollisionShape {
  ShapeKind kind = ShapeKind::sphere;
  /// sphere: (radius, 0, 0); box: full side lengths; cylinder: (radius, length, 0) along the
  /// shape's z, centred on its origin (the URDF convention). Metres.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  /// kind == mesh: the triangles with vertices in the shape frame (URDF <mesh scale> applied);
  /// only vertices and triangles are kept. Shared between the copies of a model.
  std::shared_ptr<const core::Mesh> mesh;
  core::Pose T_link_shape = core::Pose::Identity();
};

/// How a link moves relative to its parent link. Finger joints are baked in at the configured
/// opening and appear as `fixed`.
enum class JointType { fixed, revolute, continuous, prismatic };

/// A link of the model. Its pose in the base frame for configuration q is
/// T_base_link = T_base_parent * T_parent_link_fixed * M(q[joint]), where M rotates by q about
/// `axis` (revolute, continuous) or translates by q along it (prismatic), and M = identity for
/// fixed links (joint == -1).
struct RobotLink {
  std::string name;
  int parent = -1;  ///< index into RobotModel::links(); -1 for the base link
  core::Pose T_parent_link_fixed = core::Pose::Identity();  ///< the URDF joint's <origin>
  JointType joint_type = JointType::fixed;
  int joint = -1;  ///< index into q (0..dof-1), -1 for links rigidly attached to their parent
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< joint axis in this link's frame (unit)
  std::vector<CollisionShape> shapes;               ///< may be empty (a frame only)
  bool gripper = false;  ///< the hand (tip link and its attachments) or a finger
};

/// How to cut the arm out of a URDF.
struct RobotLoadParams {
  /// The arm's base link; "" = the URDF's root link. Links above it are left out.
  std::string base_link;
  /// The link the TCP is attached to; "" = automatic: the link that two or more finger joints
  /// hang from (a finger joint is a prismatic joint whose child subtree holds fixed joints
  /// only), or, without fingers, the child of the last movable joint of the one chain below
  /// the base. Ambiguous trees (two arms, two hands) must name it.
  std::string tip_link;
  /// TCP in the tip frame; unset = automatic: with fingers, origin midway between the finger
  /// joints across and at the fingertips' farthest collision extent along the tip's +z,
  /// +z = the tip's +z (approach), +y = the first finger joint's axis (closing), +x = y × z;
  /// without fingers, identity.
  std::optional<core::Pose> T_tip_tcp;
  /// Opening used for the fingers' collision geometry, metres: the sum of the finger joints'
  /// travels (each finger at opening / 2, clamped to its limits), which is the gap between the
  /// fingers' inner faces for URDFs whose fingers touch at joint value 0 (Franka, wsm_arm).
  /// < 0: fully open.
  double finger_opening_m = -1;
};

/// The parallel-jaw gripper found at the tip.
struct GripperInfo {
  bool present = false;           ///< two or more finger joints hang from the tip
  double max_opening_m = 0;       ///< widest opening (2 × the smallest finger's upper limit)
  double opening_m = 0;           ///< opening of the collision geometry (RobotLoadParams)
  double finger_length_m = 0;     ///< extent of the finger shapes along the TCP's z
  std::vector<int> finger_links;  ///< indices into RobotModel::links()
};

/// A robot arm: kinematic chain, collision shapes, gripper. A value type (cheap to copy: the
/// data are shared and immutable), safe to use from any number of threads.
///
/// Continuous joints are given limits [−π, π]; links behind a movable joint that is neither
/// on the chain nor a finger (a second arm, a sensor turret) are left out, links rigidly
/// attached to kept links are kept.
class WSM_ROBOT_EXPORT RobotModel {
 public:
  /// Reads a URDF file. Mesh filenames (`package://pkg/rel/path`, `file://`, absolute or
  /// relative paths) are resolved as described at parse_urdf with the URDF's folder as root.
  /// Throws io::FileError naming the file when it cannot be read, is malformed, references a
  /// missing or unreadable collision mesh, has a floating or planar joint on the chain, or has
  /// no movable joint between base and tip; std::invalid_argument for bad params (an unknown
  /// base or tip link, a tip not below the base, an opening beyond the fingers' stroke).
  [[nodiscard]] static RobotModel load_urdf(const std::filesystem::path& urdf,
                                            const RobotLoadParams& params = {});

  /// Parses URDF text. Collision meshes are looked up as follows: `file://x` and absolute
  /// paths as they are; a relative path below `mesh_root`; `package://pkg/rel` as
  /// `dir/pkg/rel` and then `dir/rel` for dir = mesh_root and each of its first four parents
  /// (ROS packages sit beside or above the URDF folder). Errors as load_urdf (the file named
  /// "<urdf text>").
  [[nodiscard]] static RobotModel parse_urdf(std::string_view xml,
                                             const std::filesystem::path& mesh_root,
                                             const RobotLoadParams& params = {});

  /// The built-in 7-DOF arm "wsm_arm" (builtin_urdf() in wsm/robot/builtin_arm.h), parsed
  /// like any URDF.
  [[nodiscard]] static RobotModel builtin(const RobotLoadParams& params = {});

  [[nodiscard]] const std::string& name() const;
  /// Movable joints of the arm chain base → tip (finger joints excluded).
  [[nodiscard]] int dof() const;
  [[nodiscard]] const std::vector<std::string>& joint_names() const;
  /// Joint limits (rad or m), size dof(); continuous joints [−π, π].
  [[nodiscard]] const Eigen::VectorXd& lower() const;
  [[nodiscard]] const Eigen::VectorXd& upper() const;
  /// Which joints are continuous (may be wrapped by 2π) or revolute, per joint of q.
  [[nodiscard]] const std::vector<JointType>& joint_types() const;
  /// The centre of the joint limits: the configuration at which touching link pairs are taken
  /// out of the self-collision pairs (q = 0 is outside some arms' limits, e.g. the Panda's
  /// joint 4, and folds others onto themselves).
  [[nodiscard]] const Eigen::VectorXd& reference_configuration() const;
  /// True when q has dof() finite entries within [lower − tolerance, upper + tolerance].
  [[nodiscard]] bool within_limits(const Eigen::VectorXd& q, double tolerance = 1e-9) const;

  /// Every kept link, parents before children: the chain's links and their rigid
  /// attachments, then the fingers (rigid at the configured opening). links()[0] is the base.
  [[nodiscard]] const std::vector<RobotLink>& links() const;
  /// Index of a link in links(), or -1.
  [[nodiscard]] int link_index(std::string_view name) const;

  /// Pose of every link of links() in the base frame (T_base_link) for configuration q.
  /// Allocates only when `out` does not already have links().size() entries. Throws
  /// std::invalid_argument when q does not have dof() finite entries (limits are not
  /// checked). About 0.1 µs per link.
  void link_poses(const Eigen::VectorXd& q, std::vector<core::Pose>& out) const;
  /// T_base_tcp for configuration q (walks the chain only; no allocation). Throws as
  /// link_poses.
  [[nodiscard]] core::Pose tcp_pose(const Eigen::VectorXd& q) const;

  [[nodiscard]] const core::Pose& T_tip_tcp() const;
  /// Index of the tip link in links().
  [[nodiscard]] int tip_link() const;
  [[nodiscard]] const GripperInfo& gripper() const;

  /// The gripper links' collision shapes (hand and fingers at the configured opening) as one
  /// triangle mesh in the TCP frame: boxes as core::make_box, spheres and cylinders coarsely
  /// triangulated, meshes as they are. Empty without a gripper.
  [[nodiscard]] core::Mesh gripper_mesh_tcp() const;

  /// Link pairs (i < j, indices into links()) checked for self-collision. Every pair of links
  /// with shapes except: links of one rigid body (joined by fixed joints, fingers included);
  /// bodies joined by one joint (parent and child); two gripper links; pairs that a Drake
  /// <drake:collision_filter_group> ignores; and pairs whose shapes touch at
  /// reference_configuration() (URDFs have no SRDF; such pairs would make every motion near
  /// it invalid).
  [[nodiscard]] const std::vector<std::pair<int, int>>& self_collision_pairs() const;

  struct Data;  ///< implementation detail (src/robot/model_data.h)

 private:
  explicit RobotModel(std::shared_ptr<const Data> data) : data_(std::move(data)) {}
  std::shared_ptr<const Data> data_;
};

}  // namespace wsm::robot
