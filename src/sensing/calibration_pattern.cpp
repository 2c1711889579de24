// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/sensing/calibration_pattern.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace wsm::sensing {

std::string_view to_string(PatternKind kind) {
  switch (kind) {
    case PatternKind::chessboard: return "chessboard";
    case PatternKind::charuco: return "charuco";
  }
  return "unknown";
}

void PatternSpec::validate(const char* where) const {
  const auto fail = [where](const std::string& what) {
    throw std::invalid_argument(std::string("[") + where + "] pattern: " + what);
  };
  if (cols < 2 || rows < 2) {
    fail("inner corners " + std::to_string(cols) + "x" + std::to_string(rows) + " must be at least 2x2");
  }
  if (!std::isfinite(square_m) || square_m <= 0) fail("square size must be finite and > 0 metres");
  if (kind == PatternKind::charuco) {
    if (!std::isfinite(marker_m) || marker_m <= 0 || marker_m >= square_m) {
      fail("marker size must be > 0 and smaller than the square");
    }
    if (dictionary < 0 || dictionary > cv::aruco::DICT_ARUCO_ORIGINAL) {
      fail("dictionary " + std::to_string(dictionary) + " is not one of OpenCV's predefined ArUco dictionaries (0 ... 16)");
    }
  }
}

std::vector<Eigen::Vector3d> PatternSpec::object_points() const {
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<std::size_t>(cols * rows));
  const double offset = kind == PatternKind::charuco ? square_m : 0.0;
  for (int j = 0; j < rows; ++j) {
    for (int i = 0; i < cols; ++i) points.emplace_back(offset + i * square_m, offset + j * square_m, 0.0);
  }
  return points;
}

void parse_pattern_size(std::string_view text, PatternSpec& spec) {
  const auto bad = [&text] {
    return std::invalid_argument("pattern size '" + std::string(text) +
                                 "': give the inner corners per row and column as WxH, e.g. 9x6");
  };
  const auto x = text.find_first_of("xX");
  if (x == std::string_view::npos) throw bad();
  int cols = 0, rows = 0;
  const auto a = std::from_chars(text.data(), text.data() + x, cols);
  const auto b = std::from_chars(text.data() + x + 1, text.data() + text.size(), rows);
  if (a.ec != std::errc{} || a.ptr != text.data() + x || b.ec != std::errc{} || b.ptr != text.data() + text.size() ||
      cols < 2 || rows < 2) {
    throw bad();
  }
  spec.cols = cols;
  spec.rows = rows;
}

namespace {

cv::Mat grey_of(const core::ImageU8& image) {
  if (image.empty()) throw std::invalid_argument("[wsm::detect_pattern] the image is empty");
  if (image.channels != 1 && image.channels != 3) {
    throw std::invalid_argument("[wsm::detect_pattern] the image must be grey or RGB, not " +
                                std::to_string(image.channels) + " channels");
  }
  const cv::Mat view(image.height, image.width, image.channels == 1 ? CV_8UC1 : CV_8UC3,
                     const_cast<std::uint8_t*>(image.data.data()));
  cv::Mat grey;
  if (image.channels == 3) cv::cvtColor(view, grey, cv::COLOR_RGB2GRAY);
  else grey = view.clone();
  return grey;
}

// Mean grey level inside a small disc around a board point, mapped through the homography.
double grey_at(const cv::Mat& grey, const cv::Mat& H, double x, double y) {
  std::vector<cv::Point2d> in{{x, y}}, out;
  cv::perspectiveTransform(in, out, H);
  const int u = static_cast<int>(std::lround(out[0].x)), v = static_cast<int>(std::lround(out[0].y));
  double sum = 0;
  int n = 0;
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      const int uu = u + du, vv = v + dv;
      if (uu < 0 || vv < 0 || uu >= grey.cols || vv >= grey.rows) continue;
      sum += grey.at<std::uint8_t>(vv, uu);
      ++n;
    }
  }
  return n > 0 ? sum / n : std::nan("");
}

// The detector may return a board seen upside down with its corners in either order. With
// (cols + rows) odd the two outer end squares differ in colour; the first corner's is black
// by PatternSpec's convention, so reverse the order when it is the brighter one.
void make_order_canonical(const cv::Mat& grey, const PatternSpec& spec, std::vector<cv::Point2f>& corners) {
  if ((spec.cols + spec.rows) % 2 == 0) return;
  std::vector<cv::Point2f> board;
  for (int j = 0; j < spec.rows; ++j) {
    for (int i = 0; i < spec.cols; ++i) board.emplace_back(static_cast<float>(i), static_cast<float>(j));
  }
  const cv::Mat H = cv::findHomography(board, corners);
  if (H.empty()) return;
  const double first = grey_at(grey, H, -0.5, -0.5);
  const double last = grey_at(grey, H, spec.cols - 0.5, spec.rows - 0.5);
  if (std::isfinite(first) && std::isfinite(last) && first > last) std::reverse(corners.begin(), corners.end());
}

