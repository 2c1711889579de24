// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What a cycle writes (`wsm demo --out DIR`, `wsm model ... --out DIR`), all in one folder:
//   DIR/workspace.json, models/, obstacles.bt   the model (scene::save_workspace)
//   DIR/scene.glb      glTF 2.0: planes as bounded polygons, object meshes at their poses,
//                      octree leaves as instanced boxes per state and size, the leftover
//                      obstacle points, the best grasps as gripper outlines, the planned path
//                      of the gripper; every node tagged with extras.layer for the viewer
//   DIR/plan.json      the pick plan: status, grasp, segments of joint waypoints, TCP path
//   DIR/timings.csv    the stage table, long form: scope,stage,ms
//   DIR/summary.json   what `--json` prints (stages_ms, objects, planes, octree, plan,
//                      evaluation, views with their detections)
//   DIR/views/*.png    the camera images, when the views have them
//   DIR/report.html, DIR/viewer/   the browser viewer, copied from its assets folder
// The folder is built beside DIR and moved into place at the end, so a failure leaves no
// partial output and a reader never sees half a folder.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wsm/core/image.h"
#include "wsm/cycle/cycle.h"
#include "wsm/cycle/export.h"
#include "wsm/io/gltf.h"

namespace wsm::cycle {

/// Everything one cycle produced.
struct CycleRecord {
  std::string input;                       ///< what was modelled (a path, "sim seed 1")
  scene::WorkspaceModel model;
  std::vector<scene::ViewReport> views;
  scene::FinishReport finish;
  std::vector<Eigen::Vector3f> obstacle_points;  ///< world, a subsample (ModelBuilder::obstacle_sample)
  std::optional<PickOutcome> pick;
  std::shared_ptr<const robot::RobotModel> robot;  ///< the pick's robot, for the TCP path
  std::optional<Evaluation> evaluation;
  std::vector<core::ImageU8> images;             ///< per view (may be empty ones), for views/*.png
};

/// summary.json's text: {"input", "stages_ms" (the mean view row and the model row),
/// "views" [{name, registered, status, keypoints, detections [{model, score, matches,
/// bbox_px}], timing_ms, image}], "planes", "objects" (with provenance), "octree" {occupied,
/// empty, unknown, views, locality}, "plan", "evaluation" (when there is one)}.
[[nodiscard]] WSM_CYCLE_EXPORT std::string summary_json(const CycleRecord& record);

/// timings.csv's text for the rows of stage_rows.
[[nodiscard]] WSM_CYCLE_EXPORT std::string timings_csv(const std::vector<StageRow>& rows);

/// plan.json's text: {"attempted", "success", "status", "detail", "robot", "base", "target",
/// "grasp", "segments" [{name, kind, holding, waypoints}], "tcp_path" [[x, y, z]...]}.
[[nodiscard]] WSM_CYCLE_EXPORT std::string plan_json(const CycleRecord& record);

/// The glTF scene of the record (see the top of this file).
[[nodiscard]] WSM_CYCLE_EXPORT io::GltfScene scene_gltf(const CycleRecord& record);

/// Writes the whole folder (see the top of this file). `viewer_assets`: the viewer's assets
/// folder (report.html and viewer/), copied in; without it no report.html is written and the
/// rest is. An existing DIR is replaced. Throws io::FileError naming the path that failed, and
/// std::invalid_argument for a model save_workspace rejects; DIR is then as it was.
WSM_CYCLE_EXPORT void write_outputs(const std::filesystem::path& dir, const CycleRecord& record,
                                    const std::optional<std::filesystem::path>& viewer_assets);

}  // namespace wsm::cycle
