// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The whole cycle of seed 000 on top of the modelling pipeline (scene::ModelBuilder): on the
// fused WorkspaceModel, the accessibility analysis of the target and the arm's pick plan
// (plan::run_pick_task); the stage table of seed 000 Table 1; and the evaluation of a model
// against a simulator's ground truth.

#include <optional>
#include <string>
#include <vector>

#include "wsm/cycle/export.h"
#include "wsm/plan/pick_task.h"
#include "wsm/robot/robot_model.h"
#include "wsm/scene/pipeline.h"

namespace wsm::cycle {

/// The pick on the fused model.
struct PickOutcome {
  bool attempted = false;
  std::string skipped;  ///< why not, when not attempted ("no target in the model")
  std::size_t target = 0;  ///< index into the model's objects
  core::Pose T_world_base = core::Pose::Identity();
  std::string robot;
  plan::PickTaskResult result;
  [[nodiscard]] bool success() const { return attempted && result.plan.status == plan::PickStatus::ok; }
};

/// Plans the pick of the model's target (the object flagged `target`) with `robot` standing
/// beside the table (plan::base_beside_table) unless `T_world_base` is given, from its
/// reference configuration unless `start` is given. Not attempted, with the reason, when the
/// model has no target.
[[nodiscard]] WSM_CYCLE_EXPORT PickOutcome plan_target_pick(render::Renderer& renderer, const scene::WorkspaceModel& model,
                                                            const robot::RobotModel& robot,
                                                            const plan::PickTaskParams& params,
                                                            const std::optional<core::Pose>& T_world_base = std::nullopt,
                                                            const std::optional<Eigen::VectorXd>& start = std::nullopt);

/// One row of the stage table: a scope ("view_00", ..., "mean", "model") and its stages, ms.
struct StageRow {
  std::string scope;
  std::vector<std::pair<std::string, double>> stages;
};

/// The per-view rows (keypoints, planes, recognition, masking, octree, registration,
/// view_total), their mean, and the "model" row (octree_build, access, plan, total: the sum of
/// every view's total and the model's stages).
[[nodiscard]] WSM_CYCLE_EXPORT std::vector<StageRow> stage_rows(const std::vector<scene::ViewReport>& views,
                                                                const scene::FinishReport& finish,
                                                                const PickOutcome* pick);

/// A model against a simulator's ground truth (scene::load_sim_ground_truth and the views'
/// true camera poses, in the same world).
struct Evaluation {
  /// False when only camera poses were known (a dataset's ground-truth trajectory): then
  /// only the registration fields mean anything.
  bool scene_truth = true;
  // The table (seed 001 §III): the model plane named "table" against the true one.
  bool table_found = false;
  double table_normal_deg = 0, table_offset_m = 0;
  // The target: recognized (an object of its model within 5 cm), and its pose error.
  bool target_recognized = false;
  double target_translation_m = 0, target_rotation_deg = 0;
  // Every known object: found (same model within 5 cm), and the model's recognized objects
  // nowhere near a true one of their model (false positives; the unknown clusters' bounding
  // volumes claim no model and are not counted).
  int known_objects = 0, known_found = 0, false_objects = 0;
  // The octree (seed 000 §3.3): of sample points on the true unknown obstacles' surfaces inside
  // the locality sphere, the share in cells the octree calls empty (a collision the planner
  // would not see); unknown counts as not missed (the planner avoids it by default).
  std::size_t obstacle_samples = 0;
  double missed_obstacle_fraction = 0;
  double unknown_obstacle_fraction = 0;  ///< of those samples, in unknown cells
  // Registration (seed 000 §3.4): each registered view's pose against the true camera pose.
  std::size_t registered_views = 0;
  double registration_median_m = 0, registration_max_m = 0;
  double registration_median_deg = 0, registration_max_deg = 0;
  bool plan_success = false;
};

[[nodiscard]] WSM_CYCLE_EXPORT Evaluation evaluate(const scene::WorkspaceModel& model,
                                                   const scene::WorkspaceModel& truth,
                                                   const std::vector<core::Pose>& true_camera_poses,
                                                   const PickOutcome* pick);

}  // namespace wsm::cycle
