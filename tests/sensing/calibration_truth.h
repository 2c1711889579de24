// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Test support: calibration measurements made analytically from known cameras and poses —
// board corners projected with OpenCV's camera model (the model the calibrations estimate)
// plus Gaussian pixel noise — so that the calibrations can be checked against exact truth.

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <opencv2/calib3d.hpp>
#include <random>
#include <vector>

#include "wsm/core/pose.h"
#include "wsm/io/intrinsics.h"
#include "wsm/sensing/calibration_pattern.h"

namespace wsm::test {

inline io::CameraInfo webcam_truth() {
  io::CameraInfo info;
  info.camera.fx = 535.5;
  info.camera.fy = 525.0;
  info.camera.cx = 322.3;
  info.camera.cy = 237.9;
  info.camera.width = 640;
  info.camera.height = 480;
  info.distortion_model = "plumb_bob";
  info.distortion = {-0.12, 0.08, 0.0008, -0.0005, 0.0};
  return info;
}

inline core::Pose pose_from(const Eigen::Vector3d& axis_angle, const Eigen::Vector3d& t) {
  core::Pose p = core::Pose::Identity();
  if (axis_angle.norm() > 0) p.linear() = Eigen::AngleAxisd(axis_angle.norm(), axis_angle.normalized()).toRotationMatrix();
  p.translation() = t;
  return p;
}

/// The board's corners seen by `camera` with the board at T_camera_board, with pixel noise of
/// `sigma_px`; found = false when a corner falls outside the image or behind the camera.
inline sensing::PatternDetection project_board(const sensing::PatternSpec& spec, const io::CameraInfo& camera,
                                               const core::Pose& T_camera_board, double sigma_px, std::mt19937_64& rng) {
  sensing::PatternDetection det;
  const auto board = spec.object_points();
  std::vector<cv::Point3d> object;
  for (const auto& p : board) {
    const Eigen::Vector3d q = T_camera_board * p;
    if (q.z() <= 0.05) return det;
    object.emplace_back(q.x(), q.y(), q.z());
  }
  cv::Mat K = cv::Mat::eye(3, 3, CV_64F);
  K.at<double>(0, 0) = camera.camera.fx;
  K.at<double>(1, 1) = camera.camera.fy;
  K.at<double>(0, 2) = camera.camera.cx;
  K.at<double>(1, 2) = camera.camera.cy;
  cv::Mat D(static_cast<int>(camera.distortion.size()), 1, CV_64F);
  for (std::size_t k = 0; k < camera.distortion.size(); ++k) D.at<double>(static_cast<int>(k)) = camera.distortion[k];
  std::vector<cv::Point2d> pixels;
  cv::projectPoints(object, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, pixels);
  std::normal_distribution<double> noise(0.0, sigma_px);
  for (std::size_t k = 0; k < pixels.size(); ++k) {
    const Eigen::Vector2d px(pixels[k].x + noise(rng), pixels[k].y + noise(rng));
    if (px.x() < 2 || px.y() < 2 || px.x() > camera.camera.width - 3 || px.y() > camera.camera.height - 3) {
      return sensing::PatternDetection{};
    }
    det.image_points.push_back(px);
    det.ids.push_back(static_cast<int>(k));
  }
  det.found = true;
  return det;
}

/// Board poses in front of a camera, spread over the image (corners included, as a careful
/// calibration covers it) at 0.5 ... 0.9 m, tilted up to ±45° about varied axes; every corner
/// lies inside the webcam_truth() image. Seeded.
inline std::vector<core::Pose> board_poses(const sensing::PatternSpec& spec, int count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::Vector3d centre((spec.cols - 1) * spec.square_m / 2, (spec.rows - 1) * spec.square_m / 2, 0);
  const io::CameraInfo camera = webcam_truth();
  std::vector<core::Pose> poses;
  while (static_cast<int>(poses.size()) < count) {
    const Eigen::Vector3d tilt(0.8 * unit(rng), 0.8 * unit(rng), 0.5 * unit(rng));
    const double z = 0.7 + 0.2 * unit(rng);
    const Eigen::Vector3d where(0.3 * z * unit(rng), 0.22 * z * unit(rng), z);
    core::Pose T = pose_from(tilt, Eigen::Vector3d::Zero());
    T.translation() = where - T.linear() * centre;
    std::mt19937_64 quiet(0);
    if (project_board(spec, camera, T, 0.0, quiet).found) poses.push_back(T);
  }
  return poses;
}

}  // namespace wsm::test
