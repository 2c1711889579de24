// SPDX-License-Identifier: BSD-3-Clause
#pragma once

#include <Eigen/Geometry>

#include "wsm/core/export.h"

namespace wsm::core {

/// Rigid poses are `Eigen::Isometry3d`, named by the rule `T_a_b`: the pose of frame b in
/// frame a, which maps coordinates in b to coordinates in a (p_a = T_a_b * p_b). So
/// `T_a_c = T_a_b * T_b_c` reads left to right, and `T_world_camera` maps camera to world.
/// Units are metres and radians.
using Pose = Eigen::Isometry3d;

/// A pose from a translation and a quaternion (normalised here; w, x, y, z order in Eigen).
[[nodiscard]] WSM_CORE_EXPORT Pose make_pose(const Eigen::Vector3d& translation,
                                             const Eigen::Quaterniond& rotation);

/// A pose from a row-major 3×3 rotation and a translation, re-orthonormalised (nearest
/// rotation by SVD) so that data with a few digits of precision still gives a rigid motion.
/// Throws std::invalid_argument when the matrix is far from a rotation (|det - 1| > 0.1 or
/// not finite).
[[nodiscard]] WSM_CORE_EXPORT Pose make_pose(const Eigen::Matrix3d& rotation,
                                             const Eigen::Vector3d& translation);

/// Angle of the relative rotation between two poses, radians in [0, π].
[[nodiscard]] WSM_CORE_EXPORT double rotation_error_rad(const Pose& a, const Pose& b);

/// Distance between the translations of two poses, metres.
[[nodiscard]] WSM_CORE_EXPORT double translation_error_m(const Pose& a, const Pose& b);

/// True when the linear part is a rotation within `tolerance` (orthonormal, det = +1) and all
/// entries are finite.
[[nodiscard]] WSM_CORE_EXPORT bool is_rigid(const Pose& pose, double tolerance = 1e-6);

/// A camera at `eye` looking at `target` with world +z up (OpenCV axes: x right, y down); looking
/// straight down or up, camera x is world +x.
[[nodiscard]] WSM_CORE_EXPORT Pose look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target);

}  // namespace wsm::core
