// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The configuration of a whole cycle in one file: every stage's parameters, with the stage
// modules' defaults. JSON, keyed like the parameter structs ("model.octree.finest_leaf_m");
// `wsm config --print-defaults` prints the defaults in that form, and a file need only give
// the keys it changes.

#include <filesystem>
#include <string>
#include <string_view>

#include "wsm/cycle/export.h"
#include "wsm/plan/pick_task.h"
#include "wsm/scene/pipeline.h"

namespace wsm::cycle {

struct CycleConfig {
  scene::PipelineParams model{};  ///< modelling: keypoints ... octree, registration
  plan::PickTaskParams pick{};    ///< accessibility analysis, pick plan, arm checks
};

/// The configuration as JSON text (2-space indent), every key present.
[[nodiscard]] WSM_CYCLE_EXPORT std::string config_to_json(const CycleConfig& config);

/// Reads a configuration from JSON text: keys not given keep their defaults. Throws
/// std::invalid_argument naming `origin` and the key's full path for malformed JSON, an unknown
/// key, a value of the wrong type, or a value the stage rejects.
[[nodiscard]] WSM_CYCLE_EXPORT CycleConfig parse_config(std::string_view text, std::string_view origin = "config");

/// parse_config on the file's text. Throws io::FileError for a missing or unreadable file.
[[nodiscard]] WSM_CYCLE_EXPORT CycleConfig load_config(const std::filesystem::path& path);

}  // namespace wsm::cycle
