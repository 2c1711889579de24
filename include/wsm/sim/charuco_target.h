// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// A ChArUco calibration board (a chessboard with ArUco markers in its white squares, Garrido-
// Jurado et al. 2014 as OpenCV's aruco module defines it): the markers name every corner, so a
// view that shows only part of the board still gives corners with known ids.

#include <span>
#include <vector>

#include <Eigen/Core>

#include "wsm/core/mesh.h"
#include "wsm/core/pinhole_camera.h"
#include "wsm/core/pose.h"
#include "wsm/sim/calibration_target.h"
#include "wsm/sim/export.h"

namespace wsm::sim {

/// `inner_cols` × `inner_rows` inner corners, i.e. (inner_cols + 1) × (inner_rows + 1) squares of
/// `square_m` (cv::aruco::CharucoBoard::create(inner_cols + 1, inner_rows + 1, square_m,
/// marker_m, dictionary)), the top-left square black and markers 0, 1, ... of OpenCV's predefined
/// `dictionary` (cv::aruco::PREDEFINED_DICTIONARY_NAME: 0 = DICT_4X4_50) in the white squares,
/// row by row from the top left, in a white margin of `margin_squares` squares on a plate
/// `thickness_m` thick.
struct CharucoSpec {
  int inner_cols = 9;
  int inner_rows = 6;
  double square_m = 0.03;
  double marker_m = 0.022;
  int dictionary = 0;
  int margin_squares = 1;
  double thickness_m = 0.005;
};

/// The board frame of OpenCV's CharucoBoard (4.6): origin at the squares' top-left outer corner,
/// x along the inner_cols direction, y along rows, z into the board (the camera sees the printed
/// face z = 0 from −z), so inner corner (i, j) is at ((i + 1)·s, (j + 1)·s, 0) with id
/// j·inner_cols + i, as cv::aruco::interpolateCornersCharuco numbers it. Throws
/// std::invalid_argument for a bad spec (counts 3 ... 100, sizes finite > 0, marker_m < square_m,
/// a dictionary with fewer markers than the board's white squares or unknown to OpenCV).
[[nodiscard]] WSM_SIM_EXPORT std::vector<Eigen::Vector3d> charuco_corners(const CharucoSpec& spec);

/// The ChArUco plate as a textured mesh in the board frame, like make_chessboard_plate: square
/// edges on texel boundaries (`px_per_square`, 16 ... 256, and at least 3 texels per marker cell),
/// each marker's cells drawn from OpenCV's dictionary at the corners OpenCV's board gives it;
/// sides and back white. Render it with render_board_view. Throws std::invalid_argument for a
/// bad spec or texel count.
[[nodiscard]] WSM_SIM_EXPORT core::Mesh make_charuco_plate(const CharucoSpec& spec,
                                                           int px_per_square = 60);

/// calibration_views for a ChArUco board: the same placement as for a chessboard of the same
/// corners (every corner inside the image with the margin, the squares' outer corners inside),
/// as T_board_camera in the ChArUco board frame above.
[[nodiscard]] WSM_SIM_EXPORT std::vector<core::Pose> calibration_views(
    const CharucoSpec& spec, std::span<const RigCamera> rig, const CalibrationViewParams& params);

}  // namespace wsm::sim
