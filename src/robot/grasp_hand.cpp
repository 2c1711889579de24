// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/robot/grasp_hand.h"

#include <limits>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::robot {
namespace {

struct Aabb {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  void add(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  [[nodiscard]] bool empty() const { return !(lo.x() <= hi.x()); }
};

// The box, in `T_frame_link`'s frame, bounding a link's collision shapes.
Aabb link_bounds(const RobotLink& link, const core::Pose& T_frame_link) {
  Aabb b;
  for (const CollisionShape& s : link.shapes) {
    const core::Pose T = T_frame_link * s.T_link_shape;
    if (s.kind == ShapeKind::mesh && s.mesh) {
      for (const Eigen::Vector3f& v : s.mesh->vertices) b.add(T * v.cast<double>());
      continue;
    }
    Eigen::Vector3d half = Eigen::Vector3d::Zero();
    switch (s.kind) {
      case ShapeKind::box: half = 0.5 * s.size; break;
      case ShapeKind::sphere: half.setConstant(s.size.x()); break;
      case ShapeKind::cylinder: half = Eigen::Vector3d(s.size.x(), s.size.x(), 0.5 * s.size.y()); break;
      case ShapeKind::mesh: break;
    }
    for (int c = 0; c < 8; ++c) {  // the corners of the shape's own bounding box
      b.add(T * Eigen::Vector3d((c & 1) ? half.x() : -half.x(), (c & 2) ? half.y() : -half.y(),
                                (c & 4) ? half.z() : -half.z()));
    }
  }
  return b;
}

}  // namespace

grasp::Hand grasp_hand(const RobotModel& model, double friction) {
  constexpr const char* kWhere = "robot::grasp_hand: ";
  const GripperInfo& g = model.gripper();
  if (!g.present) {
    throw std::invalid_argument(core::format_message(kWhere, "robot '", model.name(),
                                                     "' has no parallel gripper (two finger joints at its tip)"));
  }
  std::vector<core::Pose> poses;
  model.link_poses(model.reference_configuration(), poses);
  const core::Pose T_tcp_base = (poses[static_cast<std::size_t>(model.tip_link())] * model.T_tip_tcp()).inverse();
  const std::vector<RobotLink>& links = model.links();
  auto is_finger = [&](std::size_t i) {
    for (const int f : g.finger_links) {
      if (static_cast<std::size_t>(f) == i) return true;
    }
    return false;
  };
  std::vector<Aabb> palm;
  double palm_face = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (!links[i].gripper || is_finger(i)) continue;
    const Aabb b = link_bounds(links[i], T_tcp_base * poses[i]);
    if (b.empty()) continue;
    palm.push_back(b);
    palm_face = std::max(palm_face, b.hi.z());
  }
  if (palm.empty()) {
    throw std::invalid_argument(core::format_message(kWhere, "robot '", model.name(), "': its hand link has no collision shapes"));
  }
  // Hand frame = the TCP's axes with the origin moved back to the palm's face.
  const Eigen::Vector3d to_hand(0, 0, -palm_face);
  grasp::Hand hand;
  hand.name = model.name();
  hand.friction = friction;
  for (const Aabb& b : palm) {
    grasp::HandBox box;
    box.T_hand_box.translation() = 0.5 * (b.lo + b.hi) + to_hand;
    box.size_m = (b.hi - b.lo).cwiseMax(Eigen::Vector3d::Constant(1e-4));
    hand.palm.push_back(box);
  }
  grasp::Preshape pinch;
  pinch.name = "pinch";
  for (const int f : g.finger_links) {
    const RobotLink& link = links[static_cast<std::size_t>(f)];
    const Aabb b = link_bounds(link, T_tcp_base * poses[static_cast<std::size_t>(f)]);
    if (b.empty()) {
      throw std::invalid_argument(core::format_message(kWhere, "robot '", model.name(), "': finger link '", link.name,
                                                       "' has no collision shapes"));
    }
    // A finger on the +y side closes toward −y; its pad is its inner face.
    const bool plus = b.lo.y() + b.hi.y() > 0;
    const double inner = plus ? b.lo.y() : b.hi.y();
    if (plus ? inner < 0 : inner > 0) {
      throw std::invalid_argument(core::format_message(kWhere, "robot '", model.name(), "': finger link '", link.name,
                                                       "' reaches across the gripper's midplane (load it open)"));
    }
    grasp::Finger finger;
    finger.name = link.name;
    finger.size_m = Eigen::Vector3d(b.hi.x() - b.lo.x(), b.hi.y() - b.lo.y(), b.hi.z() - b.lo.z());
    finger.max_travel_m = std::max(std::abs(inner), 1e-4);
    hand.fingers.push_back(finger);
    // Finger frame: y the closing direction, z along the hand's approach, x = y × z; origin at
    // the pad's root, centred across the finger.
    core::Pose T = core::Pose::Identity();
    const Eigen::Vector3d y(0, plus ? -1.0 : 1.0, 0);
    T.linear().col(1) = y;
    T.linear().col(2) = Eigen::Vector3d::UnitZ();
    T.linear().col(0) = y.cross(Eigen::Vector3d::UnitZ());
    T.translation() = Eigen::Vector3d(0.5 * (b.lo.x() + b.hi.x()), inner, b.lo.z()) + to_hand;
    pinch.T_hand_finger.push_back(T);
  }
  hand.preshapes.push_back(pinch);
  hand.validate(kWhere);
  return hand;
}

}  // namespace wsm::robot
