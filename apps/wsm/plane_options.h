// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// The plane-extraction options shared by `wsm planes` and `wsm segment`, and the run of it.

#include <CLI/CLI.hpp>
#include <string>

#include "load_input.h"
#include "wsm/core/stage_timer.h"
#include "wsm/planes/extract_planes.h"

namespace wsm::cli {

struct PlaneOptions {
  std::string input;
  RgbdOptions rgbd;
  bool world = false;  ///< express the cloud in the world frame (inputs with a camera pose)
  planes::PlaneExtractionParams params{};
  void add_to(CLI::App& cmd);
};

/// The loaded cloud, in the frame asked for, and its planes.
struct PlaneRun {
  LoadedInput input;
  core::Cloud cloud;
  bool in_world = false;
  planes::PlaneExtraction extraction;
};

/// Loads the input (stage "load"), computes kd-tree normals for unorganized clouds ("normals";
/// organized clouds get triangle-fan normals for their samples inside extraction), and extracts
/// the planes ("planes"). Throws std::invalid_argument for --world without a camera pose, or a
/// mesh input.
[[nodiscard]] PlaneRun run_planes(const PlaneOptions& options, core::StageTimer& timer);

}  // namespace wsm::cli
