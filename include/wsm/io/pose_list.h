// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Named pose lists: one pose per line with a name (an image file), as arm poses for hand-eye
// calibration come from a robot's kinematics log.

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "wsm/core/pose.h"
#include "wsm/io/export.h"

namespace wsm::io {

struct NamedPose {
  std::string name;
  core::Pose pose = core::Pose::Identity();
};

/// Parses lines `NAME x y z qx qy qz qw` (metres, a unit quaternion, the ROS / TUM order) or
/// `NAME` followed by the 16 numbers of a 4×4 matrix, row-major (last row 0 0 0 1). Blank
/// lines and lines starting with '#' are skipped. Quaternions are normalised when they are
/// within 1e-3 of unit length. Throws FileError naming `source` and the line for a wrong
/// count of numbers, a non-finite number, a quaternion far from unit length, a matrix that is
/// not a rigid transform, or a repeated name.
[[nodiscard]] WSM_IO_EXPORT std::vector<NamedPose> parse_pose_list(std::string_view content, const std::string& source);

/// Reads a pose list file (see parse_pose_list).
[[nodiscard]] WSM_IO_EXPORT std::vector<NamedPose> read_pose_list(const std::filesystem::path& path);

/// The text of a pose list in the `NAME x y z qx qy qz qw` form, 9 decimals.
[[nodiscard]] WSM_IO_EXPORT std::string encode_pose_list(const std::vector<NamedPose>& poses);

}  // namespace wsm::io
