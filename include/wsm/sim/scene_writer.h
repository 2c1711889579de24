// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <filesystem>
#include <vector>

#include "wsm/sim/export.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/sensors.h"

namespace wsm::sim {

/// Writes a simulated scene and its views (every file atomically):
/// - `scene.json`: seed, sensor, textureless (Scene::textureless; absent, i.e. false, in files
///   of older versions); `objects` (id, model, known, target, label, T_world_object as a 4×4
///   row-major array, mesh, texture when the model has one); `planes` (name, normal, d with
///   n·x + d = 0); `views` (folder, intrinsics, T_world_camera, baseline for stereo);
/// - `view_XX/`: `color.png`, and `depth.png` (uint16 millimetres, 0 = missing) or
///   `left.png` + `right.png` + `stereo.json`; `labels.png` (uint16 instance labels);
///   `intrinsics.json`; `pose.txt` (4×4 T_world_camera);
/// - `models/`: each object's mesh as `<model>.ply` (metres, with UVs and its texture
///   `<model>.png`, or with vertex colours and no texture for a textureless model), so the
///   models read back with their appearance.
/// The same inputs give byte-identical files. Throws io::FileError when a file cannot be
/// written.
WSM_SIM_EXPORT void write_sim_output(const std::filesystem::path& dir, const Scene& scene,
                                     const std::vector<SensorFrame>& views, const SensorParams& sensor);

[[nodiscard]] WSM_SIM_EXPORT const char* to_string(SensorKind kind);

}  // namespace wsm::sim
