// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Loads what a command line names: a cloud file, a mesh, an RGB-D pair or a dataset folder.

#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "wsm/core/cloud.h"
#include "wsm/core/mesh.h"
#include "wsm/io/dataset.h"

namespace wsm::cli {

/// The options that name an RGB-D pair instead of a file.
struct RgbdOptions {
  std::string depth;
  std::string color;
  std::string intrinsics;
  double depth_scale = 0.001;
  double scale = 1.0;  ///< multiplies positions (0.001 for models in millimetres)
  void add_to(CLI::App& cmd);
  [[nodiscard]] bool given() const { return !depth.empty(); }
};

enum class InputKind { cloud, mesh, rgbd, dataset };

struct LoadedInput {
  InputKind kind = InputKind::cloud;
  std::string format;  ///< "pcd", "ply", "obj", "rgbd", "7scenes", ...
  core::Cloud cloud;   ///< cloud, rgbd, or the first frame of a dataset as a cloud
  core::Mesh mesh;     ///< mesh inputs
  std::unique_ptr<io::DatasetReader> dataset;
  io::Frame first_frame;  ///< datasets: frame 0 (its cloud is in `cloud` when it has depth)
};

/// Loads `path` (or the RGB-D pair when `rgbd.given()`). Throws io::FileError or
/// std::invalid_argument with a message for the user.
[[nodiscard]] LoadedInput load_input(const std::string& path, const RgbdOptions& rgbd);

/// As load_input, with frame `frame` of a dataset folder in `first_frame` and `cloud` (frames
/// without depth, such as stereo views, leave `cloud` empty). Throws std::invalid_argument for a
/// frame past the end, naming `option` (the command's option that chose the frame).
[[nodiscard]] LoadedInput load_input_frame(const std::string& path, const RgbdOptions& rgbd, std::size_t frame,
                                           const std::string& option = "--frame");

/// A rectified stereo pair named on the command line, with the left camera and the baseline
/// when intrinsics are given.
struct StereoPairInput {
  core::ImageU8 left, right;
  std::optional<core::PinholeCamera> camera;  ///< of the left image
  double baseline_m = 0;
};

/// Reads LEFT and RIGHT; `intrinsics` (may be empty) needs `baseline_m` > 0 and vice versa.
/// Throws io::FileError for unreadable files and std::invalid_argument for mismatches.
[[nodiscard]] StereoPairInput read_stereo_pair(const std::string& left, const std::string& right,
                                               const std::string& intrinsics, double baseline_m);

/// Frame indices of "A:B:STEP" (B exclusive; empty parts: start, end, 1; "A" alone: frame A) over
/// `size` frames. Throws std::invalid_argument naming --frames for a malformed or empty selection.
[[nodiscard]] std::vector<std::size_t> parse_frames(const std::string& spec, std::size_t size);

/// A cloud file as a camera's view: its points in the sensor frame (PCD VIEWPOINT) with the
/// intrinsics fitted to them, T_world_camera the VIEWPOINT (the cloud's own frame stays the
/// world). Some files carry a VIEWPOINT that is not the sensor's (PCL's test scenes: a half
/// turn about x, which puts every point behind the camera); then the cloud's own frame is the
/// camera's when a pinhole fits there (warned). Throws std::invalid_argument naming `path` when
/// no pinhole fits either way (not an organized camera-frame cloud).
struct CameraCloud {
  core::Cloud cloud;  ///< camera frame, T_cloud_sensor identity
  core::PinholeCamera camera;
  core::Pose T_world_camera = core::Pose::Identity();
};
[[nodiscard]] CameraCloud camera_frame_cloud(core::Cloud cloud, const std::string& path);

/// An organized cloud from a dataset frame (its cloud, or its depth + colour + camera).
[[nodiscard]] core::Cloud frame_to_cloud(const io::Frame& frame);

}  // namespace wsm::cli
