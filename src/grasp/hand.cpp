// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/grasp/hand.h"

#include <Eigen/Geometry>
#include <cmath>
#include <set>
#include <stdexcept>

#include "wsm/core/checks.h"
#include "wsm/core/format.h"
#include "wsm/core/mesh_primitives.h"

namespace wsm::grasp {

namespace {

void require_size(const char* where, const std::string& part, const Eigen::Vector3d& size) {
  if (!size.allFinite() || (size.array() <= 0).any()) {
    throw std::invalid_argument(core::format_message(where, part, " size_m=(", size.transpose(),
                                                     ") must be finite and > 0"));
  }
}

// A finger frame at `position` in the hand frame whose pad faces (closes along) `closing`,
// with its length along the hand's z.
core::Pose finger_frame(const Eigen::Vector3d& position, const Eigen::Vector3d& closing) {
  core::Pose T = core::Pose::Identity();
  const Eigen::Vector3d y = closing.normalized();
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  T.linear().col(0) = y.cross(z);
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = position;
  return T;
}

// The palm: one box behind the palm face z = 0.
HandBox palm_box(const Eigen::Vector3d& size) {
  HandBox b;
  b.T_hand_box.translation() = Eigen::Vector3d(0, 0, -size.z() / 2);
  b.size_m = size;
  return b;
}

}  // namespace

void Hand::validate(const char* where) const {
  if (fingers.empty())
    throw std::invalid_argument(core::format_message(where, "hand '", name, "' has no fingers"));
  if (preshapes.empty())
    throw std::invalid_argument(core::format_message(where, "hand '", name, "' has no preshapes"));
  for (std::size_t i = 0; i < palm.size(); ++i) {
    require_size(where, "palm box " + std::to_string(i), palm[i].size_m);
    if (!core::is_rigid(palm[i].T_hand_box, 1e-6)) {
      throw std::invalid_argument(
          core::format_message(where, "palm box ", i, " pose is not a finite rigid motion"));
    }
  }
  for (const Finger& f : fingers) {
    require_size(where, "finger '" + f.name + "'", f.size_m);
    if (!(std::isfinite(f.max_travel_m) && f.max_travel_m > 0)) {
      throw std::invalid_argument(core::format_message(
          where, "finger '", f.name, "' max_travel_m=", f.max_travel_m, " must be finite and > 0"));
    }
  }
  std::set<std::string> names;
  for (const Preshape& p : preshapes) {
    if (p.name.empty() || !names.insert(p.name).second) {
      throw std::invalid_argument(
          core::format_message(where, "preshape name '", p.name, "' is empty or repeated"));
    }
    if (p.T_hand_finger.size() != fingers.size()) {
      throw std::invalid_argument(core::format_message(where, "preshape '", p.name, "' places ",
                                                       p.T_hand_finger.size(),
                                                       " fingers, the hand has ", fingers.size()));
    }
    for (std::size_t i = 0; i < fingers.size(); ++i) {
      const core::Pose& T = p.T_hand_finger[i];
      if (!core::is_rigid(T, 1e-6)) {
        throw std::invalid_argument(core::format_message(where, "preshape '", p.name, "' finger '",
                                                         fingers[i].name,
                                                         "' pose is not a finite rigid motion"));
      }
      // The approach sweeps a finger along the hand's z; the sweep is exact along a box axis.
      const Eigen::Vector3d z_in_finger = T.linear().transpose().col(2);
      if (z_in_finger.cwiseAbs().maxCoeff() < 1 - 1e-9) {
        throw std::invalid_argument(
            core::format_message(where, "preshape '", p.name, "' finger '", fingers[i].name,
                                 "': the hand's z must lie along one of the finger's axes"));
      }
    }
  }
  core::require_finite_nonnegative(where, "friction", friction);
  core::require_finite_nonnegative(where, "torsion_per_force_m", torsion_per_force_m);
}

const Preshape& Hand::preshape(std::string_view wanted, const char* where) const {
  std::string known;
  for (const Preshape& p : preshapes) {
    if (p.name == wanted) return p;
    known += (known.empty() ? "" : ", ") + p.name;
  }
  throw std::invalid_argument(core::format_message(where, "hand '", name, "' has no preshape '",
                                                   wanted, "' (it has: ", known, ")"));
}

HandBox finger_box(const Finger& finger, const core::Pose& T_hand_finger, double q) {
  // The box spans x ∈ [−w/2, w/2], y ∈ [−t, 0], z ∈ [0, L] in the finger frame, moved by q along y.
  HandBox b;
  b.T_hand_box = T_hand_finger;
  b.T_hand_box.translation() =
      T_hand_finger * Eigen::Vector3d(0, q - finger.size_m.y() / 2, finger.size_m.z() / 2);
  b.size_m = finger.size_m;
  return b;
}

Hand parallel_jaw_hand(const ParallelJawHand& jaw, const ParallelJawShape& shape) {
  constexpr const char* kWhere = "wsm::grasp::parallel_jaw_hand";
  core::require_finite_positive(kWhere, "max_opening_m", jaw.max_opening_m);
  core::require_finite_positive(kWhere, "finger_length_m", jaw.finger_length_m);
  core::require_finite_positive(kWhere, "finger_width_m", shape.finger_width_m);
  core::require_finite_positive(kWhere, "finger_thickness_m", shape.finger_thickness_m);
  Hand h;
  h.name = "parallel-jaw";
  h.palm = {palm_box(shape.palm_size_m)};
  const Eigen::Vector3d size(shape.finger_width_m, shape.finger_thickness_m, jaw.finger_length_m);
  const double half = jaw.max_opening_m / 2;
  h.fingers = {{"left", size, half}, {"right", size, half}};
  h.preshapes = {{"pinch",
                  {finger_frame(Eigen::Vector3d(0, -half, 0), Eigen::Vector3d::UnitY()),
                   finger_frame(Eigen::Vector3d(0, half, 0), -Eigen::Vector3d::UnitY())}}};
  h.friction = jaw.friction;
  h.torsion_per_force_m = jaw.torsion_per_force_m;
  h.validate(kWhere);
  return h;
}

Hand three_finger_hand(const ThreeFingerHandParams& p) {
  constexpr const char* kWhere = "wsm::grasp::three_finger_hand";
  core::require_finite_positive(kWhere, "max_opening_m", p.max_opening_m);
  core::require_finite_positive(kWhere, "finger_width_m", p.finger_width_m);
  core::require_finite_positive(kWhere, "finger_thickness_m", p.finger_thickness_m);
  core::require_finite_positive(kWhere, "finger_length_m", p.finger_length_m);
  core::require_finite_positive(kWhere, "finger_spacing_m", p.finger_spacing_m);
  if (p.finger_spacing_m < p.finger_width_m) {
    throw std::invalid_argument(core::format_message(
        kWhere, "finger_spacing_m=", p.finger_spacing_m, " is less than finger_width_m=",
        p.finger_width_m, " (the side-by-side fingers would overlap)"));
  }
  Hand h;
  h.name = "three-finger";
  h.palm = {palm_box(p.palm_size_m)};
  const Eigen::Vector3d size(p.finger_width_m, p.finger_thickness_m, p.finger_length_m);
  const double r = p.max_opening_m / 2;
  h.fingers = {{"A", size, r}, {"B", size, r}, {"C", size, r}};
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  // B and C side by side opposing the thumb A, `spacing` apart along x.
  auto opposed = [&](const char* name, double spacing) {
    return Preshape{name,
                    {finger_frame(Eigen::Vector3d(0, r, 0), -y),
                     finger_frame(Eigen::Vector3d(-spacing / 2, -r, 0), y),
                     finger_frame(Eigen::Vector3d(spacing / 2, -r, 0), y)}};
  };
  Preshape tripod{"tripod", {}};
  for (const double deg : {90.0, 210.0, 330.0}) {  // A where it sits in "basic", B and C 120° on
    const double a = deg * M_PI / 180;
    const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0);
    tripod.T_hand_finger.push_back(finger_frame(r * radial, -radial));
  }
  h.preshapes = {opposed("basic", p.finger_spacing_m), opposed("pinch", p.finger_width_m), tripod};
  h.friction = p.friction;
  h.torsion_per_force_m = p.torsion_per_force_m;
  h.validate(kWhere);
  return h;
}

