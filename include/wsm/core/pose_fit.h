// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Rigid pose from point pairs: Horn's closed-form quaternion method (Horn 1987, cited as the
// "quaternion-based method" of seed 000 §3.2), and the covariance of a fitted pose.

#include <Eigen/Core>
#include <optional>
#include <span>

#include "wsm/core/pose.h"
#include "wsm/core/export.h"

namespace wsm::core {

/// The rigid transform T minimizing Σ |T·model_i − scene_i|² (Horn: the rotation is the
/// eigenvector of the largest eigenvalue of the 4 × 4 matrix N built from the cross-covariance).
/// Empty when fewer than 3 pairs, sizes differ, a point is not finite, or the model points are
/// collinear (the rotation about their line is then undetermined).
[[nodiscard]] WSM_CORE_EXPORT std::optional<core::Pose> horn_pose(std::span<const Eigen::Vector3d> model,
                                                                       std::span<const Eigen::Vector3d> scene);

/// 6 × 6 covariance of a pose fitted to point pairs (rotation in rad about the scene axes through
/// the pairs' centroid c, then translation of c in m): σ² (Σ JᵢᵀJᵢ)⁻¹ with
/// Jᵢ = [−[T·mᵢ − c]ₓ, I] and σ² the residual variance per coordinate. Infinite diagonal when
/// the pairs do not constrain the pose.
[[nodiscard]] WSM_CORE_EXPORT Eigen::Matrix<double, 6, 6> pose_covariance(
    const core::Pose& T_scene_model, std::span<const Eigen::Vector3d> model, std::span<const Eigen::Vector3d> scene);

}  // namespace wsm::core
