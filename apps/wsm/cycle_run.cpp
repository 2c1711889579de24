// SPDX-License-Identifier: BSD-3-Clause
#include "cycle_run.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "load_input.h"
#include "viewer_assets.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/core/memory_policy.h"
#include "wsm/io/file_error.h"
#include "wsm/recognize/object_database.h"
#include "wsm/render/renderer.h"
#include "wsm/scene/workspace_file.h"
#include "wsm/sim/random.h"

namespace wsm::cli {

namespace fs = std::filesystem;

namespace {


struct ReadView {
  scene::PipelineView view;
  std::optional<core::Pose> true_pose;  ///< the input's camera pose (ground truth or kinematics)
};

ReadView read_view(const ViewSource& s) {
  ReadView out;
  scene::PipelineView& v = out.view;
  if (s.frame) {
    LoadedInput in = load_input_frame(s.path, {}, *s.frame, "--frames");
    io::Frame f = std::move(in.first_frame);
    v.name = f.name;
    v.camera = f.camera;
    out.true_pose = f.T_world_camera;
    v.T_world_camera = f.T_world_camera;
    if (!f.right.empty()) {
      v.image = std::move(f.color);
      v.right = std::move(f.right);
      v.baseline_m = f.baseline_m;
    } else {
      v.cloud = frame_to_cloud(f);
      if (!f.color.empty() && f.color.width == f.depth.width && f.color.height == f.depth.height) v.image = std::move(f.color);
    }
    return out;
  }
  LoadedInput in = load_input(s.path, {});
  if (in.kind == InputKind::mesh) throw std::invalid_argument(s.path + " is a mesh, not a view: give clouds, RGB-D or dataset folders");
  v.name = fs::path(s.path).filename().string();
  core::Cloud cloud = std::move(in.cloud);
  if (cloud.count_finite() == 0) throw std::invalid_argument(s.path + " has no finite points: nothing to model");
  CameraCloud cc = camera_frame_cloud(std::move(cloud), s.path);
  cloud = std::move(cc.cloud);
  v.camera = cc.camera;
  if (cloud.has_colors()) v.image = core::color_image(cloud);
  v.cloud = std::move(cloud);
  return out;
}

core::Pose perturbed(const core::Pose& T, double sigma_m, double sigma_rad, sim::Random& rng) {
  const Eigen::Vector3d dt(rng.normal(), rng.normal(), rng.normal());
  const Eigen::Vector3d w(rng.normal(), rng.normal(), rng.normal());
  core::Pose out = T;
  out.translation() += sigma_m * dt;
  const double angle = sigma_rad * w.norm();
  if (angle > 0) out.linear() = Eigen::AngleAxisd(angle, w.normalized()).toRotationMatrix() * T.linear();
  return out;
}

}  // namespace

Progress::Progress(std::string what, std::size_t total, const GlobalOptions& g)
    : what_(std::move(what)), total_(total), on_(!g.quiet && !g.json && ::isatty(2) == 1) {}

void Progress::step(std::size_t done, const std::string& note) const {
  if (!on_) return;
  const int width = 30;
  const int filled = total_ == 0 ? width : static_cast<int>(width * done / total_);
  std::fprintf(stderr, "\r%s [%s%s] %zu/%zu %-30.30s", what_.c_str(), std::string(static_cast<std::size_t>(filled), '#').c_str(),
               std::string(static_cast<std::size_t>(width - filled), '.').c_str(), done, total_, note.c_str());
  if (done == total_) std::fprintf(stderr, "\n");
  std::fflush(stderr);
}

std::vector<ViewSource> list_views(const std::vector<std::string>& inputs, const std::string& frames) {
  std::vector<ViewSource> out;
  for (const std::string& path : inputs) {
    if (!fs::exists(path)) throw io::FileError(path, "does not exist");
    if (fs::is_directory(path)) {
      LoadedInput in = load_input(path, {});
      if (in.kind != InputKind::dataset) throw std::invalid_argument(path + " is a folder but not a dataset wsm reads");
      for (const std::size_t i : parse_frames(frames.empty() ? "::" : frames, in.dataset->size())) out.push_back({path, i});
    } else {
      if (!frames.empty() && inputs.size() == 1) {
        throw std::invalid_argument("--frames is for dataset folders; " + path + " is one view");
      }
      out.push_back({path, std::nullopt});
    }
  }
  if (out.empty()) throw std::invalid_argument("no views to model");
  return out;
}

std::optional<fs::path> viewer_assets_or_warn() {
  const std::optional<fs::path> a = find_viewer_assets();
  if (!a) spdlog::warn("the viewer's assets were not found (set WSM_VIEWER_ASSETS, or build the viewer): no report.html");
  return a;
}

cycle::CycleRecord run_cycle(const CycleRequest& rq, const GlobalOptions& global) {
  // A real-time cycle keeps its freed memory (core/memory_policy.h: 3x faster keypoints), with
  // the heap grown once to what a 640 x 480 cycle uses.
  core::retain_freed_memory(std::size_t{256} << 20);
  if (rq.T_gripper_camera && rq.T_base_gripper.size() != rq.views.size()) {
    throw std::invalid_argument("the arm poses give " + std::to_string(rq.T_base_gripper.size()) + " gripper poses for " +
                                std::to_string(rq.views.size()) + " views: give one per view, in view order");
  }
  cycle::CycleRecord record;
  record.input = rq.input;
  recognize::ObjectDatabase db;
  if (rq.database) {
    db = *rq.database;
  } else if (!rq.db.empty()) {
    db = recognize::load_database(rq.db);
  }
  if (db.objects.empty() && !rq.target.model.empty()) {
    throw std::invalid_argument("--target " + rq.target.model + " needs an object database (--db DIR) that holds it");
  }
  scene::ModelBuilder builder(std::move(db), rq.target, rq.config.model);
  std::optional<scene::WorkspaceModel> truth;
  if (rq.truth) truth = scene::load_sim_ground_truth(*rq.truth);
  bool scene_truth = truth.has_value();
  std::vector<core::Pose> true_poses;
  bool all_posed = true;
  sim::Random rng(rq.seed ^ 0x70a5e5eedULL);
  const Progress progress("modelling", rq.views.size(), global);
  for (std::size_t i = 0; i < rq.views.size(); ++i) {
    ReadView rv = read_view(rq.views[i]);
    if (rv.true_pose) {
      true_poses.push_back(*rv.true_pose);
    } else {
      all_posed = false;
    }
    if (rq.T_gripper_camera) rv.view.T_world_camera = rq.T_base_gripper.at(i) * *rq.T_gripper_camera;
    if (i > 0 && rv.view.T_world_camera && (rq.pose_noise_m > 0 || rq.pose_noise_rad > 0)) {
      rv.view.T_world_camera = perturbed(*rv.view.T_world_camera, rq.pose_noise_m, rq.pose_noise_rad, rng);
    }
    record.images.push_back(rv.view.image);
    scene::ViewReport r = builder.add_view(std::move(rv.view));
    if (!global.quiet && !global.json && ::isatty(2) != 1) {
      std::fprintf(stderr, "%s: %s, %zu detections, %.0f ms\n", r.name.c_str(),
                   r.step.registered ? "registered" : core::to_string(r.step.result.status).data(), r.detections.size(),
                   r.timing.total_ms);
    }
    record.views.push_back(std::move(r));
    progress.step(i + 1, record.views.back().name);
  }
  record.obstacle_points = builder.obstacle_sample();
  record.model = builder.finish(&record.finish);
  if (!record.finish.status.ok()) {
    throw std::runtime_error("no model: " + record.finish.status.detail + " (each view's status is printed above)");
  }
  if (rq.plan) {
    record.robot = std::make_shared<const robot::RobotModel>(rq.robot.empty() ? robot::RobotModel::builtin()
                                                                              : robot::RobotModel::load_urdf(rq.robot));
    render::Renderer renderer;
    record.pick = cycle::plan_target_pick(renderer, record.model, *record.robot, rq.config.pick);
  }
  if (!truth && all_posed && !true_poses.empty()) {
    // A dataset's ground-truth trajectory alone: the registration error against it.
    truth = scene::WorkspaceModel{};
    scene_truth = false;
  }
  if (truth) {
    // Without input poses as the start, the model's world is the first view's camera: the
    // true poses are expressed in it (M0 · G0⁻¹ · G_i).
    std::vector<core::Pose> poses = true_poses;
    if (all_posed && !true_poses.empty() && !rq.config.model.use_camera_poses) {
      const core::Pose align = record.model.views.front().T_world_camera * true_poses.front().inverse();
      for (core::Pose& p : poses) p = align * p;
    }
    record.evaluation = cycle::evaluate(record.model, *truth, all_posed ? poses : std::vector<core::Pose>{},
                                        record.pick ? &*record.pick : nullptr);
    record.evaluation->scene_truth = scene_truth;
  }
  return record;
}

void print_cycle(const cycle::CycleRecord& r, const GlobalOptions& global) {
  if (global.json) {
    std::cout << cycle::summary_json(r);
    return;
  }
  if (global.quiet) return;
  const std::vector<cycle::StageRow> rows = cycle::stage_rows(r.views, r.finish, r.pick ? &*r.pick : nullptr);
  // The stage table, seed 000 Table 1's rows: one column per view, the mean, ms.
  std::vector<const cycle::StageRow*> cols;
  for (const auto& row : rows) {
    if (row.scope != "model") cols.push_back(&row);
  }
  std::printf("%-14s", "stage (ms)");
  for (const auto* c : cols) std::printf(" %9.9s", c->scope.c_str());
  std::printf("\n");
  if (!cols.empty()) {
    for (std::size_t k = 0; k < cols.front()->stages.size(); ++k) {
      std::printf("%-14s", cols.front()->stages[k].first.c_str());
      for (const auto* c : cols) std::printf(" %9.1f", c->stages[k].second);
      std::printf("\n");
    }
  }
  for (const auto& [stage, ms] : rows.back().stages) std::printf("%-14s %9.1f  (once, on the fused model)\n", stage.c_str(), ms);
  std::size_t registered = 0;
  for (const auto& v : r.views) registered += v.step.registered ? 1 : 0;
  std::printf("model: %zu of %zu views registered, %zu planes, %zu objects", registered, r.views.size(),
              r.model.planes.size(), r.model.objects.size());
  if (r.model.obstacles) {
    const octree::StateCounts c = r.model.obstacles->counts();
    std::printf(", octree %zu occupied / %zu unknown / %zu empty leaves", c.occupied, c.unknown, c.empty);
  }
  std::printf("\n");
  for (const auto& p : r.model.planes) {
    std::printf("  plane %-10s normal (%.2f, %.2f, %.2f), seen in %d views, confidence %.2f\n", p.name.c_str(),
                p.plane.normal.x(), p.plane.normal.y(), p.plane.normal.z(), p.provenance.views, p.provenance.confidence);
  }
  for (const auto& o : r.model.objects) {
    std::printf("  object %d %-12s%s views %d-%d (%d), %d matches, confidence %.2f\n", o.id, o.name.c_str(),
                o.target ? " (target)" : "", o.provenance.first_view, o.provenance.last_view, o.provenance.views,
                o.provenance.matches, o.provenance.confidence);
  }
  if (r.pick) {
    if (!r.pick->attempted) {
      std::printf("plan: not attempted: %s\n", r.pick->skipped.c_str());
    } else {
      const plan::PickPlan& p = r.pick->result.plan;
      std::printf("plan: %s%s (%s, grasp %d of %zu)\n", std::string(plan::to_string(p.status)).c_str(),
                  p.detail.empty() ? "" : (": " + p.detail).c_str(), r.pick->robot.c_str(), p.grasp + 1,
                  r.pick->result.access.grasps.size());
    }
  }
  if (r.evaluation) {
    const cycle::Evaluation& e = *r.evaluation;
    std::printf("against the ground truth:\n");
    if (!e.scene_truth) {
      std::printf("  registration (against the input's camera poses): %zu views, median %.1f mm / %.2f°, worst %.1f mm / "
                  "%.2f°\n", e.registered_views, e.registration_median_m * 1000, e.registration_median_deg,
                  e.registration_max_m * 1000, e.registration_max_deg);
      return;
    }
    if (e.table_found) {
      std::printf("  table plane: normal %.2f°, offset %.1f mm\n", e.table_normal_deg, e.table_offset_m * 1000);
    } else {
      std::printf("  table plane: not found\n");
    }
    if (e.target_recognized) {
      std::printf("  target pose: %.1f mm, %.2f°\n", e.target_translation_m * 1000, e.target_rotation_deg);
    } else {
      std::printf("  target: not recognized\n");
    }
    std::printf("  known objects: %d of %d found, %d false\n", e.known_found, e.known_objects, e.false_objects);
    std::printf("  octree: %.1f %% of %zu obstacle surface samples missed (empty), %.1f %% unknown\n",
                100 * e.missed_obstacle_fraction, e.obstacle_samples, 100 * e.unknown_obstacle_fraction);
    std::printf("  registration: %zu views, median %.1f mm / %.2f°, worst %.1f mm / %.2f°\n", e.registered_views,
                e.registration_median_m * 1000, e.registration_median_deg, e.registration_max_m * 1000,
                e.registration_max_deg);
    std::printf("  plan: %s\n", e.plan_success ? "found" : "not found");
  }
}

}  // namespace wsm::cli
