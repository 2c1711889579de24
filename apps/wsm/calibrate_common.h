// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Shared parts of the `wsm calibrate` subcommands: the pattern options, the image lists and
// finding the board in each image.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "wsm/core/pose.h"
#include "wsm/io/intrinsics.h"
#include "wsm/sensing/camera_calibration.h"

namespace wsm::cli {

struct PatternOptions {
  std::string size = "9x6";
  double square_m = 0;
  bool charuco = false;
  double marker_m = 0;
  int dictionary = 0;
};

/// Adds --pattern, --square, --charuco, --marker, --dictionary to a subcommand.
void add_pattern_options(CLI::App& cmd, PatternOptions& opt);
[[nodiscard]] sensing::PatternSpec pattern_spec(const PatternOptions& opt);
[[nodiscard]] nlohmann::json pattern_json(const sensing::PatternSpec& spec);

/// The image files of the arguments: files as given, folders expanded to their image files
/// whose names start with `prefix` (empty: all), sorted by name. Throws std::invalid_argument
/// when a file does not exist or nothing is left.
[[nodiscard]] std::vector<std::string> image_list(const std::vector<std::string>& args, const std::string& prefix,
                                                  const std::string& what);

/// Reads each image and finds the board in it (on up to 2 threads, in input order). All
/// images must have the same size, returned in `width` / `height`.
[[nodiscard]] std::vector<sensing::PatternView> detect_views(const std::vector<std::string>& files,
                                                             const sensing::PatternSpec& spec, int& width, int& height);

/// {"fx","fy","cx","cy","width","height","distortion_model","distortion"}, and its text line.
[[nodiscard]] nlohmann::json camera_json(const io::CameraInfo& info);
void print_camera(const char* label, const nlohmann::json& camera);

/// {"matrix" (16 row-major), "translation_m", "quaternion_xyzw", "rotation_deg"}, and its text line.
[[nodiscard]] nlohmann::json transform_json(const core::Pose& T);
void print_transform(const char* label, const nlohmann::json& transform);

/// File name without folders (how views are named in reports).
[[nodiscard]] std::string base_name(const std::string& path);

/// Per-view residuals as JSON and as text lines.
[[nodiscard]] nlohmann::json views_json(const std::vector<sensing::ViewResidual>& views,
                                        const std::vector<sensing::PatternView>& detections);
void print_views(const nlohmann::json& views);

}  // namespace wsm::cli
