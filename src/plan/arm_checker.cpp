// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/plan/arm_checker.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "plan/fcl_mesh.h"
#include "wsm/core/checks.h"
#include "wsm/core/format.h"
#include "wsm/robot/fcl_geometry.h"
#include "wsm/robot/self_collision.h"

namespace wsm::plan {

namespace {

fcl::Transform3d to_fcl(const core::Pose& T) {
  fcl::Transform3d out = fcl::Transform3d::Identity();
  out.linear() = T.linear();
  out.translation() = T.translation();
  return out;
}

// A moving link's FCL objects: one per shape, and its bounding sphere.
struct LinkObjects {
  int link = -1;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> shapes;
  std::vector<core::Pose> T_link_shape;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // bounding sphere, link frame
  std::unique_ptr<fcl::CollisionObjectd> bound, grown;  // grown: by the clearance cap
  bool held_check = false;  // checked against the held object
};

}  // namespace

HeldObject HeldObject::from_mesh(const core::Mesh& mesh, const core::Pose& T_tcp_object) {
  constexpr const char* kWhere = "wsm::plan::HeldObject::from_mesh";
  if (mesh.triangles.empty()) throw std::invalid_argument(core::format_message(kWhere, "the mesh has no triangles"));
  mesh.check_consistent(kWhere);
  if (!T_tcp_object.matrix().allFinite() || !core::is_rigid(T_tcp_object, 1e-5)) {
    throw std::invalid_argument(core::format_message(kWhere, "T_tcp_object is not a finite rigid pose"));
  }
  HeldObject h;
  h.geometry = detail::bvh_of(mesh);
  const core::Bounds3 b = mesh.bounds();
  const Eigen::Vector3d side = (b.max - b.min).cwiseMax(Eigen::Vector3d::Constant(1e-4));
  h.box = std::make_shared<fcl::Boxd>(side.x(), side.y(), side.z());
  h.T_object_box = core::Pose(Eigen::Translation3d(0.5 * (b.min + b.max)));
  h.T_tcp_object = T_tcp_object;
  for (const Eigen::Vector3f& v : mesh.vertices) h.radius_m = std::max(h.radius_m, static_cast<double>(v.norm()));
  return h;
}

struct ArmChecker::Impl {
  robot::RobotModel robot;
  const CollisionWorld* world = nullptr;
  core::Pose T_world_base = core::Pose::Identity();
  ArmCheckParams params;
  std::unique_ptr<robot::SelfCollisionChecker> self;
  std::vector<LinkObjects> links;  // movable links with shapes, tip first (most often near obstacles)
  Eigen::VectorXd reach;            // r_i of displacement_bound, arm alone
  Eigen::VectorXd path_to_tip;      // chain length from joint i's axis point to the tip's origin
  double tcp_offset = 0;            // |T_tip_tcp.translation()|
  Eigen::Vector3d reach_centre = Eigen::Vector3d::Zero();
  double reach_radius = 0;
  std::vector<std::string> names;
  mutable std::vector<core::Pose> poses;

  Impl(const robot::RobotModel& r) : robot(r) {}

  void pose_all(const Eigen::VectorXd& q) const { robot.link_poses(q, poses); }

  [[nodiscard]] core::Pose world_link(int link) const {
    return T_world_base * poses[static_cast<std::size_t>(link)];
  }

