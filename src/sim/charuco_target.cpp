// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/sim/charuco_target.h"

#include <algorithm>
#include <cmath>
#include <opencv2/aruco/charuco.hpp>
#include <stdexcept>

#include "sim/calibration_detail.h"
#include "wsm/core/checks.h"
#include "wsm/core/format.h"

namespace wsm::sim {

namespace {

// OpenCV 4.6's predefined dictionaries: DICT_4X4_50 = 0 ... DICT_APRILTAG_36h11 = 20.
constexpr int kLastDictionary = cv::aruco::DICT_APRILTAG_36h11;

struct Board {
  cv::Ptr<cv::aruco::Dictionary> dictionary;
  cv::Ptr<cv::aruco::CharucoBoard> board;
};

// Checks the spec and makes OpenCV's board for it: the markers' layout is OpenCV's, not ours.
Board opencv_board(const CharucoSpec& s, const char* where) {
  if (s.inner_cols < 3 || s.inner_rows < 3 || s.inner_cols > 100 || s.inner_rows > 100) {
    throw std::invalid_argument(core::format_message(where, "inner corners ", s.inner_cols, " x ",
                                                     s.inner_rows, " must be 3 ... 100 each"));
  }
  core::require_finite_positive(where, "square_m", s.square_m);
  core::require_finite_positive(where, "marker_m", s.marker_m);
  core::require_finite_positive(where, "thickness_m", s.thickness_m);
  if (!(s.marker_m < s.square_m)) {
    throw std::invalid_argument(core::format_message(where, "marker_m=", s.marker_m,
                                                     " must be < square_m=", s.square_m,
                                                     " (a marker sits inside a white square)"));
  }
  if (s.margin_squares < 0 || s.margin_squares > 10) {
    throw std::invalid_argument(
        core::format_message(where, "margin_squares=", s.margin_squares, " must be 0 ... 10"));
  }
  if (s.dictionary < 0 || s.dictionary > kLastDictionary) {
    throw std::invalid_argument(
        core::format_message(where, "dictionary=", s.dictionary, " must be one of OpenCV's 0 ... ",
                             kLastDictionary, " (cv::aruco::PREDEFINED_DICTIONARY_NAME)"));
  }
  Board b;
  b.dictionary = cv::aruco::getPredefinedDictionary(
      static_cast<cv::aruco::PREDEFINED_DICTIONARY_NAME>(s.dictionary));
  const int squares = (s.inner_cols + 1) * (s.inner_rows + 1), markers = squares / 2;
  if (markers > b.dictionary->bytesList.rows) {
    throw std::invalid_argument(core::format_message(
        where, "the board's ", markers, " white squares need more markers than dictionary ",
        s.dictionary, " has (", b.dictionary->bytesList.rows,
        "): choose a larger dictionary or a smaller board"));
  }
  b.board = cv::aruco::CharucoBoard::create(s.inner_cols + 1, s.inner_rows + 1,
                                            static_cast<float>(s.square_m),
                                            static_cast<float>(s.marker_m), b.dictionary);
  return b;
}

}  // namespace

std::vector<Eigen::Vector3d> charuco_corners(const CharucoSpec& spec) {
  opencv_board(spec, "wsm::sim::charuco_corners");
  std::vector<Eigen::Vector3d> out;
  for (int j = 0; j < spec.inner_rows; ++j) {
    for (int i = 0; i < spec.inner_cols; ++i)
      out.emplace_back((i + 1) * spec.square_m, (j + 1) * spec.square_m, 0.0);
  }
  return out;
}

core::Mesh make_charuco_plate(const CharucoSpec& spec, int px_per_square) {
  constexpr const char* where = "wsm::sim::make_charuco_plate";
  const Board b = opencv_board(spec, where);
  const int cells = b.dictionary->markerSize + 2;  // the bits and a one-cell black border
  const double texels_per_cell = px_per_square * spec.marker_m / spec.square_m / cells;
  if (px_per_square < 16 || px_per_square > 256 || texels_per_cell < 3) {
    throw std::invalid_argument(core::format_message(
        where, "px_per_square=", px_per_square, " must be 16 ... 256 and give ",
        "at least 3 texels per marker cell (it gives ", texels_per_cell, ")"));
  }
  const int m = spec.margin_squares;
  const int squares_x = spec.inner_cols + 1, squares_y = spec.inner_rows + 1;
  core::ImageU8 print = detail::blank_print(squares_x, squares_y, m, px_per_square, where);
  const int print_w = print.width, print_h = print.height;
  auto paint = [&](int c, int r) {
    for (int k = 0; k < 3; ++k) print.at(c, r, k) = detail::kBlack;
  };
  // Squares: black where a + b is even (the top-left one black), as OpenCV's board.
  for (int r = 0; r < print_h; ++r) {
    const int sb = r / px_per_square - m;
    if (sb < 0 || sb >= squares_y) continue;
    for (int c = 0; c < print_w; ++c) {
      const int sa = c / px_per_square - m;
      if (sa >= 0 && sa < squares_x && (sa + sb) % 2 == 0) paint(c, r);
    }
  }
  // Markers at the object points OpenCV's board gives them (corner 0 the marker's top left, as
  // the marker image's first row and column), each texel coloured by the cell its centre falls in.
  const double texel_m = spec.square_m / px_per_square;
  for (std::size_t k = 0; k < b.board->objPoints.size(); ++k) {
    cv::Mat bits;
    cv::aruco::drawMarker(b.dictionary, b.board->ids[k], cells, bits, 1);
    const cv::Point3f c0 = b.board->objPoints[k][0];
    const double mx = c0.x, my = c0.y;  // board frame: origin at the squares' top-left corner
    const int cmin = static_cast<int>(std::floor(mx / texel_m)) + m * px_per_square;
    const int rmin = static_cast<int>(std::floor(my / texel_m)) + m * px_per_square;
    const int span = static_cast<int>(std::ceil(spec.marker_m / texel_m)) + 2;
    for (int r = std::max(rmin, 0); r < std::min(rmin + span, print_h); ++r) {
      for (int c = std::max(cmin, 0); c < std::min(cmin + span, print_w); ++c) {
        const double x = (c - m * px_per_square + 0.5) * texel_m - mx,
                     y = (r - m * px_per_square + 0.5) * texel_m - my;
        if (x < 0 || y < 0 || x >= spec.marker_m || y >= spec.marker_m) continue;
        const int cell_c = std::min(cells - 1, static_cast<int>(x / spec.marker_m * cells));
        const int cell_r = std::min(cells - 1, static_cast<int>(y / spec.marker_m * cells));
        if (bits.at<std::uint8_t>(cell_r, cell_c) < 128) paint(c, r);
      }
    }
  }
  const double s = spec.square_m;
  return detail::make_plate(print, -m * s, -m * s, (squares_x + m) * s, (squares_y + m) * s,
                            spec.thickness_m);
}

std::vector<core::Pose> calibration_views(const CharucoSpec& spec, std::span<const RigCamera> rig,
                                          const CalibrationViewParams& params) {
  opencv_board(spec, "wsm::sim::calibration_views");
  // The chessboard of the same corners, whose frame is the ChArUco frame moved to the first
  // inner corner at (s, s, 0): T_charuco_camera = Translation(s, s, 0) · T_chessboard_camera.
  const ChessboardSpec same{spec.inner_cols, spec.inner_rows, spec.square_m, spec.margin_squares,
                            spec.thickness_m};
  std::vector<core::Pose> views = calibration_views(same, rig, params);
  for (core::Pose& T : views) T.translation() += Eigen::Vector3d(spec.square_m, spec.square_m, 0);
  return views;
}

}  // namespace wsm::sim
