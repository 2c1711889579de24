// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// What `wsm demo` and `wsm model` share: reading views from the command line's inputs, running
// the cycle over them (library: scene::ModelBuilder, cycle::plan_target_pick), printing the
// stage table and writing the outputs.

#include <optional>
#include <string>
#include <vector>

#include "commands.h"
#include "wsm/cycle/config.h"
#include "wsm/cycle/outputs.h"
#include "wsm/io/dataset.h"

namespace wsm::cli {

/// A progress bar on stderr, drawn only when stderr is a terminal (never with --quiet / --json).
class Progress {
 public:
  Progress(std::string what, std::size_t total, const GlobalOptions& global);
  void step(std::size_t done, const std::string& note) const;

 private:
  std::string what_;
  std::size_t total_;
  bool on_;
};

/// One view to read: a frame of a dataset folder, or a file (cloud, mesh) standing alone.
struct ViewSource {
  std::string path;
  std::optional<std::size_t> frame;  ///< dataset frames
};

/// The views the inputs name, in order: every frame of `frames` for each dataset folder, each
/// cloud file once. Throws std::invalid_argument for inputs that are not views.
[[nodiscard]] std::vector<ViewSource> list_views(const std::vector<std::string>& inputs, const std::string& frames);

struct CycleRequest {
  std::vector<ViewSource> views;
  std::string input;                  ///< for the record
  std::string db;                     ///< object database folder (may be empty)
  std::optional<recognize::ObjectDatabase> database;  ///< or the database itself
  scene::TargetChoice target;
  cycle::CycleConfig config;
  std::string robot;                  ///< URDF; empty: the built-in arm
  bool plan = true;
  /// Seeded noise on each view's input pose but the first (the arm's kinematic error, for
  /// the demo): standard deviations, metres and radians.
  double pose_noise_m = 0, pose_noise_rad = 0;
  std::uint64_t seed = 1;
  std::optional<std::string> truth;   ///< a `wsm sim` folder: evaluate against its ground truth
  /// An eye-in-hand camera: each view's camera pose is the arm's gripper pose (one per view, in
  /// view order, robot base = world) times the hand-eye calibration T_gripper_camera.
  std::vector<core::Pose> T_base_gripper;
  std::optional<core::Pose> T_gripper_camera;
};

/// Runs the cycle; prints progress on stderr when it is a terminal (not with --quiet / --json).
[[nodiscard]] cycle::CycleRecord run_cycle(const CycleRequest& request, const GlobalOptions& global);

/// Prints the stage table and the summary (text mode), or the summary JSON (--json).
void print_cycle(const cycle::CycleRecord& record, const GlobalOptions& global);

/// The viewer's assets folder, when one is found (see viewer_assets.h); warns once when not.
[[nodiscard]] std::optional<std::filesystem::path> viewer_assets_or_warn();

}  // namespace wsm::cli
