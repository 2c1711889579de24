// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Simulated calibration data sets with ground truth (`wsm sim --calibration KIND`): images of a
// chessboard (calibration_target.h) as a calibration procedure records them, and truth.json with
// the exact cameras and poses they were rendered with. The four kinds are the calibrations the
// seed papers' systems need (seed 002 §IV-B, §V-A: stereo and TOF intrinsics, hand-eye; seed 003
// §IV: TOF to RGB).

#include <cstdint>
#include <filesystem>
#include <numbers>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "wsm/core/pose.h"
#include "wsm/render/renderer.h"
#include "wsm/sim/calibration_target.h"
#include "wsm/sim/charuco_target.h"
#include "wsm/sim/export.h"
#include "wsm/sim/sensors.h"

namespace wsm::sim {

enum class CalibrationKind {
  camera,       ///< one camera's intrinsics and distortion
  stereo,       ///< two cameras, unrectified, and their relative pose
  hand_eye,     ///< a camera on the gripper (eye-in-hand) and noisy arm poses
  depth_color,  ///< a time-of-flight depth camera beside a colour camera
};

/// Which board the data set shows.
enum class CalibrationPattern { chessboard, charuco };

/// "camera", "stereo", "hand-eye", "depth-color" (the CLI's names).
[[nodiscard]] WSM_SIM_EXPORT const char* to_string(CalibrationKind kind);
/// The kind named as to_string gives it; nullopt for any other text.
[[nodiscard]] WSM_SIM_EXPORT std::optional<CalibrationKind> parse_calibration_kind(
    std::string_view name);

/// The data sets' cameras, realistic and deliberately not ideal (fx ≠ fy, the principal point off
/// centre, webcam-like distortion). The colour / left / eye-in-hand camera: 640 × 480, fx = 535.5,
/// fy = 525, cx = 322.3, cy = 237.9, plumb_bob (−0.12, 0.08, 0.0008, −0.0005, 0).
[[nodiscard]] WSM_SIM_EXPORT DistortedCamera webcam_camera();
/// The stereo pair's right camera: the same model with its own intrinsics and distortion
/// (fx = 531.2, fy = 521.4, cx = 318.6, cy = 241.1; (−0.105, 0.065, −0.0006, 0.0009, 0)).
[[nodiscard]] WSM_SIM_EXPORT DistortedCamera stereo_right_camera();
/// T_left_right: t = (0.12, 0.001, −0.002) m, R = R_y(0.5°)·R_x(0.3°): not rectified.
[[nodiscard]] WSM_SIM_EXPORT core::Pose stereo_T_left_right();
/// A time-of-flight camera: 320 × 240, fx = 261.3, fy = 260.7, cx = 161.2, cy = 119.4, mild
/// distortion (−0.04, 0.01, 0, 0, 0).
[[nodiscard]] WSM_SIM_EXPORT DistortedCamera tof_camera();
/// T_color_depth: t = (0.025, 0.0008, −0.0012) m, R = R_z(0.2°)·R_y(−0.6°)·R_x(0.4°).
[[nodiscard]] WSM_SIM_EXPORT core::Pose tof_T_color_depth();
/// T_gripper_camera of the eye-in-hand camera: t = (0.05, −0.03, 0.08) m, a rotation of 32° about
/// (0.4, −0.3, 0.87) (normalized): neither axis-aligned nor small.
[[nodiscard]] WSM_SIM_EXPORT core::Pose hand_eye_T_gripper_camera();
/// T_base_board: the board lying face up on the table (board z = base −z), its first corner
/// 0.40 m in front of the base and 0.12 m to its right, turned by 20° about the vertical, printed
/// face 5 mm above the table top (z = 0 of the base).
[[nodiscard]] WSM_SIM_EXPORT core::Pose hand_eye_T_base_board();

struct CalibrationDatasetParams {
  CalibrationKind kind = CalibrationKind::camera;
  int views = 0;  ///< 0: the kind's default, 20 (camera, stereo, depth-color) or 15 (hand-eye)
  std::uint64_t seed = 1;  ///< views, image noise and pose noise all follow from it
  CalibrationPattern pattern = CalibrationPattern::chessboard;
  ChessboardSpec board{};  ///< the chessboard
  CharucoSpec charuco{};   ///< the ChArUco board (its markers need ≥ 3 px per cell: keep it near)
  ImageNoise noise{};      ///< of every 8-bit image (camera, left/right, colour)
  /// Where the board is (its count and seed are replaced by `views` and `seed`); nullopt: the
  /// kind's default, CalibrationViewParams{} but for the distances: 0.35 ... 0.7 m for hand-eye
  /// (a camera on the arm, near the table) and 0.45 ... 0.8 m for depth-color (the TOF camera's
  /// 320 × 240 pixels need the board near: farther, its squares shrink below 10 px); at most
  /// 0.75 m for a ChArUco board (farther, 22 mm markers are lost in 640 × 480 images).
  std::optional<CalibrationViewParams> placement{};
  DistortedCamera camera = webcam_camera();  ///< the camera, left, colour or eye-in-hand camera
  // stereo
  DistortedCamera right_camera = stereo_right_camera();
  core::Pose T_left_right = stereo_T_left_right();
  // hand-eye
  core::Pose T_gripper_camera = hand_eye_T_gripper_camera();
  core::Pose T_base_board = hand_eye_T_base_board();
  /// Kinematic noise of the recorded arm poses, per axis: translation (metres, in the base frame)
  /// and rotation (radians, about the gripper's axes); 0.2 mm and 0.02° by default.
  double pose_noise_m = 0.0002;
  double pose_noise_rad = 0.02 * std::numbers::pi / 180;
  // depth-color
  DistortedCamera depth_camera = tof_camera();
  core::Pose T_color_depth = tof_T_color_depth();
  TofNoise tof{};                ///< depth noise (apply_tof_noise)
  bool tof_noise = true;         ///< false: exact rendered depth
  double ir_sigma_grey = 3.0;    ///< grey noise of the TOF amplitude image (noisier than colour)
  double wall_distance_m = 2.0;  ///< a plain wall behind the board, along the colour camera's axis
};

/// What write_calibration_dataset wrote.
struct CalibrationDatasetInfo {
  CalibrationKind kind = CalibrationKind::camera;
  int views = 0;
  std::vector<std::string> files;  ///< names relative to the folder, in the order written
};

/// Renders and writes one data set into `dir` (created if needed; every file atomically):
/// - camera: view_000.png ... (8-bit grey); truth.json with "camera" {fx, fy, cx, cy, width,
///   height, distortion_model "plumb_bob", distortion [k1 k2 p1 p2 k3]}, "pattern" {type
///   "chessboard", inner_cols, inner_rows, square_m}, "T_board_camera" (per view 16 numbers,
///   row-major 4 × 4);
/// - stereo: left_000.png, right_000.png ...; "left_camera", "right_camera", "T_left_right",
///   "baseline_m" (|t|), "T_board_left" per view;
/// - hand-eye: view_000.png ...; arm_poses.txt, one line per view `view_000.png x y z qx qy qz
///   qw`: T_base_gripper as the arm's kinematics reports it (with the kinematic noise; metres,
///   unit quaternion with qw ≥ 0); "camera", "T_gripper_camera", "T_base_board" and the true
///   "T_base_gripper" per view. Reachability by a real arm is not checked;
/// - depth-color: color_000.png (RGB), depth_000.png (16-bit millimetres, 0 = missing, see
///   io::read_depth_image), ir_000.png (8-bit grey TOF amplitude) ...; "color_camera",
///   "depth_camera", "T_color_depth", "T_board_color" per view. The depth images see a wall
///   behind the board (`wall_distance_m`), and carry TOF noise with flying pixels at the board's
///   edges.
/// "pattern" is {type "chessboard", inner_cols, inner_rows, square_m, ...} or {type "charuco",
/// ..., marker_m, dictionary (OpenCV's id)}, with the board frame's definition. Every truth.json
/// also holds "kind", "seed", "views" (the image names per view) and the noise parameters. The same
/// parameters give byte-identical files. Throws std::invalid_argument for bad parameters (see
/// calibration_views, render_board_view) and io::FileError when a file cannot be written.
WSM_SIM_EXPORT CalibrationDatasetInfo
write_calibration_dataset(render::Renderer& renderer, const std::filesystem::path& dir,
                          const CalibrationDatasetParams& params);

}  // namespace wsm::sim
