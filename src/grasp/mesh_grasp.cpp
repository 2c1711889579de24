// SPDX-License-Identifier: BSD-3-Clause
// One grasp simulated against a mesh (seed 002 §IV-C, GraspIt!-style): approach until the
// first touch, back off, close the fingers until they touch, score the pads' contacts.
#include "wsm/grasp/mesh_grasp.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "grasp/box_sweep.h"
#include "grasp/mesh_grasp_detail.h"
#include "wsm/core/checks.h"
#include "wsm/core/format.h"

namespace wsm::grasp {

std::string_view to_string(MeshGraspStatus status) {
  switch (status) {
    case MeshGraspStatus::ok:
      return "ok";
    case MeshGraspStatus::no_contact:
      return "no_contact";
    case MeshGraspStatus::collision_at_start:
      return "collision_at_start";
    case MeshGraspStatus::fingers_missed:
      return "fingers_missed";
  }
  return "unknown";
}

MeshGraspTarget::MeshGraspTarget(const core::Mesh& mesh) {
  constexpr const char* kWhere = "wsm::grasp::MeshGraspTarget";
  bvh_ = std::make_shared<const detail::TriangleBvh>(mesh, kWhere);
  const core::Bounds3 b = mesh.bounds();
  const Eigen::Vector3d lo = b.min.cast<double>(), hi = b.max.cast<double>();
  bounding_center_ = 0.5 * (lo + hi);
  // The enclosed volume's centroid: the signed tetrahedra from the origin to each triangle
  // (divergence theorem), exact for a closed mesh wound counter-clockwise from outside.
  double volume = 0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d p = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d q = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d r = mesh.vertices[t[2]].cast<double>();
    const double v = p.dot(q.cross(r)) / 6;
    volume += v;
    moment += v * (p + q + r) / 4;
  }
  center_ = bounding_center_;
  if (volume > 0) {
    const Eigen::Vector3d c = moment / volume;
    if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) center_ = c;
  }
  for (const auto& v : mesh.vertices) {
    torque_scale_m_ = std::max(torque_scale_m_, (v.cast<double>() - center_).norm());
    bounding_radius_m_ = std::max(bounding_radius_m_, (v.cast<double>() - bounding_center_).norm());
  }
}

namespace detail {

void validate_mesh_grasp_params(const MeshGraspParams& p, const char* where) {
  core::require_finite_positive(where, "standoff_m", p.standoff_m);
  core::require_finite_nonnegative(where, "max_approach_m", p.max_approach_m);
  core::require_finite_nonnegative(where, "contact_tolerance_m", p.contact_tolerance_m);
  if (p.cone_edges < 3) {
    throw std::invalid_argument(
        core::format_message(where, "cone_edges=", p.cone_edges, " must be >= 3"));
  }
  core::require_finite_nonnegative(where, "duplicate_distance_m", p.duplicate_distance_m);
  core::require_finite_nonnegative(where, "duplicate_angle_rad", p.duplicate_angle_rad);
  if (p.threads < 0)
    throw std::invalid_argument(
        core::format_message(where, "threads=", p.threads, " must be >= 0"));
}

// The box swept along the hand's z (the approach) or a finger's y (its closing).
SweptBox swept(const core::Pose& T_object_hand, const HandBox& b,
               const Eigen::Vector3d& direction_hand, double distance) {
  SweptBox s;
  s.T_object_box = T_object_hand * b.T_hand_box;
  s.half_m = b.size_m / 2;
  const Eigen::Vector3d d =
      b.T_hand_box.linear().transpose() * direction_hand;  // in the box's axes
  d.cwiseAbs().maxCoeff(&s.axis);
  s.sign = d[s.axis] > 0 ? 1.0 : -1.0;
  s.max_distance_m = distance;
  return s;
}

MeshGrasp simulate(const MeshGraspTarget& target, const Hand& hand, const Preshape& preshape,
                   const core::Pose& T_start, const MeshGraspParams& params, bool score_partial) {
  MeshGrasp g;
  g.preshape = preshape.name;
  g.T_object_hand = T_start;
  g.T_object_grasp = T_start;
  const Eigen::Vector3d approach = T_start.linear().col(2);
  double max_travel = params.max_approach_m;
  if (max_travel == 0) {
    // Past this the palm face is beyond the bounding sphere: nothing is left to touch.
    max_travel = std::max(0.0, (target.bounding_center() - T_start.translation()).dot(approach) +
                                   target.bounding_radius_m());
  }

  // 1. Approach: every box of the hand moves along the hand's z; the first touch stops it.
  std::vector<HandBox> boxes = hand.palm;
  for (std::size_t i = 0; i < hand.fingers.size(); ++i) {
    boxes.push_back(finger_box(hand.fingers[i], preshape.T_hand_finger[i], 0.0));
  }
  double first = std::numeric_limits<double>::infinity();
  std::size_t first_box = 0;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const SweepHit h =
        sweep_box(target.bvh(), swept(T_start, boxes[i], Eigen::Vector3d::UnitZ(), max_travel),
                  params.contact_tolerance_m);
    if (h.overlap_at_start) {
      g.status = MeshGraspStatus::collision_at_start;
      g.first_touch = i < hand.palm.size() ? "palm" : hand.fingers[i - hand.palm.size()].name;
      return g;
    }
    if (h.hit && h.distance_m < first) {
      first = h.distance_m;
      first_box = i;
    }
  }
  if (!std::isfinite(first)) {
    g.status = MeshGraspStatus::no_contact;
    return g;
  }
  g.first_touch =
      first_box < hand.palm.size() ? "palm" : hand.fingers[first_box - hand.palm.size()].name;
  // 2. Back off by the standoff (not behind the start).
  g.approach_travel_m = std::max(0.0, first - params.standoff_m);
  g.T_object_hand = T_start * Eigen::Translation3d(0, 0, g.approach_travel_m);

