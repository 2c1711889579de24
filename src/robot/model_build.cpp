// SPDX-License-Identifier: BSD-3-Clause
#include "model_build.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

#include "wsm/core/format.h"
#include "wsm/io/file_error.h"
#include "wsm/robot/fcl_geometry.h"

namespace wsm::robot::detail {

namespace {

constexpr const char* kWhere = "wsm::robot::RobotModel";

bool movable(UrdfJointType t) {
  return t == UrdfJointType::revolute || t == UrdfJointType::continuous ||
         t == UrdfJointType::prismatic;
}

JointType to_joint_type(UrdfJointType t) {
  switch (t) {
    case UrdfJointType::revolute:
      return JointType::revolute;
    case UrdfJointType::continuous:
      return JointType::continuous;
    case UrdfJointType::prismatic:
      return JointType::prismatic;
    default:
      return JointType::fixed;
  }
}

class Cutter {
 public:
  Cutter(const UrdfTree& tree, const RobotLoadParams& params) : t_(tree), p_(params) {}

  std::shared_ptr<const RobotModel::Data> run() {
    auto d = std::make_shared<RobotModel::Data>();
    d->name = t_.name;
    d->source = t_.source;
    base_ = p_.base_link.empty() ? t_.root : find_link(p_.base_link, "base_link");
    tip_ = p_.tip_link.empty() ? automatic_tip() : find_link(p_.tip_link, "tip_link");
    path_ = path_to(tip_);
    fingers_ = finger_joints(tip_);
    const double opening = finger_opening();
    for (int l : path_) on_path_.insert(l);

    // Kept links, parents first: the chain and its rigid attachments, then the fingers.
    visit(base_, -1, -1);
    for (int j : fingers_) visit(t_.joints[j].child, index_of_.at(tip_), j);
    for (const Kept& k : kept_) d->links.push_back(make_link(k, opening));
    assign_joints(*d);
    d->tip = index_of_.at(tip_);
    mark_gripper(*d, opening);
    d->reference = 0.5 * (d->lower + d->upper);
    tcp(*d);
    self_pairs(*d);
    return d;
  }

 private:
  struct Kept {
    int link;          // URDF link
    int parent;        // kept index, -1 for the base
    int joint;         // URDF joint from the parent, -1 for the base
    bool finger_root;  // the child of a finger joint
  };

  [[noreturn]] void file_error(const std::string& problem) const {
    throw io::FileError(t_.source, problem);
  }

  int find_link(const std::string& name, const char* param) const {
    for (int i = 0; i < static_cast<int>(t_.links.size()); ++i) {
      if (t_.links[i].name == name) return i;
    }
    throw std::invalid_argument(core::format_message(
        kWhere, param, "='", name, "' is not a link of robot '", t_.name, "' (", t_.source, ")"));
  }

  bool fixed_subtree(int link) const {
    for (int j : t_.links[link].child_joints) {
      if (t_.joints[j].type != UrdfJointType::fixed || !fixed_subtree(t_.joints[j].child))
        return false;
    }
    return true;
  }

  // Prismatic joints of `link` whose child carries only rigid parts: fingers, when two or more.
  std::vector<int> finger_joints(int link) const {
    std::vector<int> out;
    for (int j : t_.links[link].child_joints) {
      if (t_.joints[j].type == UrdfJointType::prismatic && fixed_subtree(t_.joints[j].child))
        out.push_back(j);
    }
    if (out.size() < 2) out.clear();
    return out;
  }

  void subtree(int link, std::vector<int>& out) const {
    out.push_back(link);
    for (int j : t_.links[link].child_joints) subtree(t_.joints[j].child, out);
  }

  std::string names(const std::vector<int>& links) const {
    std::string s;
    for (int l : links) s += (s.empty() ? "'" : ", '") + t_.links[l].name + "'";
    return s;
  }

