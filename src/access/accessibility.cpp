// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/access/accessibility.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "access/access_views.h"
#include "access/planned_grasps.h"
#include "wsm/core/checks.h"
#include "wsm/core/format.h"
#include "wsm/recognize/planned_grasps.h"

namespace wsm::access {

namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The reasons planned grasps failed, for the status line.
std::string planned_failures(const AccessResult& r) {
  return core::format_message("", r.planned.size(), " planned grasps: ", r.planned_count(PlannedGraspStatus::not_accessible),
                              " not accessible, ", r.planned_count(PlannedGraspStatus::collides),
                              " colliding with the environment, ", r.planned_count(PlannedGraspStatus::palm_meets_target),
                              " with the palm past the target's face, ", r.planned_count(PlannedGraspStatus::too_wide),
                              " too wide, ", r.planned_count(PlannedGraspStatus::off_target), " off the target");
}

}  // namespace

void AccessParams::validate(const char* where) const {
  gripper.validate(where);
  core::require_finite_positive(where, "pixel_m", pixel_m);
  if (max_image_px < 16 || max_image_px > 4096) {
    throw std::invalid_argument(core::format_message(where, "max_image_px=", max_image_px, " must be in [16, 4096]"));
  }
  if (samples_per_axis < 1 || samples_per_axis > 1000) {
    throw std::invalid_argument(core::format_message(where, "samples_per_axis=", samples_per_axis,
                                                     " must be in [1, 1000]"));
  }
  core::require_finite_nonnegative(where, "clearance_m", clearance_m);
  if (clearance_m >= gripper.finger_length_m) {
    throw std::invalid_argument(core::format_message(where, "clearance_m=", clearance_m,
                                                     " must be below finger_length_m=", gripper.finger_length_m));
  }
  core::require_finite_nonnegative(where, "contact_tolerance_m", contact_tolerance_m);
  core::require_finite_nonnegative(where, "min_overlap_m", min_overlap_m);
  core::require_finite_positive(where, "plane_thickness_m", plane_thickness_m);
  core::require_finite_nonnegative(where, "target_margin_m", target_margin_m);
  core::require_finite_nonnegative(where, "target_unknown_margin_m", target_unknown_margin_m);
  core::require_finite_nonnegative(where, "k_o", k_o);
  core::require_finite_nonnegative(where, "k_d", k_d);
  if (robot_base && !robot_base->allFinite()) {
    throw std::invalid_argument(core::format_message(where, "robot_base is not finite"));
  }
  if (gripper_mesh && (gripper_mesh->vertices.empty() || gripper_mesh->triangles.empty())) {
    throw std::invalid_argument(core::format_message(where, "gripper_mesh has no triangles"));
  }
  if (!(planned_direction_tolerance_rad >= 0 && planned_direction_tolerance_rad <= 0.2)) {
    throw std::invalid_argument(core::format_message(where, "planned_direction_tolerance_rad=", planned_direction_tolerance_rad,
                                                     " must be in [0, 0.2]"));
  }
  if (volume_max_grasps < 1 || volume_max_grasps > 1000) {
    throw std::invalid_argument(core::format_message(where, "volume_max_grasps=", volume_max_grasps, " must be in [1, 1000]"));
  }
}

std::string_view to_string(GraspSource source) {
  switch (source) {
    case GraspSource::sampled: return "sampled";
    case GraspSource::planned: return "planned";
    case GraspSource::volume: return "volume";
    case GraspSource::sampled_fallback: return "sampled_fallback";
  }
  return "unknown";
}

std::string_view to_string(PlannedGraspStatus status) {
  switch (status) {
    case PlannedGraspStatus::accepted: return "accepted";
    case PlannedGraspStatus::too_wide: return "too_wide";
    case PlannedGraspStatus::off_target: return "off_target";
    case PlannedGraspStatus::not_accessible: return "not_accessible";
    case PlannedGraspStatus::collides: return "collides";
    case PlannedGraspStatus::palm_meets_target: return "palm_meets_target";
  }
  return "unknown";
}

int AccessResult::planned_count(PlannedGraspStatus which) const {
  return static_cast<int>(std::count_if(planned.begin(), planned.end(),
                                        [which](const PlannedGraspResult& r) { return r.status == which; }));
}

