// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Pose refinement and verification against a scene's depth, shared by the SIFT recognizer and
// the CAD matcher (seed 002 §IV-A: ICP with outlier rejection; depth verification of a placed
// model). Private to recognize.

#include <Eigen/Core>
#include <vector>

#include "model_samples.h"
#include "wsm/core/cloud.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"

namespace wsm::recognize {

/// Scene points (scene frame) within the model's bounding sphere at T grown by `margin`,
/// subsampled evenly to at most `max_points`.
[[nodiscard]] std::vector<Eigen::Vector3f> points_near(const core::Cloud& cloud, const ModelSamples& ms,
                                                       const core::Pose& T, double margin, int max_points);

struct IcpParams {
  int iterations = 10;
  double max_distance_m = 0.02;  ///< pairs farther are never used
};

struct IcpResult {
  core::Pose T = core::Pose::Identity();
  double rmse = 0;
  int points = 0, iterations = 0;
  bool converged = false;
  std::vector<Eigen::Vector3d> model, scene;  // final pairs, for the covariance
};

/// Point-to-point ICP of the scene points near the model onto the model's surface samples
/// facing `sensor` (scene frame); pairs beyond twice the mean distance are dropped and the pose
/// re-estimated (seed 002 §IV-A). T: T_scene_object to start from.
[[nodiscard]] IcpResult icp(const std::vector<Eigen::Vector3f>& scene, const ModelSamples& ms, core::Pose T,
                            const Eigen::Vector3d& sensor, const IcpParams& p);

// Depth verification: the model's surface samples facing the camera, projected into the
// organized cloud. Where the scene is measured behind the model surface, the model cannot be
// there (free space seen through it); in front, something occludes it (neutral).
struct DepthCheck {
  int consistent = 0, violated = 0;
  [[nodiscard]] double fraction() const {
    return consistent + violated > 0 ? static_cast<double>(consistent) / (consistent + violated) : 0;
  }
};

/// Projects the model's samples facing the camera at T_scene_object into the organized
/// `cloud` (taken by `cam` at cloud.T_cloud_sensor) and counts where the measured depth agrees
/// within base_tol + noise_per_m2 · z² or lies behind the model surface.
[[nodiscard]] DepthCheck check_depth(const core::Cloud& cloud, const core::PinholeCamera& cam, const ModelSamples& ms,
                                     const core::Pose& T_scene_object, double base_tol, double noise_per_m2);

}  // namespace wsm::recognize
