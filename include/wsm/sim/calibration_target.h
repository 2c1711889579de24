// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Calibration patterns with exactly known geometry, and renders of them through a camera with
// lens distortion: the simulated images from which the sensing module's calibration (camera
// intrinsics, stereo, depth-to-colour, hand-eye) is checked against ground truth. The seed papers
// calibrate every sensor from images of a calibration plate (seed 002 §IV-B with 100 TOF
// intensity images and §V-A; seed 003 §IV: TOF to RGB from 2D-2D correspondences on the plate).

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "wsm/core/image.h"
#include "wsm/core/mesh.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/render/renderer.h"
#include "wsm/sim/export.h"
#include "wsm/sim/random.h"

namespace wsm::sim {

/// A printed chessboard on a rigid plate: `inner_cols` × `inner_rows` inner corners (OpenCV's
/// patternSize; both ≥ 3, as cv::findChessboardCorners requires), so (inner_cols + 1) ×
/// (inner_rows + 1) squares of `square_m`, black in the top-left one, in a white margin of
/// `margin_squares` squares on every side, on a plate `thickness_m` thick.
struct ChessboardSpec {
  int inner_cols = 9;
  int inner_rows = 6;
  double square_m = 0.03;
  int margin_squares = 1;
  double thickness_m = 0.005;
};

/// The board frame: origin at the first inner corner, x along the inner_cols direction, y along
/// rows, z into the board (the camera looks at the printed face z = 0 from −z; the plate fills
/// 0 ≤ z ≤ thickness_m), as OpenCV's object points (i·s, j·s, 0). The corners come in the order
/// cv::findChessboardCorners returns them for a camera looking at the board upright (board x to
/// the image's right, y down): index j·inner_cols + i. Throws std::invalid_argument for a bad spec.
[[nodiscard]] WSM_SIM_EXPORT std::vector<Eigen::Vector3d> chessboard_corners(
    const ChessboardSpec& spec);

/// The plate as a textured mesh in the board frame: the printed face (squares, margin) is one
/// quad whose texture has `px_per_square` texels per square (4 ... 256), so square edges fall on
/// texel boundaries and bilinear texture filtering blurs them symmetrically, without moving them;
/// sides and back are plain white. Throws std::invalid_argument for a bad spec or texel count.
[[nodiscard]] WSM_SIM_EXPORT core::Mesh make_chessboard_plate(const ChessboardSpec& spec,
                                                              int px_per_square = 40);

/// plumb_bob (OpenCV, Brown-Conrady) distortion of normalized coordinates (x, y) = (X/Z, Y/Z),
/// r² = x² + y²: x_d = x·(1 + k1 r² + k2 r⁴ + k3 r⁶) + 2 p1 x y + p2 (r² + 2x²), y_d = y·(...) +
/// p1 (r² + 2y²) + 2 p2 x y; pixel (fx·x_d + cx, fy·y_d + cy). All zero: no distortion.
struct LensDistortion {
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
};

/// A camera as calibration estimates it: pinhole intrinsics and lens distortion.
struct DistortedCamera {
  core::PinholeCamera camera;
  LensDistortion distortion;
};

/// The forward plumb_bob model above (undistorted → distorted normalized coordinates).
[[nodiscard]] WSM_SIM_EXPORT Eigen::Vector2d distort(const LensDistortion& d,
                                                     const Eigen::Vector2d& xy);

/// The inverse of `distort`: the undistorted normalized point whose distortion is `xy_d`, by
/// Newton's method from x = x_d (the model has no closed-form inverse). nullopt when it does not
/// converge (residual below 1e-13) or lands where the model folds over (its Jacobian's determinant
/// ≤ 0: beyond the radius where strong barrel distortion turns back), i.e. `xy_d` is not the image
/// of a unique ray.
[[nodiscard]] WSM_SIM_EXPORT std::optional<Eigen::Vector2d> undistort(const LensDistortion& d,
                                                                      const Eigen::Vector2d& xy_d);

/// The pixel of a camera-frame point through the distorted camera, as cv::projectPoints gives it;
/// nullopt for points not in front (z ≤ 0) or not finite. The pixel may lie outside the image.
[[nodiscard]] WSM_SIM_EXPORT std::optional<Eigen::Vector2d> project(
    const DistortedCamera& camera, const Eigen::Vector3d& p_camera);

/// Image imperfections: render at `supersample`× (1 ... 8) the resolution in each axis and
/// average each pixel's supersample² samples (a box filter over the pixel's area, as a sensor
/// pixel integrates light: anti-aliased edges), then add Gaussian grey-level noise of
/// `sigma_grey` (≥ 0) per pixel, rounded and clamped to 0 ... 255.
struct ImageNoise {
  int supersample = 3;
  double sigma_grey = 2.0;
};

/// Where calibration_views puts the board (see there). Distances and margins are those of
/// every camera of the rig; roll and tilt those of the first camera.
struct CalibrationViewParams {
  int count = 20;
  double min_distance_m = 0.45;  ///< camera centre to the centre of the inner corners
  double max_distance_m = 1.0;
  double max_tilt_rad = 0.7;  ///< angle between the optical axis and the board's z axis
  double max_roll_rad = 0.8;  ///< about the optical axis, from upright (see calibration_views)
  double min_margin_px = 15;  ///< of every inner corner from the image border
  std::uint64_t seed = 1;
};

/// One camera of a rig seen by calibration_views: its model and its pose in the first camera.
struct RigCamera {
  DistortedCamera camera;
  core::Pose T_first_this = core::Pose::Identity();
};

/// Poses T_board_camera of `params.count` views of the board as a person waving it in front of
/// the camera gives them (rotation-rich, as Zhang's method needs non-parallel views): view k
/// tilts the board by an angle in [0.3, 1]·max_tilt_rad about an axis in the board plane at
/// azimuth 2π(k + u)/count (u uniform in [0, 1): every view about a different axis), rolls it
/// about the optical axis by up to ±max_roll_rad, puts it at a distance in [min_distance_m,
/// max_distance_m] and its centre on a ray through the central 80 % of the image (corners near the
/// image border constrain the distortion). A draw is kept
/// when every inner corner projects (with distortion) at least min_margin_px inside the image
/// and the squares' outer corners inside it (cv::findChessboardCorners needs the outer squares),
/// in front of the camera with the printed face toward it; else it is drawn again. Roll and the
/// corner order: a board whose colouring a half turn does not map onto itself (inner_cols +
/// inner_rows odd, e.g. 9 × 6: 10 × 7 squares) is found by OpenCV 4.6 in chessboard_corners'
/// order at any roll (measured for rolls over the full turn); a symmetric one (e.g. 8 × 6) comes
/// back with its corners reversed once it is turned by more than 90°, so keep max_roll_rad well
/// below π/2 for such boards. The same seed gives the same poses.
/// Throws std::invalid_argument for count < 1, non-finite or inverted ranges, tilt outside
/// [0, 1.2] rad or roll outside [0, π], a board that does not fit into the image (with the
/// margin) at max_distance_m even facing the camera (the message says the distance it needs), or
/// 5000 rejected draws in a row (constraints that leave almost no pose).
[[nodiscard]] WSM_SIM_EXPORT std::vector<core::Pose> calibration_views(
    const ChessboardSpec& spec, const core::PinholeCamera& camera, const LensDistortion& distortion,
    const CalibrationViewParams& params);

/// The same for a rig: T_board_first (the first camera's pose) such that the board is seen
/// whole, as above, by every camera (stereo pairs, depth + colour).
[[nodiscard]] WSM_SIM_EXPORT std::vector<core::Pose> calibration_views(
    const ChessboardSpec& spec, std::span<const RigCamera> rig,
    const CalibrationViewParams& params);

/// Renders the plate (board frame = world) seen by a camera with lens distortion, in front of a
/// plain mid-grey background, lit from the camera (render::RenderParams::shading): the renderer
/// draws an undistorted pinhole image at noise.supersample× the focal length, over the region of
/// ideal rays that the distorted image sees; each output pixel averages supersample² samples
/// spread evenly over its area, each undistorted (by `undistort`) to its ideal ray and read from
/// the pinhole render bilinearly; then the grey noise. Pixel (0, 0) is the centre of the top-left
/// pixel, as core::PinholeCamera, so a corner at board point P is seen at `project(camera, T⁻¹P)`.
/// Returns grey as RGB (three equal channels), camera.width × camera.height. Throws
/// std::invalid_argument for a bad camera, noise, non-rigid pose, an empty plate, or a
/// distortion that does not invert over the whole image.
[[nodiscard]] WSM_SIM_EXPORT core::ImageU8 render_board_view(render::Renderer& renderer,
                                                             const core::Mesh& plate,
                                                             const core::PinholeCamera& camera,
                                                             const LensDistortion& distortion,
                                                             const core::Pose& T_board_camera,
                                                             const ImageNoise& noise, Random& rng);

}  // namespace wsm::sim
