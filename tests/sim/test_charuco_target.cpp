// SPDX-License-Identifier: BSD-3-Clause
// The ChArUco board against OpenCV's own: its corners are OpenCV's CharucoBoard object points,
// and OpenCV's marker detection + corner interpolation on rendered views finds the markers under
// their ids and the corners at their true projections (cv::projectPoints with the true lens),
// up to OpenCV 4.6's own half-pixel shift of interpolated ChArUco corners (opencv/opencv#25539:
// the refinement shifts its start by −½ px for cornerSubPix and the result back by +½ px, although
// both use pixel-centre coordinates; the chessboard detector has no such shift).
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "support/test_support.h"
#include "wsm/sim/charuco_target.h"

namespace wsm::sim {
namespace {

const core::PinholeCamera kCam{525 * 1.02, 525, 322.3, 237.9, 640, 480, 0.05, 20.0};
const LensDistortion kWebcam{-0.12, 0.08, 0.0008, -0.0005, 0};

cv::Ptr<cv::aruco::CharucoBoard> opencv_board(const CharucoSpec& s) {
  return cv::aruco::CharucoBoard::create(s.inner_cols + 1, s.inner_rows + 1, float(s.square_m),
                                         float(s.marker_m),
                                         cv::aruco::getPredefinedDictionary(s.dictionary));
}

cv::Mat grey_of(const core::ImageU8& img) {
  cv::Mat grey(img.height, img.width, CV_8UC1);
  for (int v = 0; v < img.height; ++v) {
    for (int u = 0; u < img.width; ++u) grey.at<std::uint8_t>(v, u) = img.at(u, v, 0);
  }
  return grey;
}

TEST(CharucoTarget, CornersAreOpenCvBoardObjectPoints) {
  const CharucoSpec spec{.inner_cols = 9, .inner_rows = 6, .square_m = 0.03, .marker_m = 0.022};
  const auto ours = charuco_corners(spec);
  const auto board = opencv_board(spec);
  ASSERT_EQ(ours.size(), board->chessboardCorners.size());
  for (std::size_t i = 0; i < ours.size(); ++i) {
    const cv::Point3f& p = board->chessboardCorners[i];
    EXPECT_NEAR(ours[i].x(), p.x, 1e-6);
    EXPECT_NEAR(ours[i].y(), p.y, 1e-6);
    EXPECT_NEAR(ours[i].z(), p.z, 1e-9);
  }
}

TEST(CharucoTarget, OpenCvFindsMarkersAndCornersAtTheirTrueProjections) {
  render::Renderer r;
  const CharucoSpec spec;
  const auto board = opencv_board(spec);
  const core::Mesh plate = make_charuco_plate(spec);
  const RigCamera rig[1] = {{{kCam, kWebcam}, core::Pose::Identity()}};
  // Within 0.75 m: farther, the 22 mm markers' cells shrink below 3 px and markers get lost.
  const auto views = calibration_views(
      spec, rig, {.count = 8, .min_distance_m = 0.4, .max_distance_m = 0.75, .seed = 21});
  const cv::Mat K = (cv::Mat_<double>(3, 3) << kCam.fx, 0, kCam.cx, 0, kCam.fy, kCam.cy, 0, 0, 1);
  const cv::Mat D =
      (cv::Mat_<double>(1, 5) << kWebcam.k1, kWebcam.k2, kWebcam.p1, kWebcam.p2, kWebcam.k3);
  const auto object = charuco_corners(spec);
  Random rng(2);
  std::vector<Eigen::Vector2d> errors;
  Eigen::Vector2d raw_shift = Eigen::Vector2d::Zero();  // OpenCV's result minus the refined one
  std::size_t raw_count = 0;
  for (const core::Pose& T : views) {
    const cv::Mat grey = grey_of(render_board_view(r, plate, kCam, kWebcam, T, {}, rng));
    std::vector<int> ids;
    std::vector<std::vector<cv::Point2f>> markers;
    cv::aruco::detectMarkers(grey, board->dictionary, markers, ids);
    const std::vector<int> unsorted_ids = ids;
    // (Nearly) every marker is seen, each under its own id: the board shows all of them.
    EXPECT_GE(ids.size(), board->ids.size() * 9 / 10);
    std::sort(ids.begin(), ids.end());
    EXPECT_EQ(std::adjacent_find(ids.begin(), ids.end()), ids.end());
    for (const int id : ids) EXPECT_TRUE(id >= 0 && id < static_cast<int>(board->ids.size())) << id;
    std::vector<cv::Point2f> corners;
    std::vector<int> corner_ids;
    cv::aruco::interpolateCornersCharuco(markers, unsorted_ids, grey, board, corners, corner_ids);
    EXPECT_GE(corner_ids.size(), object.size() * 8 / 10);
    // OpenCV's refinement stops at 0.1 px steps and leaves some corners near their homography
    // guess: refine again to 1e-4 px, with a window that stays off the markers (as OpenCV sizes
    // it: below the distance to the nearest marker corner), from its result minus the ½ px.
    for (cv::Point2f& c : corners) {
      double nearest = 1e9;
      for (const auto& m : markers) {
        for (const cv::Point2f& q : m) nearest = std::min(nearest, double(cv::norm(q - c)));
      }
      const int half = std::clamp(static_cast<int>(0.7 * nearest), 2, 5);
      std::vector<cv::Point2f> one{c - cv::Point2f(0.5f, 0.5f)};
      cv::cornerSubPix(
          grey, one, cv::Size(half, half), cv::Size(-1, -1),
          cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
      raw_shift += Eigen::Vector2d(c.x - one[0].x, c.y - one[0].y);
      ++raw_count;
      c = one[0];
    }
    // The truth: the corners with those ids projected by OpenCV's model at the true pose.
    std::vector<cv::Point3f> pts;
    for (const int id : corner_ids) {
      const Eigen::Vector3d& p = object[static_cast<std::size_t>(id)];
      pts.emplace_back(float(p.x()), float(p.y()), float(p.z()));
    }
    const core::Pose T_camera_board = T.inverse();
    cv::Mat R(3, 3, CV_64F), rvec;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) R.at<double>(a, b) = T_camera_board.linear()(a, b);
    }
    cv::Rodrigues(R, rvec);
    const Eigen::Vector3d t = T_camera_board.translation();
    std::vector<cv::Point2f> truth;
    cv::projectPoints(pts, rvec, cv::Vec3d(t.x(), t.y(), t.z()), K, D, truth);
    for (std::size_t i = 0; i < truth.size(); ++i)
      errors.emplace_back(corners[i].x - truth[i].x, corners[i].y - truth[i].y);
  }
  ASSERT_GT(errors.size(), 300u);
  // OpenCV 4.6's shift: (½, ½) up to its 0.1 px stopping accuracy (a release with the fix: 0).
  raw_shift /= double(raw_count);
  RecordProperty("opencv_shift_x_px", std::to_string(raw_shift.x()));
  RecordProperty("opencv_shift_y_px", std::to_string(raw_shift.y()));
  EXPECT_TRUE((raw_shift - Eigen::Vector2d(0.5, 0.5)).norm() < 0.1 || raw_shift.norm() < 0.1)
      << raw_shift.transpose();
  double sum = 0, worst = 0;
  Eigen::Vector2d bias = Eigen::Vector2d::Zero();
  for (const auto& e : errors) {
    sum += e.norm();
    worst = std::max(worst, e.norm());
    bias += e;
  }
  bias /= double(errors.size());
  RecordProperty("mean_px", std::to_string(sum / double(errors.size())));
  RecordProperty("max_px", std::to_string(worst));
  EXPECT_LT(sum / double(errors.size()), 0.1);
  EXPECT_LT(worst, 0.3);
  EXPECT_LT(bias.norm(), 0.02);
}

TEST(CharucoTarget, BadSpecsSayWhatToDo) {
  EXPECT_THROW_WITH(make_charuco_plate({.square_m = 0.03, .marker_m = 0.03}), std::invalid_argument,
                    "must be < square_m");
  // DICT_4X4_50 has 50 markers; 16 x 11 squares have 88 white ones.
  EXPECT_THROW_WITH(charuco_corners({.inner_cols = 15, .inner_rows = 10}), std::invalid_argument,
                    "larger dictionary");
  EXPECT_THROW_WITH(charuco_corners({.dictionary = 99}), std::invalid_argument, "dictionary=99");
  EXPECT_THROW_WITH(make_charuco_plate({}, 8), std::invalid_argument, "px_per_square");
  EXPECT_THROW_WITH(charuco_corners({.marker_m = std::nan("")}), std::invalid_argument, "marker_m");
}

}  // namespace
}  // namespace wsm::sim