// cornerSubPix's half window: at most 0.4 of the spacing of neighbouring corners, so that the
// window never reaches the next corner (which biases the refinement on small, distant boards).
int refine_window(const std::vector<cv::Point2f>& corners, const PatternSpec& spec, int max_half) {
  double spacing = 1e9;
  for (int j = 0; j < spec.rows; ++j) {
    for (int i = 0; i < spec.cols; ++i) {
      const auto& p = corners[static_cast<std::size_t>(j * spec.cols + i)];
      if (i + 1 < spec.cols) spacing = std::min(spacing, cv::norm(p - corners[static_cast<std::size_t>(j * spec.cols + i + 1)]));
      if (j + 1 < spec.rows) spacing = std::min(spacing, cv::norm(p - corners[static_cast<std::size_t>((j + 1) * spec.cols + i)]));
    }
  }
  return std::clamp(static_cast<int>(0.4 * spacing), 2, max_half);
}

PatternDetection detect_chessboard(const cv::Mat& grey, const PatternSpec& spec, const PatternDetectParams& params) {
  PatternDetection det;
  const cv::Size size(spec.cols, spec.rows);
  std::vector<cv::Point2f> corners;
  // The classic detector with cornerSubPix first: on rendered boards its corners lie closer to
  // the truth (calibration rms 0.06 vs 0.10 px for the sector-based detector); the
  // sector-based detector, more robust to blur and clutter, is the fallback.
  bool found = cv::findChessboardCorners(grey, size, corners, cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE);
  found = found && corners.size() == static_cast<std::size_t>(spec.cols * spec.rows);
  if (found) {
    const int w = refine_window(corners, spec, params.refine_window_px);
    cv::cornerSubPix(grey, corners, cv::Size(w, w), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 100, 1e-4));
  } else {
    found = cv::findChessboardCornersSB(grey, size, corners,
                                        cv::CALIB_CB_NORMALIZE_IMAGE | cv::CALIB_CB_EXHAUSTIVE | cv::CALIB_CB_ACCURACY);
  }
  if (!found || corners.size() != static_cast<std::size_t>(spec.cols * spec.rows)) {
    det.reason = "no " + std::to_string(spec.cols) + "x" + std::to_string(spec.rows) +
                 " chessboard found (all inner corners must be in the image; check --pattern)";
    return det;
  }
  make_order_canonical(grey, spec, corners);
  det.found = true;
  for (std::size_t k = 0; k < corners.size(); ++k) {
    det.image_points.emplace_back(corners[k].x, corners[k].y);
    det.ids.push_back(static_cast<int>(k));
  }
  return det;
}

PatternDetection detect_charuco(const cv::Mat& grey, const PatternSpec& spec, const PatternDetectParams& params) {
  PatternDetection det;
  const auto dict = cv::aruco::getPredefinedDictionary(spec.dictionary);
  const auto board = cv::aruco::CharucoBoard::create(spec.cols + 1, spec.rows + 1, static_cast<float>(spec.square_m),
                                                     static_cast<float>(spec.marker_m), dict);
  std::vector<int> marker_ids;
  std::vector<std::vector<cv::Point2f>> marker_corners;
  cv::aruco::detectMarkers(grey, board->dictionary, marker_corners, marker_ids);
  if (marker_ids.empty()) {
    det.reason = "no ArUco markers of dictionary " + std::to_string(spec.dictionary) + " found";
    return det;
  }
  std::vector<cv::Point2f> corners;
  std::vector<int> ids;
  cv::aruco::interpolateCornersCharuco(marker_corners, marker_ids, grey, board, corners, ids);
  if (static_cast<int>(ids.size()) >= params.min_charuco_corners) {
    // Refine the interpolated corners once more on the image: OpenCV 4.6 returns them shifted
    // by (+0.5, +0.5) px (its refinement converts to and from a corner-origin convention only
    // halfway; opencv/opencv#25539), which would bias every pose and intrinsic. cornerSubPix
    // from there converges to the true saddle point whichever release produced the start.
    double spacing = 1e9;
    for (std::size_t a = 0; a < corners.size(); ++a) {
      for (std::size_t b = a + 1; b < corners.size(); ++b) spacing = std::min(spacing, cv::norm(corners[a] - corners[b]));
    }
    // The window stays inside the white border between the corner and the markers beside it.
    const double border = (spec.square_m - spec.marker_m) / (2 * spec.square_m);
    const int w = std::clamp(static_cast<int>(std::min(0.4, border + 0.1) * spacing), 2, params.refine_window_px);
    cv::cornerSubPix(grey, corners, cv::Size(w, w), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 100, 1e-4));
  }
  if (static_cast<int>(ids.size()) < params.min_charuco_corners) {
    det.reason = std::to_string(ids.size()) + " ChArUco corners found, fewer than " +
                 std::to_string(params.min_charuco_corners);
    return det;
  }
  det.found = true;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    det.image_points.emplace_back(corners[k].x, corners[k].y);
    det.ids.push_back(ids[k]);
  }
  return det;
}

}  // namespace

PatternDetection detect_pattern(const core::ImageU8& image, const PatternSpec& spec,
                                const PatternDetectParams& params) {
  spec.validate("wsm::detect_pattern");
  if (params.refine_window_px < 1 || params.min_charuco_corners < 4) {
    throw std::invalid_argument("[wsm::detect_pattern] refine_window_px must be >= 1 and min_charuco_corners >= 4");
  }
  const cv::Mat grey = grey_of(image);
  return spec.kind == PatternKind::charuco ? detect_charuco(grey, spec, params) : detect_chessboard(grey, spec, params);
}

}  // namespace wsm::sensing
