// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// `wsm info` on calibration files: camera intrinsics, stereo rigs and calibrated transforms.

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace wsm::cli {

/// The description of a calibration file (by extension .yaml .yml .json .txt .xml and content),
/// or nullopt when `path` is not such a file. Throws io::FileError when it looks like one but is
/// malformed.
[[nodiscard]] std::optional<nlohmann::json> describe_calibration(const std::string& path);

/// Prints a description of describe_calibration.
void print_calibration(const nlohmann::json& j);

}  // namespace wsm::cli
