// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The workspace model on disk, and a `wsm sim` folder's ground truth as a workspace model (the
// model a perfect perception pipeline would give, to test the analysis and the planner alone).
//
// On disk (format "wsm-workspace", version 1), all in one folder:
//   DIR/workspace.json   {"format": "wsm-workspace", "version": 1,
//                         "planes": [{name, normal [3], d, and when bounded: hull [[x, y, z]...]
//                                     (world, counter-clockwise seen from the normal side),
//                                     box {T_frame_box (4 rows of 4), half_extents_m [2]},
//                                     area_m2}],
//                         "objects": [{id, name, known, target, T_world_object (4 rows of 4),
//                                      mesh "models/<id>_<name>.ply",
//                                      accessible_directions [{direction [3], quality}],
//                                      optional: grasps [{T_object_gripper, width_m, quality,
//                                      epsilon, volume, force_closure, preshape}] (planned,
//                                      best first), volume {type box|cylinder|sphere,
//                                      T_object_volume, size_m [3], rms_m, points} (an unknown
//                                      cluster's bounding volume), surface {the same keys,
//                                      T_object_surface} (its fitted surface)}],
//                         "locality": {centre [3], radius_m}     (when the model has one),
//                         "obstacles": "obstacles.bt"            (when the model has one)}
//   DIR/models/<id>_<name>.ply   each object's mesh, object frame, metres (textures not kept)
//   DIR/obstacles.bt             the obstacle octree, OctoMap binary (octree/octomap_file.h)

#include <filesystem>

#include "wsm/scene/export.h"
#include "wsm/scene/workspace_model.h"

namespace wsm::scene {

inline constexpr int kWorkspaceVersion = 1;

/// The ground truth of a `wsm sim` folder (sim/scene_writer.h) as a workspace model: every
/// object of scene.json, known and clutter alike, with its `known` and `target` flags, its pose
/// and its mesh read from the folder's PLY (access directions left empty: the defaults); the
/// planes "table", "floor" and "wall" of scene.json, bounded by the rectangles the generator
/// builds (sim::generate_scene): the table top at the scene's table size and height, centred
/// over the origin; the 6 × 6 m floor centred on the origin; the 6 m wide, 3 m high back wall
/// standing on the floor, centred on x = 0. A plane whose size or place the file does not give
/// (no `table` entry, a plane not where the generator puts it, another name) stays unbounded.
/// No obstacle octree and no locality sphere. Throws io::FileError naming the file for a
/// missing or malformed scene.json (missing keys, a pose that is not rigid, repeated ids, a mesh
/// path leaving the folder) or a missing or unreadable mesh file.
[[nodiscard]] WSM_SCENE_EXPORT WorkspaceModel
load_sim_ground_truth(const std::filesystem::path& sim_folder);

/// Writes `model` to the folder `dir` (created) as described above. Every file is written
/// atomically, workspace.json last, so that a reader never sees a workspace.json naming files
/// not yet written. Files of an earlier save that the new model does not name are left alone.
/// Throws std::invalid_argument naming the object or plane for an invalid model (a pose that is
/// not finite and rigid, an empty or inconsistent mesh, a repeated id, a name that is not a
/// plain file name, a non-unit or non-finite plane normal or access direction, a quality
/// outside [0, 1], non-finite bounds, an invalid locality sphere), before writing anything; and
/// io::FileError when a file cannot be written.
WSM_SCENE_EXPORT void save_workspace(const std::filesystem::path& dir, const WorkspaceModel& model);

/// Reads a workspace model. `path` is a folder holding workspace.json (save_workspace), or a
/// `wsm sim` folder (scene.json and no workspace.json), read with load_sim_ground_truth; the
/// path of either JSON file itself is taken as its folder. Throws io::FileError naming the
/// file and the problem for a missing folder, a folder with neither file, malformed JSON,
/// missing keys, another format or a newer version, a pose that is not rigid, repeated ids, or
/// a missing or malformed mesh or octree file.
[[nodiscard]] WSM_SCENE_EXPORT WorkspaceModel load_workspace(const std::filesystem::path& path);

}  // namespace wsm::scene