  int automatic_tip() const {
    std::vector<int> below, hands, ends;
    subtree(base_, below);
    for (int l : below) {
      if (!finger_joints(l).empty()) hands.push_back(l);
    }
    if (hands.size() == 1) return hands.front();
    if (hands.size() > 1) {
      throw std::invalid_argument(
          core::format_message(kWhere, "robot '", t_.name, "' has fingers on several links (",
                               names(hands), "): set RobotLoadParams::tip_link"));
    }
    // No fingers: the child of the last movable joint, when the tree below the base has one such
    // end.
    for (int l : below) {
      const int j = t_.links[l].parent_joint;
      if (l == base_ || j < 0 || t_.joints[j].type == UrdfJointType::fixed) continue;
      std::vector<int> sub;
      subtree(l, sub);
      const bool last = std::all_of(sub.begin() + 1, sub.end(), [&](int s) {
        return t_.joints[t_.links[s].parent_joint].type == UrdfJointType::fixed;
      });
      if (last) ends.push_back(l);
    }
    if (ends.empty())
      file_error("no movable joint below the base link '" + t_.links[base_].name + "'");
    if (ends.size() > 1) {
      throw std::invalid_argument(core::format_message(kWhere, "robot '", t_.name,
                                                       "' has several chain ends (", names(ends),
                                                       "): set RobotLoadParams::tip_link"));
    }
    return ends.front();
  }

  // Links from the base to `tip`, both included.
  std::vector<int> path_to(int tip) const {
    std::vector<int> path{tip};
    while (path.back() != base_) {
      const int j = t_.links[path.back()].parent_joint;
      if (j < 0) {
        throw std::invalid_argument(core::format_message(
            kWhere, "tip_link '", t_.links[tip].name, "' is not below base_link '",
            t_.links[base_].name, "' in robot '", t_.name, "'"));
      }
      path.push_back(t_.joints[j].parent);
    }
    std::reverse(path.begin(), path.end());
    int dof = 0;
    for (std::size_t k = 1; k < path.size(); ++k) {
      const UrdfJoint& j = t_.joints[t_.links[path[k]].parent_joint];
      if (j.type == UrdfJointType::floating || j.type == UrdfJointType::planar) {
        file_error("joint '" + j.name + "' on the arm chain is floating or planar (not supported)");
      }
      dof += movable(j.type) ? 1 : 0;
    }
    if (dof == 0) {
      file_error("no movable joint between the base link '" + t_.links[base_].name +
                 "' and the tip link '" + t_.links[tip].name + "'");
    }
    return path;
  }

  double finger_opening() {
    if (fingers_.empty()) return 0;
    double min_upper = t_.joints[fingers_.front()].upper;
    for (int j : fingers_) min_upper = std::min(min_upper, t_.joints[j].upper);
    max_opening_ = 2 * min_upper;
    if (p_.finger_opening_m < 0) return max_opening_;
    if (!std::isfinite(p_.finger_opening_m) || p_.finger_opening_m > max_opening_ + 1e-12) {
      throw std::invalid_argument(core::format_message(
          kWhere, "finger_opening_m=", p_.finger_opening_m, " must be <= the fingers' stroke ",
          max_opening_, " of '", t_.name, "'"));
    }
    return p_.finger_opening_m;
  }

  void visit(int link, int parent, int joint) {
    const bool finger =
        joint >= 0 && std::find(fingers_.begin(), fingers_.end(), joint) != fingers_.end();
    index_of_[link] = static_cast<int>(kept_.size());
    kept_.push_back({link, parent, joint, finger});
    const int self = index_of_[link];
    for (int j : t_.links[link].child_joints) {
      const int child = t_.joints[j].child;
      if (on_path_.count(child) || t_.joints[j].type == UrdfJointType::fixed) visit(child, self, j);
      // Fingers come last (run()); other movable branches are left out.
    }
  }