  // 3. Close: each finger moves along its y until its pad touches or its travel ends.
  g.status = MeshGraspStatus::ok;
  g.closure_m.assign(hand.fingers.size(), 0.0);
  for (std::size_t i = 0; i < hand.fingers.size(); ++i) {
    const Finger& f = hand.fingers[i];
    const HandBox& b = boxes[hand.palm.size() + i];
    const Eigen::Vector3d closing = preshape.T_hand_finger[i].linear().col(1);
    const SweepHit h = sweep_box(target.bvh(), swept(g.T_object_hand, b, closing, f.max_travel_m),
                                 params.contact_tolerance_m);
    if (!h.hit) {
      g.closure_m[i] = f.max_travel_m;
      g.status = MeshGraspStatus::fingers_missed;
      continue;
    }
    g.closure_m[i] = h.distance_m;
    g.contacts.push_back({h.point, h.normal});
    g.contact_finger.push_back(i);
  }
  if (!g.contacts.empty()) {
    Eigen::Vector3d mean = Eigen::Vector3d::Zero();
    for (const Contact& c : g.contacts) mean += c.point;
    g.T_object_grasp.translation() = mean / static_cast<double>(g.contacts.size());
  } else {
    g.T_object_grasp = g.T_object_hand;
  }
  // 4. Quality: finger pads are soft contacts; torques about the object's centre scaled by
  // its largest radius (Ferrari and Canny's choice).
  if (g.contacts.size() >= 2 && (score_partial || g.status == MeshGraspStatus::ok)) {
    WrenchSpaceParams wp;
    wp.model = ContactModel::soft_finger;
    wp.friction = hand.friction;
    wp.torsion_per_force_m = hand.torsion_per_force_m;
    wp.cone_edges = params.cone_edges;
    wp.center = target.center();
    wp.torque_scale_m = target.torque_scale_m();
    g.quality = grasp_quality(g.contacts, wp);
  }
  return g;
}

}  // namespace detail

MeshGrasp simulate_grasp(const MeshGraspTarget& target, const Hand& hand, std::string_view preshape,
                         const core::Pose& T_object_hand_start, const MeshGraspParams& params) {
  constexpr const char* kWhere = "wsm::grasp::simulate_grasp";
  hand.validate(kWhere);
  detail::validate_mesh_grasp_params(params, kWhere);
  const Preshape& p = hand.preshape(preshape, kWhere);
  if (!core::is_rigid(T_object_hand_start, 1e-6)) {
    throw std::invalid_argument(
        core::format_message(kWhere, "T_object_hand_start is not a finite rigid motion:\n",
                             T_object_hand_start.matrix()));
  }
  return detail::simulate(target, hand, p, T_object_hand_start, params, true);
}

}  // namespace wsm::grasp