std::vector<HandBox> hand_boxes(const Hand& hand, std::string_view preshape,
                                const std::vector<double>& closure_m) {
  constexpr const char* kWhere = "wsm::grasp::hand_boxes";
  hand.validate(kWhere);
  const Preshape& p = hand.preshape(preshape, kWhere);
  if (!closure_m.empty() && closure_m.size() != hand.fingers.size()) {
    throw std::invalid_argument(core::format_message(
        kWhere, closure_m.size(), " closures given for ", hand.fingers.size(), " fingers"));
  }
  std::vector<HandBox> out = hand.palm;
  for (std::size_t i = 0; i < hand.fingers.size(); ++i) {
    const double q = closure_m.empty() ? 0.0 : closure_m[i];
    if (!(q >= 0 && q <= hand.fingers[i].max_travel_m)) {
      throw std::invalid_argument(
          core::format_message(kWhere, "closure of finger '", hand.fingers[i].name, "'=", q,
                               " must be in [0, ", hand.fingers[i].max_travel_m, "]"));
    }
    out.push_back(finger_box(hand.fingers[i], p.T_hand_finger[i], q));
  }
  return out;
}

core::Mesh hand_mesh(const Hand& hand, std::string_view preshape,
                     const std::vector<double>& closure_m) {
  core::Mesh mesh;
  for (const HandBox& b : hand_boxes(hand, preshape, closure_m)) {
    core::Mesh part = core::make_box(b.size_m);
    const Eigen::Matrix3f R = b.T_hand_box.linear().cast<float>();
    const Eigen::Vector3f t = b.T_hand_box.translation().cast<float>();
    for (auto& v : part.vertices) v = R * v + t;
    for (auto& n : part.normals) n = R * n;
    core::append_mesh(mesh, part);
  }
  return mesh;
}

}  // namespace wsm::grasp