  RobotLink make_link(const Kept& k, double opening) const {
    RobotLink out;
    const UrdfLink& u = t_.links[k.link];
    out.name = u.name;
    out.parent = k.parent;
    out.shapes = u.shapes;
    if (k.joint < 0) return out;
    const UrdfJoint& j = t_.joints[k.joint];
    out.T_parent_link_fixed = j.T_parent_joint;
    out.axis = j.axis;
    if (k.finger_root) {  // baked in at the opening: each finger travels half of it
      const double travel = std::clamp(0.5 * opening, j.lower, j.upper);
      out.T_parent_link_fixed =
          j.T_parent_joint * joint_motion(JointType::prismatic, j.axis, travel);
    } else if (on_path_.count(k.link)) {
      out.joint_type = to_joint_type(j.type);
    }
    return out;
  }

  void assign_joints(RobotModel::Data& d) const {
    std::vector<double> lower, upper;
    core::Pose accumulated = core::Pose::Identity();
    for (std::size_t k = 1; k < path_.size(); ++k) {
      RobotLink& link = d.links[index_of_.at(path_[k])];
      const UrdfJoint& j = t_.joints[t_.links[path_[k]].parent_joint];
      accumulated = accumulated * link.T_parent_link_fixed;
      if (link.joint_type == JointType::fixed) continue;
      link.joint = static_cast<int>(d.joint_names.size());
      d.joint_names.push_back(j.name);
      d.joint_types.push_back(link.joint_type);
      lower.push_back(j.lower);
      upper.push_back(j.upper);
      d.chain.push_back({accumulated, link.joint_type, link.axis});
      accumulated = core::Pose::Identity();
    }
    d.T_last_tip = accumulated;
    d.lower =
        Eigen::Map<const Eigen::VectorXd>(lower.data(), static_cast<Eigen::Index>(lower.size()));
    d.upper =
        Eigen::Map<const Eigen::VectorXd>(upper.data(), static_cast<Eigen::Index>(upper.size()));
  }

  // With fingers, the hand is the tip and everything kept below it.
  void mark_gripper(RobotModel::Data& d, double opening) {
    if (fingers_.empty()) return;
    d.gripper.present = true;
    d.gripper.opening_m = opening;
    d.gripper.max_opening_m = max_opening_;
    for (std::size_t i = 0; i < d.links.size(); ++i) {
      bool below_tip = static_cast<int>(i) == d.tip, in_finger = false;
      for (int l = static_cast<int>(i); l >= 0 && !below_tip; l = d.links[l].parent) {
        below_tip = d.links[l].parent == d.tip;
      }
      for (int l = static_cast<int>(i); l >= 0; l = d.links[l].parent)
        in_finger = in_finger || kept_[l].finger_root;
      d.links[i].gripper = below_tip;
      if (in_finger) d.gripper.finger_links.push_back(static_cast<int>(i));
    }
  }

  // Pose of a kept link relative to the tip; valid for the gripper's links (rigid on the tip).
  core::Pose T_tip_link(const RobotModel::Data& d, int link) const {
    core::Pose T = core::Pose::Identity();
    for (int l = link; l != d.tip; l = d.links[l].parent) T = d.links[l].T_parent_link_fixed * T;
    return T;
  }

  // Extent of a shape along unit direction n (in the frame where the shape sits at T).
  static double support(const CollisionShape& s, const core::Pose& T, const Eigen::Vector3d& n) {
    const Eigen::Matrix3d& R = T.linear();
    const double c = n.dot(T.translation());
    switch (s.kind) {
      case ShapeKind::sphere:
        return c + s.size.x();
      case ShapeKind::box:
        return c + 0.5 * (R.transpose() * n).cwiseAbs().dot(s.size);
      case ShapeKind::cylinder: {
        const double along = std::abs(n.dot(R.col(2)));
        return c + 0.5 * s.size.y() * along +
               s.size.x() * std::sqrt(std::max(0.0, 1 - along * along));
      }
      case ShapeKind::mesh:
        break;
    }
    double best = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3f& v : s.mesh->vertices)
      best = std::max(best, n.dot(T * v.cast<double>()));
    return best;
  }

