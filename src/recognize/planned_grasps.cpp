// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/recognize/planned_grasps.h"

#include <algorithm>
#include <stdexcept>

#include "wsm/grasp/surface_samples.h"

namespace wsm::recognize {

GraspPlanParams fast_grasp_params() {
  GraspPlanParams p;
  p.generation.cone_edges = 4;
  p.generation.offset_steps = 1;
  return p;
}

std::vector<Grasp> grasps_on_primitive(const grasp::Primitive& primitive, const GraspPlanParams& params) {
  if (params.max_grasps == 0) throw std::invalid_argument("[wsm::recognize::grasps_on_primitive] max_grasps must be >= 1");
  const std::vector<grasp::GraspCandidate> candidates = grasp::parallel_jaw_grasps(primitive, params.hand, params.generation);
  std::vector<Grasp> out;
  // parallel_jaw_grasps puts the grasp frame's origin at the pads' contact midpoint, half a pad
  // inside the face; the access gripper's origin is at the fingertips, half a pad farther in.
  core::Pose tip = core::Pose::Identity();
  tip.translation().z() = 0.5 * params.hand.pad_depth_m;
  double best = 0;
  for (const grasp::GraspCandidate& c : candidates) {
    if (params.force_closure_only && !c.quality.force_closure) continue;
    Grasp g;
    g.T_object_gripper = primitive.T_frame_primitive * c.T_primitive_grasp * tip;
    g.width_m = c.opening_m;
    g.epsilon = c.quality.epsilon;
    g.volume = c.quality.volume;
    g.force_closure = c.quality.force_closure;
    g.preshape = c.preshape;
    best = std::max(best, g.epsilon);
    out.push_back(std::move(g));
    if (out.size() == params.max_grasps) break;  // candidates come best epsilon first
  }
  for (Grasp& g : out) g.quality = best > 0 ? g.epsilon / best : 0;
  return out;
}

std::vector<Grasp> plan_object_grasps(const core::Mesh& mesh, const GraspPlanParams& params,
                                      std::vector<grasp::Primitive>* primitives) {
  if (mesh.empty()) throw std::invalid_argument("[wsm::recognize::plan_object_grasps] the mesh is empty");
  const std::vector<Eigen::Vector3d> samples = grasp::surface_samples(mesh, params.surface_samples, params.seed);
  std::vector<grasp::Primitive> fitted = grasp::fit_primitives(samples, params.fit);
  std::vector<Grasp> out = grasps_on_primitive(fitted.front(), params);
  if (primitives) *primitives = std::move(fitted);
  return out;
}

}  // namespace wsm::recognize
