// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Calibration patterns (a printed chessboard or ChArUco board on a rigid plate) and finding
// their corners in images: the measurements every calibration of wsm starts from.

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "wsm/core/image.h"
#include "wsm/sensing/export.h"

namespace wsm::sensing {

enum class PatternKind {
  chessboard,  ///< black and white squares; all inner corners must be seen
  charuco,     ///< chessboard with ArUco markers in the white squares; partial views suffice
};

[[nodiscard]] WSM_SENSING_EXPORT std::string_view to_string(PatternKind kind);

/// A calibration board. The board frame has x along the rows of corners, y down the columns,
/// z into the board (the camera sees the printed face from −z). A chessboard's origin is its
/// first inner corner (OpenCV's object points (i·s, j·s, 0)); a ChArUco board's is its outer
/// corner, as OpenCV's CharucoBoard places it (inner corner (i, j) at ((i+1)·s, (j+1)·s, 0)).
/// On a chessboard the square diagonally before the first inner corner is black: with one
/// even and one odd count of inner corners, the opposite end's square is white, which fixes the
/// board's orientation (a board with both counts even or both odd is symmetric under a half
/// turn, and its poses are ambiguous: do not use one for hand-eye calibration).
struct PatternSpec {
  PatternKind kind = PatternKind::chessboard;
  /// Inner corners per row and per column (OpenCV's patternSize; "9x6" on the command line).
  /// A ChArUco board of cols × rows inner corners has (cols + 1) × (rows + 1) squares.
  int cols = 9;
  int rows = 6;
  double square_m = 0.03;
  /// ChArUco only: the side of a marker, metres (< square_m), and OpenCV's predefined
  /// dictionary id (cv::aruco::PREDEFINED_DICTIONARY_NAME; 0 = DICT_4X4_50).
  double marker_m = 0.022;
  int dictionary = 0;

  /// Throws std::invalid_argument unless cols, rows ≥ 2, the sizes are finite and > 0 and a
  /// ChArUco marker fits in its square.
  void validate(const char* where) const;
  /// The inner corners in the board frame; corner id = j · cols + i.
  [[nodiscard]] std::vector<Eigen::Vector3d> object_points() const;
};

/// Parses "WxH" (inner corners, e.g. "9x6") into cols and rows of `spec`. Throws
/// std::invalid_argument naming the text when it is not two integers ≥ 2 joined by 'x'.
WSM_SENSING_EXPORT void parse_pattern_size(std::string_view text, PatternSpec& spec);

struct PatternDetectParams {
  /// Largest half side of the corner refinement window, pixels (cv::cornerSubPix); smaller on
  /// small boards (0.4 of the corner spacing).
  int refine_window_px = 5;
  /// ChArUco: fewest corners a view must show to be used (a homography needs 4; fewer than 6
  /// give poor poses).
  int min_charuco_corners = 6;
};

/// The pattern's corners found in one image.
struct PatternDetection {
  bool found = false;
  std::vector<Eigen::Vector2d> image_points;  ///< pixels, (0, 0) = centre of the top-left pixel
  std::vector<int> ids;                       ///< corner id of each image point (see object_points)
  std::string reason;                         ///< why not found; empty when found
};

/// Finds the pattern's inner corners with sub-pixel accuracy. Grey or RGB input. A
/// chessboard is found only when all its corners are seen (OpenCV's sector-based detector,
/// with the classic detector + cornerSubPix as fallback); its corner order is made to start
/// at the corner whose outer square is black (see PatternSpec), since a detector may return a
/// board seen upside down in either order. Throws std::invalid_argument for an
/// empty image or an invalid spec; an image without the pattern gives found = false and a reason.
[[nodiscard]] WSM_SENSING_EXPORT PatternDetection detect_pattern(const core::ImageU8& image, const PatternSpec& spec,
                                                                 const PatternDetectParams& params = {});

}  // namespace wsm::sensing