  void tcp(RobotModel::Data& d) const {
    if (p_.T_tip_tcp) {
      if (!core::is_rigid(*p_.T_tip_tcp)) {
        throw std::invalid_argument(
            core::format_message(kWhere, "T_tip_tcp is not a finite rigid transform"));
      }
      d.T_tip_tcp = *p_.T_tip_tcp;
    }
    if (fingers_.empty()) return;
    // Fingertips: the farthest finger shape along the tip's +z; the fingers' root: the nearest.
    const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
    double z_max = -std::numeric_limits<double>::infinity(),
           z_min = std::numeric_limits<double>::infinity();
    for (int l : d.gripper.finger_links) {
      const core::Pose T = T_tip_link(d, l);
      for (const CollisionShape& s : d.links[l].shapes) {
        z_max = std::max(z_max, support(s, T * s.T_link_shape, z));
        z_min = std::min(z_min, -support(s, T * s.T_link_shape, -z));
      }
    }
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (int j : fingers_) centre += t_.joints[j].T_parent_joint.translation();
    centre /= static_cast<double>(fingers_.size());
    if (!std::isfinite(z_max)) z_max = z_min = centre.z();  // fingers without shapes
    d.gripper.finger_length_m = z_max - z_min;
    if (p_.T_tip_tcp) return;
    const UrdfJoint& first = t_.joints[fingers_.front()];
    Eigen::Vector3d y = first.T_parent_joint.linear() * first.axis;
    y -= y.dot(z) * z;
    if (y.norm() < 1e-6)
      file_error("finger joint '" + first.name + "' moves along the tip's z: set T_tip_tcp");
    y.normalize();
    d.T_tip_tcp.linear().col(0) = y.cross(z);
    d.T_tip_tcp.linear().col(1) = y;
    d.T_tip_tcp.linear().col(2) = z;
    d.T_tip_tcp.translation() = Eigen::Vector3d(centre.x(), centre.y(), z_max);
  }

  // See RobotModel::self_collision_pairs for the rule.
  void self_pairs(RobotModel::Data& d) const {
    const int n = static_cast<int>(d.links.size());
    std::vector<int> body(n);  // the link a rigid body starts at
    for (int i = 0; i < n; ++i) {
      int l = i;
      while (d.links[l].parent >= 0 && d.links[l].joint < 0) l = d.links[l].parent;
      body[i] = l;
    }
    auto parent_body = [&](int b) { return d.links[b].parent >= 0 ? body[d.links[b].parent] : -1; };
    std::set<std::pair<std::string, std::string>> ignored;
    for (const auto& [a, b] : t_.ignored_pairs) {
      ignored.emplace(a, b);
      ignored.emplace(b, a);
    }
    const std::vector<LinkGeometry> geometry = make_link_geometries(d.links);
    std::vector<core::Pose> poses(n);
    for (int i = 0; i < n; ++i) {
      const RobotLink& l = d.links[i];
      poses[i] = (l.parent >= 0 ? poses[l.parent] : core::Pose::Identity()) *
                 l.T_parent_link_fixed *
                 (l.joint >= 0 ? joint_motion(l.joint_type, l.axis, d.reference[l.joint])
                               : core::Pose::Identity());
    }
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) {
        if (geometry[i].empty() || geometry[j].empty()) continue;
        const int bi = body[i], bj = body[j];
        if (bi == bj || parent_body(bi) == bj || parent_body(bj) == bi) continue;
        if (d.links[i].gripper && d.links[j].gripper) continue;
        if (ignored.count({d.links[i].name, d.links[j].name})) continue;
        if (links_collide(geometry[i], poses[i], geometry[j], poses[j])) continue;
        d.self_pairs.emplace_back(i, j);
      }
    }
  }

  const UrdfTree& t_;
  const RobotLoadParams& p_;
  int base_ = -1, tip_ = -1;
  std::vector<int> path_, fingers_;
  std::set<int> on_path_;
  std::vector<Kept> kept_;
  std::map<int, int> index_of_;  // URDF link → kept index
  double max_opening_ = 0;
};

}  // namespace

std::shared_ptr<const RobotModel::Data> build_model(const UrdfTree& tree,
                                                    const RobotLoadParams& params) {
  return Cutter(tree, params).run();
}

}  // namespace wsm::robot::detail
