// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Private: conversions between wsm's calibration types and OpenCV's, shared by the
// calibrations of module sensing.

#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/io/intrinsics.h"
#include "wsm/sensing/calibration_pattern.h"

namespace wsm::sensing {

[[nodiscard]] cv::Mat camera_matrix(const core::PinholeCamera& camera);
/// The 5 plumb_bob coefficients (missing ones 0). Throws std::invalid_argument for another model
/// or non-finite coefficients.
[[nodiscard]] cv::Mat distortion_of(const io::CameraInfo& camera);
[[nodiscard]] io::CameraInfo camera_info_of(const cv::Mat& K, const cv::Mat& D, int width, int height);

/// Throws std::invalid_argument naming `name` when a detection has ids out of range, repeated,
/// or points that are not finite or (with a width and height > 0) lie outside that image.
void check_detection(const PatternDetection& detection, std::size_t corners, const std::string& name, int width = 0,
                     int height = 0);
[[nodiscard]] std::vector<cv::Point3f> object_points_of(const PatternDetection& detection,
                                                        const std::vector<Eigen::Vector3d>& board);
[[nodiscard]] std::vector<cv::Point2f> image_points_of(const PatternDetection& detection);

struct Reprojection {
  double rms_px = 0;
  double max_px = 0;
};
[[nodiscard]] Reprojection reprojection(const PatternDetection& detection, const std::vector<Eigen::Vector3d>& board,
                                        const cv::Mat& K, const cv::Mat& D, const cv::Mat& rvec, const cv::Mat& tvec);

[[nodiscard]] core::Pose pose_of(const cv::Mat& rvec, const cv::Mat& tvec);
[[nodiscard]] core::Pose pose_of_rt(const cv::Mat& R, const cv::Mat& t);
void to_rvec_tvec(const core::Pose& pose, cv::Mat& rvec, cv::Mat& tvec);
[[nodiscard]] cv::Mat rotation_mat(const core::Pose& pose);
[[nodiscard]] cv::Mat translation_mat(const core::Pose& pose);

/// The mean of poses: translations averaged, rotations by their chordal mean (the rotation
/// nearest the sum of the matrices). Throws std::invalid_argument for none.
[[nodiscard]] core::Pose mean_pose(const std::vector<core::Pose>& poses);

/// "a, b, c" (at most 8 names, then "and N more").
[[nodiscard]] std::string join_names(const std::vector<std::string>& names);

}  // namespace wsm::sensing