  // The held object's FCL object at the current poses. Made once per geometry: FCL's object
  // constructor recomputes a mesh's local bounds from every vertex, which every checked state
  // would pay again.
  mutable std::unique_ptr<fcl::CollisionObjectd> held;
  [[nodiscard]] const fcl::CollisionObjectd& held_object(const HeldObject& h) const {
    const core::Pose T = world_link(robot.tip_link()) * robot.T_tip_tcp() * h.T_tcp_object;
    if (!held || held->collisionGeometry() != h.geometry) {
      held = std::make_unique<fcl::CollisionObjectd>(h.geometry, to_fcl(T));
    } else {
      held->setTransform(to_fcl(T));
    }
    held->computeAABB();
    return *held;
  }
};

ArmChecker::ArmChecker(const robot::RobotModel& robot, const CollisionWorld& world, const core::Pose& T_world_base,
                       const ArmCheckParams& params)
    : impl_(std::make_unique<Impl>(robot)) {
  constexpr const char* kWhere = "wsm::plan::ArmChecker";
  if (!T_world_base.matrix().allFinite() || !core::is_rigid(T_world_base, 1e-5)) {
    throw std::invalid_argument(core::format_message(kWhere, "T_world_base is not a finite rigid pose"));
  }
  core::require_finite_positive(kWhere, "clearance_cap_m", params.clearance_cap_m);
  Impl& m = *impl_;
  m.world = &world;
  m.T_world_base = T_world_base;
  m.params = params;
  if (params.self_collision) m.self = std::make_unique<robot::SelfCollisionChecker>(robot);
  const std::vector<robot::RobotLink>& links = robot.links();
  const auto n = links.size();

  // The rigid body of each link: up through fixed joints.
  std::vector<int> body(n);
  for (std::size_t i = 0; i < n; ++i) {
    int b = static_cast<int>(i);
    while (links[static_cast<std::size_t>(b)].joint < 0 && links[static_cast<std::size_t>(b)].parent >= 0) {
      b = links[static_cast<std::size_t>(b)].parent;
    }
    body[i] = b;
  }
  const int tip_body = body[static_cast<std::size_t>(robot.tip_link())];

  // Each link's bounding radius about its origin.
  const std::vector<robot::LinkGeometry> geometry = robot::make_link_geometries(links);
  std::vector<double> radius(n, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    for (const robot::ShapeGeometry& s : geometry[i].shapes) {
      radius[i] = std::max(radius[i], s.centre_link.norm() + s.radius_m);
    }
  }
  m.tcp_offset = robot.T_tip_tcp().translation().norm();

  // r_i: a point of link j beyond joint i (child link c) is at most the chain length from c's
  // origin (on the axis) to j's origin plus j's radius away from the axis. Revolute joints
  // keep their child's origin where the URDF puts it; a prismatic one adds its travel.
  const int dof = robot.dof();
  m.reach = Eigen::VectorXd::Zero(dof);
  m.path_to_tip = Eigen::VectorXd::Zero(dof);
  auto offset_of = [&](std::size_t k) {
    double len = links[k].T_parent_link_fixed.translation().norm();
    if (links[k].joint >= 0 && links[k].joint_type == robot::JointType::prismatic) {
      const auto j = static_cast<Eigen::Index>(links[k].joint);
      len += std::max(std::abs(robot.lower()[j]), std::abs(robot.upper()[j]));
    }
    return len;
  };
  for (std::size_t c = 0; c < n; ++c) {
    if (links[c].joint < 0) continue;
    const auto i = static_cast<Eigen::Index>(links[c].joint);
    double r = 0;
    for (std::size_t j = 0; j < n; ++j) {
      // Chain length from c to j when j is c or below it.
      double len = 0;
      auto k = static_cast<int>(j);
      while (k >= 0 && k != static_cast<int>(c)) {
        len += offset_of(static_cast<std::size_t>(k));
        k = links[static_cast<std::size_t>(k)].parent;
      }
      if (k != static_cast<int>(c)) continue;
      r = std::max(r, len + std::max(radius[j], j == static_cast<std::size_t>(robot.tip_link()) ? m.tcp_offset : 0.0));
      if (j == static_cast<std::size_t>(robot.tip_link())) m.path_to_tip[i] = len;
    }
    m.reach[i] = links[c].joint_type == robot::JointType::prismatic ? 1.0 : r;
  }

  // The first joint's child origin is on its axis and stays put; the TCP is at most the chain
  // to the tip plus the TCP offset from it.
  for (std::size_t c = 0; c < n; ++c) {
    if (links[c].joint != 0) continue;
    std::vector<core::Pose> at_reference;
    robot.link_poses(robot.reference_configuration(), at_reference);
    m.reach_centre = T_world_base * at_reference[c].translation();
    m.reach_radius = m.path_to_tip[0] + m.tcp_offset;
  }

  // Bodies fixed to the base do not move: not checked against the world.
  for (std::size_t i = 0; i < n; ++i) m.names.push_back(links[i].name);
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < n; ++i) {
    if (links[i].shapes.empty() || body[i] == 0) continue;
    order.push_back(i);
  }
  std::reverse(order.begin(), order.end());  // distal links first
  for (std::size_t i : order) {
    LinkObjects g;
    g.link = static_cast<int>(i);
    g.held_check = body[i] != tip_body && !links[i].gripper;
    g.centre = geometry[i].centre_link;
    for (const robot::ShapeGeometry& s : geometry[i].shapes) {
      // FCL objects hold non-const geometry; queries never change it.
      g.shapes.push_back(std::make_unique<fcl::CollisionObjectd>(std::const_pointer_cast<fcl::CollisionGeometryd>(s.geometry)));
      g.T_link_shape.push_back(s.T_link_shape);
    }
    g.bound = std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Sphered>(geometry[i].radius_m));
    g.grown = std::make_unique<fcl::CollisionObjectd>(
        std::make_shared<fcl::Sphered>(geometry[i].radius_m + params.clearance_cap_m));
    m.links.push_back(std::move(g));
  }
  m.poses.resize(n);
}

