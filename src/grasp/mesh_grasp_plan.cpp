// SPDX-License-Identifier: BSD-3-Clause
// Offline grasp planning on a mesh (seed 002 §IV-C): starting positions and approach
// directions from the primitives, every preshape on every approach, each simulated against the
// mesh; the grasps ranked force closure first, then by epsilon ("largest sphere in grasp
// wrench space"), duplicates dropped.
#include <Eigen/Geometry>
#include <algorithm>
#include <limits>
#include <stdexcept>

#include "grasp/mesh_grasp_detail.h"
#include "wsm/core/format.h"
#include "wsm/core/parallel.h"
#include "wsm/grasp/mesh_grasp.h"

namespace wsm::grasp {

namespace {

constexpr const char* kWhere = "wsm::grasp::plan_mesh_grasps";

// How far the hand reaches ahead of its palm face (+z) in a preshape, fingers open.
double reach_ahead(const Hand& hand, const Preshape& p) {
  double z = 0;
  std::vector<HandBox> boxes = hand.palm;
  for (std::size_t i = 0; i < hand.fingers.size(); ++i)
    boxes.push_back(finger_box(hand.fingers[i], p.T_hand_finger[i], 0));
  for (const HandBox& b : boxes) {
    const Eigen::Vector3d half = b.size_m / 2;
    z = std::max(
        z, b.T_hand_box.translation().z() + b.T_hand_box.linear().row(2).cwiseAbs().dot(half));
  }
  return z;
}

struct Candidate {
  const Preshape* preshape;
  ApproachKind kind;
  core::Pose T_start;
};

}  // namespace

MeshGraspPlan plan_mesh_grasps(const MeshGraspTarget& target,
                               const std::vector<Primitive>& primitives, const Hand& hand,
                               const MeshGraspParams& params) {
  hand.validate(kWhere);
  detail::validate_mesh_grasp_params(params, kWhere);
  if (primitives.empty())
    throw std::invalid_argument(core::format_message(kWhere, "no primitives given"));
  std::vector<const Preshape*> preshapes;
  if (params.preshapes.empty()) {
    for (const Preshape& p : hand.preshapes) preshapes.push_back(&p);
  } else {
    for (const std::string& name : params.preshapes)
      preshapes.push_back(&hand.preshape(name, kWhere));
  }

  // Start poses: on each approach line, the hand's axes the approach's, far enough back that
  // no part of the hand is inside the object's bounding sphere (margin 1 cm).
  std::vector<Candidate> candidates;
  for (const Primitive& prim : primitives) {
    for (const Approach& a : primitive_approaches(prim, params.approaches)) {
      const core::Pose T_object_grasp = prim.T_frame_primitive * a.T_primitive_grasp;
      const Eigen::Vector3d dir = T_object_grasp.linear().col(2);
      const Eigen::Vector3d centre = T_object_grasp.translation();
      for (const Preshape* p : preshapes) {
        const double back = (centre - target.bounding_center()).dot(dir) + reach_ahead(hand, *p) +
                            target.bounding_radius_m() + 0.01;
        core::Pose T_start = T_object_grasp;
        T_start.translation() = centre - back * dir;
        candidates.push_back({p, a.kind, T_start});
      }
    }
  }

  std::vector<MeshGrasp> sims(candidates.size());
  core::parallel_chunks(candidates.size(), params.threads, [&](std::size_t k) {
    sims[k] = detail::simulate(target, hand, *candidates[k].preshape, candidates[k].T_start, params,
                               false);
    sims[k].approach = candidates[k].kind;
  });

  MeshGraspPlan plan;
  plan.candidates = sims.size();
  std::vector<MeshGrasp> ok;
  for (MeshGrasp& g : sims) {
    switch (g.status) {
      case MeshGraspStatus::ok:
        ok.push_back(std::move(g));
        break;
      case MeshGraspStatus::no_contact:
        ++plan.no_contact;
        break;
      case MeshGraspStatus::collision_at_start:
        ++plan.collision_at_start;
        break;
      case MeshGraspStatus::fingers_missed:
        ++plan.fingers_missed;
        break;
    }
  }
  std::stable_sort(ok.begin(), ok.end(), [](const MeshGrasp& a, const MeshGrasp& b) {
    if (a.quality.force_closure != b.quality.force_closure) return a.quality.force_closure;
    return a.quality.epsilon > b.quality.epsilon;
  });
  for (MeshGrasp& g : ok) {
    const bool duplicate =
        std::any_of(plan.grasps.begin(), plan.grasps.end(), [&](const MeshGrasp& kept) {
          return kept.preshape == g.preshape &&
                 core::translation_error_m(kept.T_object_hand, g.T_object_hand) <
                     params.duplicate_distance_m &&
                 core::rotation_error_rad(kept.T_object_hand, g.T_object_hand) <
                     params.duplicate_angle_rad;
        });
    if (duplicate) {
      ++plan.duplicates;
      continue;
    }
    plan.force_closure += g.quality.force_closure ? 1 : 0;
    plan.grasps.push_back(std::move(g));
  }
  return plan;
}

MeshGraspPlan plan_mesh_grasps(const core::Mesh& mesh, const std::vector<Primitive>& primitives,
                               const Hand& hand, const MeshGraspParams& params) {
  return plan_mesh_grasps(MeshGraspTarget(mesh), primitives, hand, params);
}

}  // namespace wsm::grasp
