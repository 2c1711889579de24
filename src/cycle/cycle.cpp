// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/cycle/cycle.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace wsm::cycle {

namespace {

double deg(double rad) { return rad * 180.0 / std::numbers::pi; }

double median(std::vector<double> x) {
  if (x.empty()) return 0;
  std::sort(x.begin(), x.end());
  const std::size_t n = x.size();
  return n % 2 == 1 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

// The model object of `truth`'s model nearest it within 5 cm, or -1.
int match_object(const scene::WorkspaceModel& model, const scene::ModelObject& truth) {
  int best = -1;
  double best_d = 0.05;
  for (std::size_t i = 0; i < model.objects.size(); ++i) {
    const scene::ModelObject& o = model.objects[i];
    if (o.name != truth.name) continue;
    const double d = (o.T_world_object.translation() - truth.T_world_object.translation()).norm();
    if (d < best_d) {
      best_d = d;
      best = static_cast<int>(i);
    }
  }
  return best;
}

// The full rotation error, as the ground truth defines it (no symmetry is assumed).
double rotation_error_deg(const core::Pose& a, const core::Pose& b) { return deg(core::rotation_error_rad(a, b)); }

}  // namespace

PickOutcome plan_target_pick(render::Renderer& renderer, const scene::WorkspaceModel& model,
                             const robot::RobotModel& robot, const plan::PickTaskParams& params,
                             const std::optional<core::Pose>& T_world_base, const std::optional<Eigen::VectorXd>& start) {
  PickOutcome out;
  out.robot = robot.name();
  const auto it = std::find_if(model.objects.begin(), model.objects.end(), [](const auto& o) { return o.target; });
  if (it == model.objects.end()) {
    out.skipped = "no target in the model (not recognized in any view)";
    return out;
  }
  out.target = static_cast<std::size_t>(it - model.objects.begin());
  out.T_world_base = T_world_base ? *T_world_base : plan::base_beside_table(model, out.target);
  const Eigen::VectorXd q0 = start ? *start : robot.reference_configuration();
  out.result = plan::run_pick_task(renderer, model, out.target, robot, out.T_world_base, q0, params);
  out.attempted = true;
  return out;
}

std::vector<StageRow> stage_rows(const std::vector<scene::ViewReport>& views, const scene::FinishReport& finish,
                                 const PickOutcome* pick) {
  static const char* const names[7] = {"keypoints", "planes", "recognition", "masking", "octree", "registration",
                                       "view_total"};
  std::vector<StageRow> rows;
  std::vector<double> sum(7, 0.0);
  double views_total = 0;
  for (const scene::ViewReport& v : views) {
    const scene::ViewTimings& t = v.timing;
    const double values[7] = {t.keypoints_ms, t.planes_ms,       t.recognition_ms, t.masking_ms,
                              t.octree_ms,    t.registration_ms, t.total_ms};
    StageRow r{v.name, {}};
    for (int k = 0; k < 7; ++k) {
      r.stages.emplace_back(names[k], values[k]);
      sum[static_cast<std::size_t>(k)] += values[k];
    }
    views_total += t.total_ms;
    rows.push_back(std::move(r));
  }
  if (!views.empty()) {
    StageRow mean{"mean", {}};
    for (std::size_t k = 0; k < sum.size(); ++k) {
      mean.stages.emplace_back(rows.front().stages[k].first, sum[k] / static_cast<double>(views.size()));
    }
    rows.push_back(std::move(mean));
  }
  StageRow model{"model", {}};
  double access_ms = 0, plan_ms = 0;
  if (pick != nullptr && pick->attempted) {
    access_ms = pick->result.access_ms;
    plan_ms = pick->result.world_ms + pick->result.plan.planning_ms;
  }
  model.stages = {{"octree_build", finish.octree_build_ms},
                  {"access", access_ms},
                  {"plan", plan_ms},
                  {"total", views_total + finish.octree_build_ms + access_ms + plan_ms}};
  rows.push_back(std::move(model));
  return rows;
}

Evaluation evaluate(const scene::WorkspaceModel& model, const scene::WorkspaceModel& truth,
                    const std::vector<core::Pose>& true_camera_poses, const PickOutcome* pick) {
  Evaluation e;
  // The table.
  const auto true_table = std::find_if(truth.planes.begin(), truth.planes.end(), [](const auto& p) { return p.name == "table"; });
  const auto table = std::find_if(model.planes.begin(), model.planes.end(), [](const auto& p) { return p.name == "table"; });
  if (true_table != truth.planes.end() && table != model.planes.end()) {
    e.table_found = true;
    const core::Plane& a = table->plane;
    const core::Plane& b = true_table->plane;
    const double c = std::clamp(std::abs(a.normal.dot(b.normal)), -1.0, 1.0);
    e.table_normal_deg = deg(std::acos(c));
    // Offset: the true plane's distance from the model plane's centre (its bounds' centre, or
    // its foot point).
    const Eigen::Vector3d p = a.has_bounds ? Eigen::Vector3d(a.bounds.T_frame_box.translation()) : Eigen::Vector3d(-a.offset * a.normal);
    e.table_offset_m = std::abs(b.signed_distance(p));
  }
  // Objects.
  for (const scene::ModelObject& t : truth.objects) {
    if (!t.known) continue;
    ++e.known_objects;
    const int m = match_object(model, t);
    if (m >= 0) ++e.known_found;
    if (t.target && m >= 0) {
      const scene::ModelObject& o = model.objects[static_cast<std::size_t>(m)];
      e.target_recognized = true;
      e.target_translation_m = (o.T_world_object.translation() - t.T_world_object.translation()).norm();
      e.target_rotation_deg = rotation_error_deg(o.T_world_object, t.T_world_object);
    }
  }
  for (const scene::ModelObject& o : model.objects) {
    if (!o.known) continue;  // an unknown cluster's bounding volume: no recognition to be false
    bool near = false;
    for (const scene::ModelObject& t : truth.objects) {
      if (t.name == o.name && (t.T_world_object.translation() - o.T_world_object.translation()).norm() < 0.05) near = true;
    }
    e.false_objects += near ? 0 : 1;
  }
  // The octree: vertices and triangle centroids of the true unknown obstacles.
  if (model.obstacles && model.locality) {
    std::size_t missed = 0, unknown = 0;
    for (const scene::ModelObject& t : truth.objects) {
      if (t.known) continue;
      std::vector<Eigen::Vector3d> samples;
      for (const Eigen::Vector3f& v : t.mesh.vertices) samples.push_back(t.T_world_object * v.cast<double>());
      for (const auto& tri : t.mesh.triangles) {
        const Eigen::Vector3f c = (t.mesh.vertices[tri[0]] + t.mesh.vertices[tri[1]] + t.mesh.vertices[tri[2]]) / 3.0f;
        samples.push_back(t.T_world_object * c.cast<double>());
      }
      for (const Eigen::Vector3d& p : samples) {
        if ((p - model.locality->centre).norm() > model.locality->radius_m) continue;
        ++e.obstacle_samples;
        const octree::CellState s = model.obstacles->state_at(p);
        missed += s == octree::CellState::empty ? 1 : 0;
        unknown += s == octree::CellState::unknown ? 1 : 0;
      }
    }
    if (e.obstacle_samples > 0) {
      e.missed_obstacle_fraction = static_cast<double>(missed) / static_cast<double>(e.obstacle_samples);
      e.unknown_obstacle_fraction = static_cast<double>(unknown) / static_cast<double>(e.obstacle_samples);
    }
  }
  // Registration.
  std::vector<double> t_err, r_err;
  for (std::size_t i = 0; i < model.views.size() && i < true_camera_poses.size(); ++i) {
    if (!model.views[i].registered) continue;
    t_err.push_back(core::translation_error_m(model.views[i].T_world_camera, true_camera_poses[i]));
    r_err.push_back(deg(core::rotation_error_rad(model.views[i].T_world_camera, true_camera_poses[i])));
  }
  e.registered_views = t_err.size();
  if (!t_err.empty()) {
    e.registration_median_m = median(t_err);
    e.registration_max_m = *std::max_element(t_err.begin(), t_err.end());
    e.registration_median_deg = median(r_err);
    e.registration_max_deg = *std::max_element(r_err.begin(), r_err.end());
  }
  e.plan_success = pick != nullptr && pick->success();
  return e;
}

}  // namespace wsm::cycle
