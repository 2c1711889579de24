// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A calibrated rigid transform between two frames, as a file (hand-eye: gripper -> camera;
// depth-to-colour: colour camera -> depth camera), with the calibration's residuals.

#include <filesystem>
#include <string>

#include "wsm/core/pose.h"
#include "wsm/sensing/export.h"

namespace wsm::sensing {

struct TransformRecord {
  std::string parent_frame;  ///< e.g. "gripper"
  std::string child_frame;   ///< e.g. "camera"
  core::Pose T_parent_child = core::Pose::Identity();
  std::string method;        ///< how it was calibrated, e.g. "hand-eye park + refinement"
  double rms_error = 0;      ///< the calibration's main residual (see `rms_error_unit`)
  std::string rms_error_unit;
};

/// Writes OpenCV FileStorage YAML: parent_frame, child_frame, T (4×4), translation_m,
/// quaternion_xyzw (for people and ROS static transforms), method and the residual; atomically.
WSM_SENSING_EXPORT void write_transform(const std::filesystem::path& path, const TransformRecord& record);

/// Reads a file of write_transform (T is authoritative). Throws io::FileError naming the file
/// when it is not such a file or T is not a rigid transform.
[[nodiscard]] WSM_SENSING_EXPORT TransformRecord read_transform(const std::filesystem::path& path);

}  // namespace wsm::sensing
