// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Calibration of a stereo rig from image pairs of a calibration board, its rectification
// (Bouguet's method, as OpenCV's stereoRectify implements it), and the rectification of raw
// pairs for the dense stereo front-end (stereo.h), which needs rectified pairs.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "wsm/core/image.h"
#include "wsm/core/pose.h"
#include "wsm/io/intrinsics.h"
#include "wsm/sensing/camera_calibration.h"
#include "wsm/sensing/export.h"

namespace wsm::sensing {

/// A calibrated stereo rig: the raw cameras, their relative pose and the rectification.
struct StereoRig {
  io::CameraInfo left, right;                       ///< raw cameras with distortion
  core::Pose T_left_right = core::Pose::Identity();  ///< the right camera in the left camera's frame
  /// Rotations from each raw camera frame to its rectified frame (OpenCV's R1, R2):
  /// p_rectified = R · p_raw. The rectified frames are parallel; the right one sits
  /// `baseline_m` along the left one's +x.
  Eigen::Matrix3d R_rect_left = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R_rect_right = Eigen::Matrix3d::Identity();
  /// The pinhole camera both rectified images share (OpenCV's P1; P2 adds −fx·baseline).
  core::PinholeCamera rectified;
  double baseline_m = 0;

  /// The rectified left camera in the raw left camera's frame (a rotation): a cloud from a
  /// rectified pair is in the rectified frame; T_left_rectified maps it to the raw camera.
  [[nodiscard]] core::Pose T_left_rectified() const;
};

struct StereoCalibrationParams {
  CameraCalibrationParams camera{};  ///< for each camera's own calibration and the joint one
  /// Refine both cameras' intrinsics jointly with the relative pose (after calibrating each
  /// alone); false keeps each camera's own calibration fixed.
  bool refine_intrinsics = true;
  /// Rectification: 0 crops the rectified images to valid pixels only, 1 keeps every source
  /// pixel (black borders); between scales in between (stereoRectify's alpha).
  double alpha = 0.0;
  int min_pairs = 3;
};

/// One pair of views of the board, named (e.g. the left image's file).
struct StereoPatternView {
  std::string name;
  PatternDetection left, right;
};

struct StereoCalibration {
  StereoRig rig;
  double rms_px = 0;                 ///< joint reprojection error over both images of used pairs
  std::vector<ViewResidual> views;   ///< per pair (rms over both images)
  /// Rectification check: rms of the vertical offset between the rectified corners of the
  /// same board corner in both images of the used pairs (0 for a perfect rectification).
  double rectified_row_error_px = 0;
};

/// Calibrates the rig from pairs seen at `width` × `height` (both cameras the same size).
/// A pair is used when the board is found in both images (for ChArUco: its common corners,
/// at least 6). Throws std::invalid_argument when fewer than `min_pairs` pairs are usable,
/// naming those where the board was not found, and for bad sizes or parameters.
[[nodiscard]] WSM_SENSING_EXPORT StereoCalibration calibrate_stereo(const std::vector<StereoPatternView>& views,
                                                                    const PatternSpec& spec, int width, int height,
                                                                    const StereoCalibrationParams& params = {});

/// The rectification of a rig from its raw cameras and relative pose (fills R_rect_*,
/// rectified and baseline_m). Throws std::invalid_argument for a zero baseline, cameras of
/// different sizes or alpha outside [0, 1].
[[nodiscard]] WSM_SENSING_EXPORT StereoRig rectify_rig(const io::CameraInfo& left, const io::CameraInfo& right,
                                                       const core::Pose& T_left_right, double alpha = 0.0);

/// Writes the rig as OpenCV FileStorage YAML (K1 D1 K2 D2 R T R1 R2 P1 P2 Q, as OpenCV's
/// stereo samples and ROS tools use them, plus image size and baseline_m), atomically.
WSM_SENSING_EXPORT void write_stereo_rig(const std::filesystem::path& path, const StereoRig& rig);
/// Reads a rig written by write_stereo_rig (or any FileStorage file with those keys). Throws
/// io::FileError naming the file for a missing key, a bad matrix or a zero baseline.
[[nodiscard]] WSM_SENSING_EXPORT StereoRig read_stereo_rig(const std::filesystem::path& path);

/// Rectifies raw pairs of a rig; the maps are computed once (cv::initUndistortRectifyMap) and
/// each pair is remapped bilinearly. Thread-safe after construction.
class WSM_SENSING_EXPORT StereoRectifier {
 public:
  explicit StereoRectifier(const StereoRig& rig);
  ~StereoRectifier();
  StereoRectifier(StereoRectifier&&) noexcept;
  StereoRectifier& operator=(StereoRectifier&&) noexcept;

  struct Pair {
    core::ImageU8 left, right;
  };
  /// Throws std::invalid_argument when the images' size differs from the rig's or the channel
  /// counts differ.
  [[nodiscard]] Pair rectify(const core::ImageU8& left, const core::ImageU8& right) const;
  [[nodiscard]] const StereoRig& rig() const;

 private:
  struct Maps;
  std::unique_ptr<Maps> maps_;
};

}  // namespace wsm::sensing