AccessResult analyze_access(render::Renderer& renderer, const scene::WorkspaceModel& model, std::size_t target_index,
                            const AccessParams& params) {
  constexpr const char* kWhere = "wsm::access::analyze_access";
  const auto t_start = Clock::now();
  params.validate(kWhere);
  if (target_index >= model.objects.size()) {
    throw std::invalid_argument(core::format_message(kWhere, "target_index=", target_index, " is out of range (",
                                                     model.objects.size(), " objects)"));
  }
  const scene::ModelObject& obj = model.objects[target_index];
  if (obj.mesh.vertices.empty() || obj.mesh.triangles.empty()) {
    throw std::invalid_argument(core::format_message(kWhere, "target '", obj.name, "' has an empty mesh"));
  }
  obj.mesh.check_consistent(kWhere);
  if (!obj.T_world_object.matrix().allFinite()) {
    throw std::invalid_argument(core::format_message(kWhere, "target '", obj.name, "' pose is not finite"));
  }
  AccessResult result;

  // --- the planned grasps (seed 002 §IV-C), or the bounding volume's on the fly ---------------
  // "default" grasps are the unscored mid-height grasps of databases built before grasps were
  // planned: not worth testing instead of samples.
  const std::vector<recognize::Grasp>* planned = nullptr;
  std::vector<int> indices;
  if (params.planned_grasps) {
    for (std::size_t i = 0; i < obj.grasps.size(); ++i) {
      if (obj.grasps[i].preshape != "default") indices.push_back(static_cast<int>(i));
    }
    if (!indices.empty()) {
      detail::check_planned_grasps(obj.grasps, indices, obj.name, kWhere);
      planned = &obj.grasps;
      result.grasp_source = GraspSource::planned;
    } else if (obj.volume) {
      // On the fitted surface when there is one: the volume is grown by the noise (see
      // scene::ModelObject::surface), and the fingers are not tested against the target.
      const grasp::Primitive& vol = obj.surface ? *obj.surface : *obj.volume;
      if (!core::is_rigid(vol.T_frame_primitive, 1e-6) || !vol.size.allFinite() || !(vol.size.minCoeff() > 0)) {
        throw std::invalid_argument(core::format_message(kWhere, "target '", obj.name, "': its bounding ",
                                                         obj.surface ? "volume's surface" : "volume",
                                                         " needs a rigid pose and a finite size > 0"));
      }
      const auto tv = Clock::now();
      recognize::GraspPlanParams gp = recognize::fast_grasp_params();
      gp.hand = planning_hand(params.gripper);
      gp.generation.clearance_m = params.clearance_m;
      gp.max_grasps = params.volume_max_grasps;
      result.volume_grasps = recognize::grasps_on_primitive(vol, gp);
      result.timing.volume_grasps_ms = ms_since(tv);
      for (std::size_t i = 0; i < result.volume_grasps.size(); ++i) indices.push_back(static_cast<int>(i));
      planned = &result.volume_grasps;
      // A volume wider than the jaws everywhere has none: then sampled as without one.
      if (!indices.empty()) result.grasp_source = GraspSource::volume;
    }
  }

  detail::AccessViews views(renderer, model, target_index, params, result, kWhere);
  result.timing.prepare_ms = ms_since(t_start);
  const auto t_dirs = Clock::now();
  if (planned && !indices.empty()) {
    // Grasps planned on a cluster's fitted surface open to clear its containing volume.
    const bool on_surface = result.grasp_source == GraspSource::volume && obj.surface && obj.volume;
    detail::test_planned_grasps(views, *planned, indices, params, result, on_surface ? &*obj.volume : nullptr);
    std::stable_sort(result.planned.begin(), result.planned.end(),
                     [](const PlannedGraspResult& a, const PlannedGraspResult& b) { return a.index < b.index; });
  }
  // Sampled grasps: without planned ones, or as the documented fallback when none survived.
  const bool fallback = planned && !indices.empty() && result.grasps.empty() && params.sampled_fallback;
  if (fallback) result.grasp_source = GraspSource::sampled_fallback;
  std::vector<recognize::AccessDirection> directions;
  if (!planned || indices.empty() || fallback) {
    const Eigen::Matrix3d R_wo = obj.T_world_object.linear();
    directions = obj.access;
    if (directions.empty()) directions = recognize::default_access_directions(views.target_bounds(), params.gripper.max_opening_m);
    for (std::size_t i = 0; i < directions.size(); ++i) {
      const auto t_dir = Clock::now();
      DirectionResult dr;
      dr.direction_object = directions[i].direction;
      dr.quality = directions[i].quality;
      if (!dr.direction_object.allFinite() || dr.direction_object.norm() < 1e-9) {
        throw std::invalid_argument(core::format_message(kWhere, "accessible direction ", i, " of '", obj.name,
                                                         "' is zero or not finite"));
      }
      dr.direction_world = (R_wo * dr.direction_object).normalized();
      views.render(detail::camera_axes(dr.direction_world, R_wo), dr);
      const int di = static_cast<int>(result.directions.size());
      if (dr.accessible || params.database_grasps) dr.grasps = detail::sample_grasps(views, di, dr, params, result.grasps);
      dr.time_ms = ms_since(t_dir);
      result.directions.push_back(dr);
    }
  }
  result.timing.directions_ms = ms_since(t_dirs);
  if (!params.database_grasps) {
    std::stable_sort(result.grasps.begin(), result.grasps.end(),
                     [](const GraspCandidate& a, const GraspCandidate& b) { return a.score > b.score; });
  }
  if (result.grasps.empty()) {
    std::string why;
    if (planned && !indices.empty()) {
      why = "none of the " + planned_failures(result) + " survived";
      if (fallback) why += "; sampled instead: ";
    }
    if (!planned || indices.empty() || fallback) {
      const bool any = std::any_of(result.directions.begin(), result.directions.end(),
                                   [](const DirectionResult& r) { return r.accessible && !r.planned; });
      why += directions.empty() ? "the target has no accessible direction: it is wider than the jaws' "
                                  "opening across every side"
             : any ? "the target is visible along some direction but no gripper sample reaches it"
                   : "the target is not fully visible along any accessible direction";
    }
    result.status = {core::StatusCode::not_found, why};
  } else if (fallback) {
    result.status.detail = "none of the " + planned_failures(result) + " survived: sampled grasps instead";
  }
  result.timing.total_ms = ms_since(t_start);
  return result;
}

}  // namespace wsm::access
