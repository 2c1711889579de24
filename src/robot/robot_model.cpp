// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/robot/robot_model.h"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "model_build.h"
#include "model_data.h"
#include "urdf_tree.h"
#include "wsm/core/format.h"
#include "wsm/core/mesh_primitives.h"
#include "wsm/io/file_error.h"
#include "wsm/robot/builtin_arm.h"

namespace wsm::robot {

namespace {

void check_q(const RobotModel::Data& d, const Eigen::VectorXd& q, const char* where) {
  if (q.size() != static_cast<Eigen::Index>(d.joint_names.size())) {
    throw std::invalid_argument(core::format_message(where, "q has ", q.size(), " entries, robot '",
                                                     d.name, "' has ", d.joint_names.size(),
                                                     " joints"));
  }
  for (Eigen::Index i = 0; i < q.size(); ++i) {
    if (!std::isfinite(q[i])) {
      throw std::invalid_argument(core::format_message(where, "q[", i, "]=", q[i], " (",
                                                       d.joint_names[i], ") is not finite"));
    }
  }
}

// T · M(q) without forming M: a rotation about the axis through the origin, or a shift along it.
void apply_joint(core::Pose& T, JointType type, const Eigen::Vector3d& axis, double q) {
  if (type == JointType::prismatic) {
    T.translation() += T.linear() * (q * axis);
  } else if (type != JointType::fixed) {
    T.linear() = T.linear() * Eigen::AngleAxisd(q, axis).toRotationMatrix();
  }
}

// A shape as triangles in its link frame (spheres and cylinders coarse: the gripper drawing).
core::Mesh shape_mesh(const CollisionShape& s) {
  core::Mesh m;
  switch (s.kind) {
    case ShapeKind::sphere:
      m = core::make_sphere(s.size.x(), 12, 6);
      break;
    case ShapeKind::box:
      m = core::make_box(s.size);
      break;
    case ShapeKind::cylinder:
      m = core::make_cylinder(s.size.x(), s.size.y(), 16);
      for (Eigen::Vector3f& v : m.vertices)
        v.z() -= static_cast<float>(0.5 * s.size.y());  // centred, as URDF
      break;
    case ShapeKind::mesh:
      m.vertices = s.mesh->vertices;
      m.triangles = s.mesh->triangles;
      break;
  }
  m.normals.clear();
  m.uvs.clear();
  m.colors.clear();
  m.texture = {};
  return m;
}

}  // namespace

RobotModel RobotModel::load_urdf(const std::filesystem::path& urdf, const RobotLoadParams& params) {
  std::ifstream in(urdf, std::ios::binary);
  if (!in) throw io::FileError(urdf.string(), "cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw io::FileError(urdf.string(), "cannot read");
  const std::filesystem::path folder = std::filesystem::absolute(urdf).parent_path();
  return RobotModel(
      detail::build_model(detail::read_urdf(text.str(), folder, urdf.string()), params));
}

RobotModel RobotModel::parse_urdf(std::string_view xml, const std::filesystem::path& mesh_root,
                                  const RobotLoadParams& params) {
  return RobotModel(detail::build_model(detail::read_urdf(xml, mesh_root, "<urdf text>"), params));
}

RobotModel RobotModel::builtin(const RobotLoadParams& params) {
  return RobotModel(
      detail::build_model(detail::read_urdf(builtin_urdf(), {}, "<builtin wsm_arm>"), params));
}

const std::string& RobotModel::name() const { return data_->name; }
int RobotModel::dof() const { return static_cast<int>(data_->joint_names.size()); }
const std::vector<std::string>& RobotModel::joint_names() const { return data_->joint_names; }
const Eigen::VectorXd& RobotModel::lower() const { return data_->lower; }
const Eigen::VectorXd& RobotModel::upper() const { return data_->upper; }
const std::vector<JointType>& RobotModel::joint_types() const { return data_->joint_types; }
const Eigen::VectorXd& RobotModel::reference_configuration() const { return data_->reference; }
const std::vector<RobotLink>& RobotModel::links() const { return data_->links; }
const core::Pose& RobotModel::T_tip_tcp() const { return data_->T_tip_tcp; }
int RobotModel::tip_link() const { return data_->tip; }
const GripperInfo& RobotModel::gripper() const { return data_->gripper; }
const std::vector<std::pair<int, int>>& RobotModel::self_collision_pairs() const {
  return data_->self_pairs;
}

int RobotModel::link_index(std::string_view name) const {
  for (std::size_t i = 0; i < data_->links.size(); ++i) {
    if (data_->links[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

bool RobotModel::within_limits(const Eigen::VectorXd& q, double tolerance) const {
  if (q.size() != dof() || !q.allFinite()) return false;
  return ((q - data_->lower).array() >= -tolerance).all() &&
         ((data_->upper - q).array() >= -tolerance).all();
}

void RobotModel::link_poses(const Eigen::VectorXd& q, std::vector<core::Pose>& out) const {
  check_q(*data_, q, "wsm::robot::RobotModel::link_poses");
  const std::vector<RobotLink>& links = data_->links;
  out.resize(links.size());
  for (std::size_t i = 0; i < links.size(); ++i) {
    const RobotLink& l = links[i];
    core::Pose T = l.parent >= 0 ? out[l.parent] * l.T_parent_link_fixed : l.T_parent_link_fixed;
    if (l.joint >= 0) apply_joint(T, l.joint_type, l.axis, q[l.joint]);
    out[i] = T;
  }
}

core::Pose RobotModel::tcp_pose(const Eigen::VectorXd& q) const {
  check_q(*data_, q, "wsm::robot::RobotModel::tcp_pose");
  core::Pose T = core::Pose::Identity();
  for (std::size_t i = 0; i < data_->chain.size(); ++i) {
    const ChainStep& s = data_->chain[i];
    T = T * s.T_fixed;
    apply_joint(T, s.type, s.axis, q[static_cast<Eigen::Index>(i)]);
  }
  return T * data_->T_last_tip * data_->T_tip_tcp;
}

core::Mesh RobotModel::gripper_mesh_tcp() const {
  const Data& d = *data_;
  core::Mesh out;
  if (!d.gripper.present) return out;
  std::vector<core::Pose> poses;
  link_poses(d.reference, poses);
  const core::Pose T_tcp_base = (poses[d.tip] * d.T_tip_tcp).inverse();
  for (std::size_t i = 0; i < d.links.size(); ++i) {
    if (!d.links[i].gripper) continue;
    for (const CollisionShape& s : d.links[i].shapes) {
      core::Mesh part = shape_mesh(s);
      const Eigen::Isometry3f T = (T_tcp_base * poses[i] * s.T_link_shape).cast<float>();
      for (Eigen::Vector3f& v : part.vertices) v = T * v;
      core::append_mesh(out, part);
    }
  }
  return out;
}

}  // namespace wsm::robot
