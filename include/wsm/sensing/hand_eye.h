// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Eye-in-hand calibration: the camera's pose on the gripper from pairs (arm pose from the
// kinematics, board pose seen by the camera), as every seed's camera-on-arm setup needs
// (seed 002 §V-A: "a hand-eye calibration is carried out in order to determine the
// transformation between the sensors and the actuators"; Table II measures the whole chain).

#include <string>
#include <string_view>
#include <vector>

#include "wsm/core/pose.h"
#include "wsm/io/intrinsics.h"
#include "wsm/sensing/calibration_pattern.h"
#include "wsm/sensing/export.h"

namespace wsm::sensing {

/// The closed-form solvers of AX = XB that OpenCV's calibrateHandEye offers.
enum class HandEyeMethod {
  tsai,        ///< Tsai & Lenz 1989
  park,        ///< Park & Martin 1994 (Lie group least squares)
  horaud,      ///< Horaud & Dornaika 1995 (quaternions)
  andreff,     ///< Andreff et al. 1999 (linear, rotation and translation together)
  daniilidis,  ///< Daniilidis 1999 (dual quaternions)
};

[[nodiscard]] WSM_SENSING_EXPORT std::string_view to_string(HandEyeMethod method);
/// Throws std::invalid_argument listing the names for an unknown one.
[[nodiscard]] WSM_SENSING_EXPORT HandEyeMethod parse_hand_eye_method(std::string_view name);

struct HandEyeParams {
  HandEyeMethod method = HandEyeMethod::park;
  /// Refine the closed form by minimising the reprojection error of every board corner over
  /// the camera-on-gripper and board-on-base poses together (Levenberg-Marquardt), taking the
  /// arm poses as exact. Off by default: with realistic kinematic noise (0.2 mm, 0.02° per
  /// axis) it came out worse than Park's closed form on every simulated data set measured
  /// (eval_calibration: 1.6 vs 0.9 mm median), since it fits the arm's errors into X; it
  /// helps when the arm is far more precise than the camera's corner measurements.
  bool refine = false;
  /// Motions whose rotation is below this angle carry no information about the rotation of X
  /// (AX = XB with a pure translation); the motions must rotate about at least two axes
  /// `min_axis_separation_rad` apart, else the problem is degenerate.
  double min_rotation_rad = 0.0873;          // 5°
  double min_axis_separation_rad = 0.1745;   // 10°
};

/// One station of the arm: its pose and what the camera saw there.
struct HandEyePair {
  std::string name;                                    ///< e.g. the image file
  core::Pose T_base_gripper = core::Pose::Identity();  ///< from the arm's kinematics
  PatternDetection detection;                          ///< the board in that image
};

/// How well one station agrees with the calibration: the board pose it implies
/// (T_base_gripper · T_gripper_camera · T_camera_board) against the common one, and the
/// reprojection of the board's corners through the whole chain.
struct HandEyeResidual {
  std::string name;
  bool used = true;
  double translation_m = 0;
  double rotation_rad = 0;
  double reprojection_rms_px = 0;
};

struct HandEyeCalibration {
  core::Pose T_gripper_camera = core::Pose::Identity();
  core::Pose T_base_board = core::Pose::Identity();  ///< the board, fixed in the robot's base frame
  HandEyeMethod method = HandEyeMethod::park;
  bool refined = false;
  std::vector<HandEyeResidual> pairs;  ///< in input order
  double rms_translation_m = 0;        ///< over the used stations
  double rms_rotation_rad = 0;
  double reprojection_rms_px = 0;
};

/// Calibrates from at least 3 stations in which the board was found, with the camera's
/// intrinsics. Throws std::invalid_argument for fewer usable stations (naming those without a
/// board), non-rigid arm poses, and degenerate motions (pure translations, or rotations about
/// one axis only), saying what motion to add.
[[nodiscard]] WSM_SENSING_EXPORT HandEyeCalibration calibrate_hand_eye(const std::vector<HandEyePair>& pairs,
                                                                       const PatternSpec& spec,
                                                                       const io::CameraInfo& camera,
                                                                       const HandEyeParams& params = {});

}  // namespace wsm::sensing
