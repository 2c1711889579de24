// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Extrinsics between a depth camera (time-of-flight, structured light) and the colour camera
// beside it, from views of a calibration board that both see (seed 003 §IV, the calibration
// paragraph: 2D-2D correspondences between the TOF intensity image and the RGB image on a
// standard calibration plate; the TOF depth, interpolated at each corner, lifts the TOF corner
// to 3D; a pose estimation then finds the TOF camera in the RGB camera's frame minimising the
// reprojection error of those 3D points in the calibrated RGB camera).

#include <string>
#include <string_view>
#include <vector>

#include "wsm/core/image.h"
#include "wsm/core/pose.h"
#include "wsm/io/intrinsics.h"
#include "wsm/sensing/camera_calibration.h"
#include "wsm/sensing/export.h"

namespace wsm::sensing {

enum class DepthColorMethod {
  /// Seed 003: depth camera corners lifted to 3D by the measured depth, one PnP in the colour
  /// camera over all views. Uses the depth measurements themselves, so a depth offset of the
  /// sensor is absorbed into the extrinsics as the colour camera sees it.
  depth_points,
  /// Board poses from both cameras' images (stereo calibration with both intrinsics fixed):
  /// uses no depth, so it is immune to depth noise and flying pixels at the board's border.
  board_poses,
};

[[nodiscard]] WSM_SENSING_EXPORT std::string_view to_string(DepthColorMethod method);
[[nodiscard]] WSM_SENSING_EXPORT DepthColorMethod parse_depth_color_method(std::string_view name);

struct DepthColorParams {
  DepthColorMethod method = DepthColorMethod::depth_points;
  /// depth_points: a corner's depth is interpolated bilinearly from its 4 neighbours only when
  /// all are valid and within this step of each other (else the corner is skipped).
  double max_depth_step_m = 0.02;
  /// depth_points: after a first fit, points reprojecting farther than this multiple of the
  /// median error (and 1 px) are dropped and the pose fitted again.
  double outlier_factor = 3.0;
  int min_views = 3;
};

/// One view of the board by both cameras.
struct DepthColorView {
  std::string name;
  PatternDetection color;  ///< corners in the colour image
  PatternDetection depth;  ///< corners in the depth camera's intensity (IR / amplitude) image
  core::ImageF32 depth_m;  ///< the depth image (depth along +z, metres, NaN = missing)
};

struct DepthColorCalibration {
  core::Pose T_color_depth = core::Pose::Identity();  ///< the depth camera in the colour camera's frame
  DepthColorMethod method = DepthColorMethod::depth_points;
  double reprojection_rms_px = 0;  ///< of the depth camera's 3D corners (or the board) in the colour image
  int points = 0;                  ///< corners used
  std::vector<ViewResidual> views;
};

/// Calibrates with both cameras' intrinsics known (e.g. from calibrate_camera on the colour
/// images and on the intensity images). Throws std::invalid_argument when fewer than
/// `min_views` views show the board in both images (naming the others), when a depth image's
/// size is not the depth camera's, or for bad parameters.
[[nodiscard]] WSM_SENSING_EXPORT DepthColorCalibration calibrate_depth_to_color(
    const std::vector<DepthColorView>& views, const PatternSpec& spec, const io::CameraInfo& color_camera,
    const io::CameraInfo& depth_camera, const DepthColorParams& params = {});

}  // namespace wsm::sensing