ArmChecker::~ArmChecker() = default;
ArmChecker::ArmChecker(ArmChecker&&) noexcept = default;
ArmChecker& ArmChecker::operator=(ArmChecker&&) noexcept = default;

bool ArmChecker::valid(const Eigen::VectorXd& q, const CheckMode& mode, StateCollision* why) const {
  const Impl& m = *impl_;
  if (!m.robot.within_limits(q, 1e-9)) {
    if (why) *why = {StateCollision::Kind::joint_limits, "a joint is outside its limits"};
    return false;
  }
  m.pose_all(q);
  WorldContact contact;
  WorldContact* c = why ? &contact : nullptr;
  for (const LinkObjects& g : m.links) {
    const core::Pose T = m.world_link(g.link);
    g.bound->setTransform(T.linear(), T * g.centre);
    g.bound->computeAABB();
    // A link wholly inside an object touches none of its triangles: its shapes' centres are
    // tested for being inside (every path is checked from a free start, which cannot reach
    // an inside without crossing a surface; this catches starts, goals and IK solutions).
    for (std::size_t s = 0; s < g.shapes.size(); ++s) {
      if (m.world->inside_object(T * g.T_link_shape[s].translation(), {mode.with_target, true}, c)) {
        if (why) *why = {StateCollision::Kind::world, core::format_message("", "link ", m.names[static_cast<std::size_t>(g.link)], " is inside ", contact.name)};
        return false;
      }
    }
    if (!m.world->collides(*g.bound, {mode.with_target, true})) continue;
    for (std::size_t s = 0; s < g.shapes.size(); ++s) {
      const core::Pose Ts = T * g.T_link_shape[s];
      g.shapes[s]->setTransform(Ts.linear(), Ts.translation());
      g.shapes[s]->computeAABB();
      if (m.world->collides(*g.shapes[s], {mode.with_target, true}, c)) {
        if (why) *why = {StateCollision::Kind::world, core::format_message("", "link ", m.names[static_cast<std::size_t>(g.link)], " touches ", contact.name)};
        return false;
      }
    }
  }
  if (mode.held) {
    const fcl::CollisionObjectd& held = m.held_object(*mode.held);
    // The held object leaving its support may touch the planes; everything else counts.
    if (m.world->collides(held, {false, !mode.held_touches_planes}, c)) {
      if (why) *why = {StateCollision::Kind::held, core::format_message("", "the held object touches ", contact.name)};
      return false;
    }
    fcl::CollisionRequestd request;
    for (const LinkObjects& g : m.links) {
      if (!g.held_check) continue;
      for (std::size_t s = 0; s < g.shapes.size(); ++s) {
        const core::Pose Ts = m.world_link(g.link) * g.T_link_shape[s];
        g.shapes[s]->setTransform(Ts.linear(), Ts.translation());
        g.shapes[s]->computeAABB();
        if (!held.getAABB().overlap(g.shapes[s]->getAABB())) continue;
        fcl::CollisionResultd result;
        fcl::collide(&held, g.shapes[s].get(), request, result);
        if (result.isCollision()) {
          if (why) *why = {StateCollision::Kind::held, core::format_message("", "the held object touches link ", m.names[static_cast<std::size_t>(g.link)])};
          return false;
        }
      }
    }
  }
  if (m.self) {
    if (why) {
      const robot::SelfCollision sc = m.self->first_collision(m.poses);
      if (sc.collides) {
        *why = {StateCollision::Kind::self, core::format_message("", "link ", sc.name_a, " touches link ", sc.name_b)};
        return false;
      }
    } else if (m.self->collides(m.poses)) {
      return false;
    }
  }
  if (why) *why = {};
  return true;
}

