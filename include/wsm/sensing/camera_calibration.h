// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Intrinsic calibration of one camera (pinhole + plumb_bob distortion) from views of a
// calibration board, as seed 002 §IV-B calibrates its time-of-flight camera from intensity
// images (there with the MATLAB toolbox; here Zhang's method as OpenCV's calibrateCamera
// implements it: homographies give a closed-form start, Levenberg-Marquardt minimises the
// reprojection error over intrinsics, distortion and every view's board pose).

#include <string>
#include <vector>

#include "wsm/core/pose.h"
#include "wsm/io/intrinsics.h"
#include "wsm/sensing/calibration_pattern.h"
#include "wsm/sensing/export.h"

namespace wsm::sensing {

/// One view's corners, named (the image file) so that reports and errors can say which.
struct PatternView {
  std::string name;
  PatternDetection detection;
};

/// Which distortion coefficients are estimated.
enum class DistortionModel {
  none,          ///< pinhole only (an undistorted or rectified camera)
  radial2,       ///< k1 k2, no tangential terms
  plumb_bob,     ///< k1 k2 p1 p2 (k3 = 0): the usual choice for 20+ views of a normal lens
  plumb_bob_k3,  ///< k1 k2 p1 p2 k3: wide-angle lenses, with many views spread to the corners
};

struct CameraCalibrationParams {
  DistortionModel distortion = DistortionModel::plumb_bob;
  bool fix_aspect_ratio = false;      ///< fx = fy
  bool fix_principal_point = false;   ///< cx, cy at the image centre
  /// Fewest usable views. Three are the minimum for Zhang's closed form with a free principal
  /// point; fewer than about 10 spread views give poorly determined distortion.
  int min_views = 3;
  /// After a first calibration, views whose rms reprojection error exceeds this multiple of
  /// the median view's (and 1 px) are dropped once and the calibration is run again (a
  /// misdetected or blurred view); 0 disables.
  double outlier_view_factor = 3.0;
};

/// Reprojection residuals of one view.
struct ViewResidual {
  std::string name;
  int points = 0;
  double rms_px = 0;
  double max_px = 0;
  bool used = true;  ///< false: dropped as an outlier (or the pattern was not found)
};

struct CameraCalibration {
  io::CameraInfo info;                       ///< pinhole + distortion ("plumb_bob", 5 numbers)
  double rms_px = 0;                         ///< over all used corners
  std::vector<ViewResidual> views;           ///< one per input view, in input order
  std::vector<core::Pose> T_camera_board;    ///< one per input view; identity when unused
  /// Standard deviations of fx, fy, cx, cy from the estimate's covariance (pixels).
  Eigen::Vector4d intrinsics_stddev_px = Eigen::Vector4d::Zero();
};

/// Calibrates from the views (image size `width` × `height`). Views without a detection are
/// listed as unused. Throws std::invalid_argument when fewer than `min_views` views show the
/// pattern (naming the views where it was not found), for an invalid size or spec.
[[nodiscard]] WSM_SENSING_EXPORT CameraCalibration calibrate_camera(const std::vector<PatternView>& views,
                                                                    const PatternSpec& spec, int width, int height,
                                                                    const CameraCalibrationParams& params = {});

/// The board's pose in the camera frame from one view's corners (cv::solvePnP, iterative),
/// with the camera's distortion; and its rms reprojection error. Throws std::invalid_argument
/// with fewer than 4 points or an invalid camera.
struct BoardPose {
  core::Pose T_camera_board = core::Pose::Identity();
  double rms_px = 0;
};
[[nodiscard]] WSM_SENSING_EXPORT BoardPose estimate_board_pose(const PatternDetection& detection,
                                                               const PatternSpec& spec, const io::CameraInfo& camera);

/// Undistorted, normalised-then-reprojected pixels: where each pixel would be in the pinhole
/// camera `camera.camera` without the lens distortion (cv::undistortPoints with P = K).
[[nodiscard]] WSM_SENSING_EXPORT std::vector<Eigen::Vector2d> undistort_pixels(const std::vector<Eigen::Vector2d>& pixels,
                                                                               const io::CameraInfo& camera);

}  // namespace wsm::sensing