double ArmChecker::clearance(const Eigen::VectorXd& q, const CheckMode& mode) const {
  const Impl& m = *impl_;
  m.pose_all(q);
  const double cap = m.params.clearance_cap_m;
  double best = cap;
  const WorldFilter filter{mode.with_target, true};
  for (const LinkObjects& g : m.links) {
    const core::Pose T = m.world_link(g.link);
    for (std::size_t s = 0; s < g.shapes.size(); ++s) {
      if (m.world->inside_object(T * g.T_link_shape[s].translation(), filter)) return 0;
    }
    // The link's sphere grown by the cap touching nothing: the link is at least that clear.
    g.grown->setTransform(T.linear(), T * g.centre);
    g.grown->computeAABB();
    if (!m.world->collides(*g.grown, filter)) continue;
    for (std::size_t s = 0; s < g.shapes.size(); ++s) {
      const core::Pose Ts = T * g.T_link_shape[s];
      g.shapes[s]->setTransform(Ts.linear(), Ts.translation());
      g.shapes[s]->computeAABB();
      best = std::min(best, m.world->distance(*g.shapes[s], filter));
      if (best <= 0) return best;
    }
  }
  if (mode.held) {
    const HeldObject& h = *mode.held;
    const core::Pose T = m.world_link(m.robot.tip_link()) * m.robot.T_tip_tcp() * h.T_tcp_object;
    const WorldFilter held_filter{false, !mode.held_touches_planes};
    fcl::CollisionObjectd grown(std::make_shared<fcl::Sphered>(h.radius_m + cap), T.linear(), T.translation());
    grown.computeAABB();
    if (m.world->collides(grown, held_filter)) {
      // Its bounding box's distance bounds the object's from below; the mesh only when near.
      const core::Pose Tb = T * h.T_object_box;
      fcl::CollisionObjectd box(h.box, Tb.linear(), Tb.translation());
      box.computeAABB();
      const double d_box = m.world->distance(box, held_filter);
      if (d_box > 0.01) {
        best = std::min(best, d_box);
      } else {
        const fcl::CollisionObjectd& held = m.held_object(h);
        best = std::min(best, m.world->distance(held, held_filter));
      }
    }
  }
  return best;
}

double ArmChecker::displacement_bound(const Eigen::VectorXd& qa, const Eigen::VectorXd& qb, const CheckMode& mode) const {
  const Impl& m = *impl_;
  const Eigen::ArrayXd dq = (qb - qa).array().abs();
  double L = (m.reach.array() * dq).sum();
  if (mode.held) {
    // The held object rides on the tip: its points are at most the chain to the tip, the TCP
    // offset, the grasp offset and its radius from each axis.
    const double extra = m.tcp_offset + mode.held->T_tcp_object.translation().norm() + mode.held->radius_m;
    L = std::max(L, ((m.path_to_tip.array() + extra) * dq).sum());
  }
  return L;
}

const Eigen::Vector3d& ArmChecker::reach_centre() const { return impl_->reach_centre; }
double ArmChecker::reach_radius_m() const { return impl_->reach_radius; }

core::Pose ArmChecker::tcp_world(const Eigen::VectorXd& q) const { return impl_->T_world_base * impl_->robot.tcp_pose(q); }
const robot::RobotModel& ArmChecker::robot() const { return impl_->robot; }
const CollisionWorld& ArmChecker::world() const { return *impl_->world; }
const core::Pose& ArmChecker::T_world_base() const { return impl_->T_world_base; }

}  // namespace wsm::plan
