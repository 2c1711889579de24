// SPDX-License-Identifier: BSD-3-Clause
// Calibration targets against analytic truth and an independent implementation: the corners
// OpenCV's detector finds in the rendered images against the true corners projected by OpenCV's
// own camera model (cv::projectPoints with the truth distortion), so the render's pixel
// conventions, the lens model and its inversion are checked end to end.
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "support/test_support.h"
#include "wsm/sim/calibration_target.h"

namespace wsm::sim {
namespace {

// The data sets' camera (wsm sim --calibration): 640 x 480, not centred, fx != fy.
const core::PinholeCamera kCam{525 * 1.02, 525, 322.3, 237.9, 640, 480, 0.05, 20.0};
const LensDistortion kWebcam{-0.12, 0.08, 0.0008, -0.0005, 0};

cv::Mat camera_matrix(const core::PinholeCamera& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
}
cv::Mat dist_coeffs(const LensDistortion& d) {
  return (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
}

// The truth: board corners projected by OpenCV's model at the true pose.
std::vector<cv::Point2f> truth_pixels(const ChessboardSpec& spec, const core::PinholeCamera& cam,
                                      const LensDistortion& d, const core::Pose& T_board_camera) {
  std::vector<cv::Point3f> object;
  for (const auto& p : chessboard_corners(spec))
    object.emplace_back(float(p.x()), float(p.y()), float(p.z()));
  const core::Pose T_camera_board = T_board_camera.inverse();
  cv::Mat R(3, 3, CV_64F), rvec, tvec;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R.at<double>(i, j) = T_camera_board.linear()(i, j);
  }
  const Eigen::Vector3d t = T_camera_board.translation();
  cv::Rodrigues(R, rvec);
  tvec = (cv::Mat_<double>(3, 1) << t.x(), t.y(), t.z());
  std::vector<cv::Point2f> pixels;
  cv::projectPoints(object, rvec, tvec, camera_matrix(cam), dist_coeffs(d), pixels);
  return pixels;
}

// cv::findChessboardCorners + cornerSubPix, as a calibration would run them; empty when not found.
std::vector<cv::Point2f> detect(const core::ImageU8& img, const ChessboardSpec& spec) {
  cv::Mat grey(img.height, img.width, CV_8UC1);
  for (int v = 0; v < img.height; ++v) {
    for (int u = 0; u < img.width; ++u) grey.at<std::uint8_t>(v, u) = img.at(u, v, 0);
  }
  std::vector<cv::Point2f> corners;
  if (!cv::findChessboardCorners(grey, cv::Size(spec.inner_cols, spec.inner_rows), corners,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    return {};
  }
  cv::cornerSubPix(grey, corners, cv::Size(5, 5), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  return corners;
}

struct CornerErrors {
  double mean_px = 0, max_px = 0;
  Eigen::Vector2d bias_px =
      Eigen::Vector2d::Zero();  // mean signed error: a convention error shows here
  int views = 0, found = 0;
};

// Renders the views and compares detected with true corners, index by index (so the corner
// order is checked too).
CornerErrors corner_errors(render::Renderer& r, const ChessboardSpec& spec, const LensDistortion& d,
                           const std::vector<core::Pose>& views, const ImageNoise& noise,
                           std::uint64_t seed) {
  const core::Mesh plate = make_chessboard_plate(spec);
  Random rng(seed);
  CornerErrors e;
  double sum = 0;
  int n = 0;
  for (const core::Pose& T : views) {
    ++e.views;
    const core::ImageU8 img = render_board_view(r, plate, kCam, d, T, noise, rng);
    EXPECT_EQ(img.width, kCam.width);
    EXPECT_EQ(img.height, kCam.height);
    EXPECT_EQ(img.channels, 3);
    const std::vector<cv::Point2f> found = detect(img, spec);
    if (found.empty()) continue;
    ++e.found;
    const std::vector<cv::Point2f> truth = truth_pixels(spec, kCam, d, T);
    EXPECT_EQ(found.size(), truth.size());
    for (std::size_t i = 0; i < std::min(found.size(), truth.size()); ++i) {
      const double err = std::hypot(found[i].x - truth[i].x, found[i].y - truth[i].y);
      e.bias_px += Eigen::Vector2d(found[i].x - truth[i].x, found[i].y - truth[i].y);
      sum += err;
      ++n;
      e.max_px = std::max(e.max_px, err);
    }
  }
  e.mean_px = n > 0 ? sum / n : std::numeric_limits<double>::infinity();
  if (n > 0) e.bias_px /= n;
  return e;
}

TEST(ChessboardCorners, OpenCvObjectPointsRowByRow) {
  const ChessboardSpec spec{.inner_cols = 9, .inner_rows = 6, .square_m = 0.03};
  const auto c = chessboard_corners(spec);
  ASSERT_EQ(c.size(), 54u);
  EXPECT_TRUE(c[0].isApprox(Eigen::Vector3d::Zero()));
  EXPECT_TRUE(c[8].isApprox(Eigen::Vector3d(0.24, 0, 0)));  // end of the first row: i = 8
  EXPECT_TRUE(c[9].isApprox(Eigen::Vector3d(0, 0.03, 0)));  // second row: j = 1
  EXPECT_TRUE(c[53].isApprox(Eigen::Vector3d(0.24, 0.15, 0)));
}

TEST(ChessboardPlate, FaceSpansSquaresAndMargin) {
  const ChessboardSpec spec{.inner_cols = 9,
                            .inner_rows = 6,
                            .square_m = 0.03,
                            .margin_squares = 1,
                            .thickness_m = 0.005};
  const core::Mesh m = make_chessboard_plate(spec, 40);
  EXPECT_NO_THROW(m.check_consistent("test"));
  ASSERT_TRUE(m.has_texture());
  // 10 x 7 squares plus one square of margin each side: x in [-2s, 10s], y in [-2s, 7s].
  const core::Bounds3 b = m.bounds();
  EXPECT_NEAR(b.min.x(), -0.06, 1e-6);
  EXPECT_NEAR(b.max.x(), 0.30, 1e-6);
  EXPECT_NEAR(b.min.y(), -0.06, 1e-6);
  EXPECT_NEAR(b.max.y(), 0.21, 1e-6);
  EXPECT_NEAR(b.min.z(), 0, 1e-9);
  EXPECT_NEAR(b.max.z(), 0.005, 1e-6);
  // 12 x 9 squares of 40 texels, and the plain strip.
  EXPECT_EQ(m.texture.height, 9 * 40);
  EXPECT_GE(m.texture.width, 12 * 40);
  // The top-left square (texels 40 ... 79) is black, its right neighbour white, the margin white.
  EXPECT_LT(m.texture.at(60, 60, 0), 50);
  EXPECT_GT(m.texture.at(100, 60, 0), 200);
  EXPECT_GT(m.texture.at(20, 20, 0), 200);
  EXPECT_THROW_WITH(make_chessboard_plate(spec, 2), std::invalid_argument, "px_per_square");
  EXPECT_THROW_WITH(make_chessboard_plate({.inner_cols = 2}), std::invalid_argument, "must be 3");
  EXPECT_THROW_WITH(chessboard_corners({.square_m = std::nan("")}), std::invalid_argument,
                    "square_m");
}

TEST(LensDistortion, MatchesOpenCvAndInverts) {
  // The forward model against cv::projectPoints (an independent implementation), the inverse
  // against the forward model, over the whole image's field of view.
  std::vector<cv::Point3f> pts;
  for (double y = -0.5; y <= 0.5; y += 0.1) {
    for (double x = -0.65; x <= 0.65; x += 0.13) pts.emplace_back(float(x), float(y), 1.0f);
  }
  std::vector<cv::Point2f> cv_px;
  cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), camera_matrix(kCam),
                    dist_coeffs(kWebcam), cv_px);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const Eigen::Vector3d p(pts[i].x, pts[i].y, pts[i].z);
    const auto px = project(DistortedCamera{kCam, kWebcam}, p);
    ASSERT_TRUE(px);
    EXPECT_NEAR(px->x(), cv_px[i].x, 1e-3);  // float output of OpenCV
    EXPECT_NEAR(px->y(), cv_px[i].y, 1e-3);
    const Eigen::Vector2d xy(p.x(), p.y());
    const auto back = undistort(kWebcam, distort(kWebcam, xy));
    ASSERT_TRUE(back);
    EXPECT_LT((*back - xy).norm(), 1e-12);
  }
  // Strong barrel distortion folds over at r² = 1 / (3·0.3) (slope 1 − 0.9 r² = 0): beyond the
  // fold no unique ray exists.
  const LensDistortion barrel{-0.3, 0, 0, 0, 0};
  EXPECT_TRUE(undistort(barrel, distort(barrel, Eigen::Vector2d(0.9, 0))));
  EXPECT_FALSE(undistort(
      barrel, Eigen::Vector2d(0.8, 0)));  // above the fold's peak 1.054·(1 − 0.333) = 0.703
  EXPECT_THROW_WITH(undistort({.k1 = std::nan("")}, Eigen::Vector2d(0, 0)), std::invalid_argument,
                    "finite");
}

TEST(CalibrationViews, CornersInsideDistancesTiltsInRange) {
  const ChessboardSpec spec;
  const CalibrationViewParams p{.count = 40, .seed = 3};
  const auto views = calibration_views(spec, kCam, kWebcam, p);
  ASSERT_EQ(views.size(), 40u);
  const Eigen::Vector3d centre(0.12, 0.075, 0);  // middle of the 9 x 6 inner corners
  double max_tilt = 0, max_roll = 0;
  Eigen::Vector3d axis_sum = Eigen::Vector3d::Zero();
  for (const core::Pose& T : views) {
    EXPECT_TRUE(core::is_rigid(T, 1e-9));
    const double d = (T.translation() - centre).norm();
    EXPECT_GE(d, p.min_distance_m - 1e-12);
    EXPECT_LE(d, p.max_distance_m + 1e-12);
    const double tilt =
        std::acos(std::clamp(T.linear()(2, 2), -1.0, 1.0));  // optical axis vs board z
    EXPECT_LE(tilt, p.max_tilt_rad + 1e-9);
    EXPECT_GE(tilt, 0.3 * p.max_tilt_rad - 1e-9);
    max_tilt = std::max(max_tilt, tilt);
    // Roll: the camera's x axis against the board's x, measured in the board plane.
    const Eigen::Vector3d x = T.linear().col(0);
    max_roll = std::max(max_roll, std::abs(std::atan2(x.y(), x.x())));
    axis_sum += T.linear().col(2);
    EXPECT_LT(T.translation().z(), 0);  // in front of the printed face
    for (const cv::Point2f& px : truth_pixels(spec, kCam, kWebcam, T)) {
      EXPECT_GE(px.x, -0.5 + p.min_margin_px - 1e-3);
      EXPECT_GE(px.y, -0.5 + p.min_margin_px - 1e-3);
      EXPECT_LE(px.x, kCam.width - 0.5 - p.min_margin_px + 1e-3);
      EXPECT_LE(px.y, kCam.height - 0.5 - p.min_margin_px + 1e-3);
    }
  }
  // Rotation-rich: tilts reach most of the range, the tilt directions spread around (their
  // optical axes average out toward the board normal), and rolls are used.
  EXPECT_GT(max_tilt, 0.85 * p.max_tilt_rad);
  EXPECT_GT(max_roll, 0.3);
  EXPECT_LT(std::hypot(axis_sum.x(), axis_sum.y()) / 40, 0.15);
}

TEST(CalibrationViews, SeededAndReproducible) {
  const ChessboardSpec spec;
  const auto a = calibration_views(spec, kCam, kWebcam, {.count = 5, .seed = 7});
  const auto b = calibration_views(spec, kCam, kWebcam, {.count = 5, .seed = 7});
  const auto c = calibration_views(spec, kCam, kWebcam, {.count = 5, .seed = 8});
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_TRUE(a[i].isApprox(b[i], 0));
    EXPECT_GT(core::translation_error_m(a[i], c[i]), 1e-3);
  }
}

TEST(CalibrationViews, BadInputsSayWhatToDo) {
  const ChessboardSpec spec;
  EXPECT_THROW_WITH(calibration_views(spec, kCam, {}, {.count = 0}), std::invalid_argument,
                    "count=0");
  // 30 cm squares: the 3 x 2.1 m board spans 1600 px at 1 m; it needs about 5.4 m.
  EXPECT_THROW_WITH(calibration_views({.square_m = 0.3}, kCam, {}, {}), std::invalid_argument,
                    "raise max_distance_m above");
  EXPECT_THROW_WITH(calibration_views(spec, kCam, {}, {.min_distance_m = std::nan("")}),
                    std::invalid_argument, "min_distance_m");
  EXPECT_THROW_WITH(
      calibration_views(spec, kCam, {}, {.min_distance_m = 1.0, .max_distance_m = 0.5}),
      std::invalid_argument, "must be >= min_distance_m");
  EXPECT_THROW_WITH(calibration_views(spec, kCam, {}, {.max_tilt_rad = INFINITY}),
                    std::invalid_argument, "max_tilt_rad");
  EXPECT_THROW_WITH(calibration_views(spec, kCam, {.k2 = std::nan("")}, {}), std::invalid_argument,
                    "finite");
  core::PinholeCamera bad = kCam;
  bad.fx = 0;
  EXPECT_THROW(calibration_views(spec, bad, {}, {}), std::invalid_argument);
  // A rig whose second camera looks the other way: each camera alone could see the board, but no
  // pose shows it to both; rejected draws end in a clear error rather than a hang.
  const RigCamera rig[2] = {
      {{kCam, {}}, core::Pose::Identity()},
      {{kCam, {}}, core::Pose(Eigen::AngleAxisd(std::numbers::pi, Eigen::Vector3d::UnitY()))}};
  EXPECT_THROW_WITH(calibration_views(spec, rig, {}), std::invalid_argument, "see a common region");
}

// cornerSubPix itself is off by up to ~0.08 px depending on where a corner falls within its pixel
// (measured on analytically box-filtered boards as well): the per-corner bounds are the issue's,
// and the mean signed error (0.002 px measured) is where a half-pixel or lens-model mistake would
// show.
TEST(RenderBoardView, DetectedCornersMatchTruthWithoutDistortion) {
  render::Renderer r;
  const ChessboardSpec spec;
  auto views = calibration_views(spec, kCam, {}, {.count = 8, .seed = 11});
  // Upside down (roll 2.5 rad): the 10 x 7 squares' colouring fixes the order at any roll.
  core::Pose flipped = core::Pose::Identity();
  flipped.linear() = Eigen::AngleAxisd(2.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  flipped.translation() = Eigen::Vector3d(0.12, 0.075, 0) - 0.7 * flipped.linear().col(2);
  views.push_back(flipped);
  const CornerErrors e = corner_errors(r, spec, {}, views, {}, 5);
  RecordProperty("mean_px", std::to_string(e.mean_px));
  RecordProperty("max_px", std::to_string(e.max_px));
  EXPECT_EQ(e.found, e.views);
  EXPECT_LT(e.mean_px, 0.1);
  EXPECT_LT(e.max_px, 0.3);
  EXPECT_LT(e.bias_px.norm(), 0.02);
}

TEST(RenderBoardView, DetectedCornersMatchProjectPointsWithDistortion) {
  render::Renderer r;
  const ChessboardSpec spec;
  const auto views = calibration_views(spec, kCam, kWebcam, {.count = 8, .seed = 12});
  const CornerErrors e = corner_errors(r, spec, kWebcam, views, {}, 6);
  RecordProperty("mean_px", std::to_string(e.mean_px));
  RecordProperty("max_px", std::to_string(e.max_px));
  EXPECT_EQ(e.found, e.views);
  EXPECT_LT(e.mean_px, 0.1);
  EXPECT_LT(e.max_px, 0.3);
  EXPECT_LT(e.bias_px.norm(), 0.02);
}

// Detector-free: on a board facing the camera the grey levels across an edge integrate to its
// position. A pixel spanning [u − ½, u + ½] sees the fraction clamp(u + ½ − e, 0, 1) of the right
// side of a step at e, so over pixels u0 ... u1 around it, Σ (g − g(u0)) / (g(u1) − g(u0)) =
// u1 + ½ − e; any symmetric blur (the texture filter, the box filter) keeps the sum. The span is
// ±4 px, where the renderer's shading changes the levels by far less than one grey level, and the
// blur (texels of 2/3 px, the pixel's box) stays inside it. Expected e: the edge's board
// coordinate through the pinhole model, u = fx·(x − t_x)/z + cx with (0, 0) the top-left pixel's
// centre.
TEST(RenderBoardView, EdgesIntegrateToTheirProjectedPosition) {
  render::Renderer r;
  const ChessboardSpec spec;
  const core::Mesh plate = make_chessboard_plate(spec);
  const double s = spec.square_m, z = 0.6;
  core::Pose T = core::Pose::Identity();
  T.translation() = Eigen::Vector3d(0.1234, 0.0771, -z);  // edges at arbitrary sub-pixel phases
  Random rng(1);
  const core::ImageU8 img =
      render_board_view(r, plate, kCam, {}, T, {.supersample = 3, .sigma_grey = 0}, rng);
  const double tx = T.translation().x(), ty = T.translation().y();
  auto col = [&](double x) { return kCam.fx * (x - tx) / z + kCam.cx; };
  auto row = [&](double y) { return kCam.fy * (y - ty) / z + kCam.cy; };
  // The edge's position from the levels along a line of pixels, g(k) for k in [k0, k0 + 8].
  auto integrate = [](auto&& g, int k0) {
    const double l0 = g(k0), l1 = g(k0 + 8);
    EXPECT_GT(std::abs(l1 - l0), 100);
    double sum = 0;
    for (int k = k0; k <= k0 + 8; ++k) sum += (g(k) - l0) / (l1 - l0);
    return k0 + 8 + 0.5 - sum;
  };
  double worst = 0, shift_sum = 0, growth_sum = 0;
  int edges = 0;
  for (int b = 0; b <= spec.inner_rows;
       ++b) {  // vertical edges x = i·s, along square row b's middle
    const int v = static_cast<int>(std::lround(row((b - 0.5) * s)));
    for (int i = 0; i < spec.inner_cols; ++i) {
      const double e = col(i * s);
      const double found = integrate([&](int u) { return double(img.at(u, v, 0)); },
                                     static_cast<int>(std::floor(e)) - 4);
      worst = std::max(worst, std::abs(found - e));
      shift_sum += found - e;
      growth_sum +=
          (found - e) * ((i + b) % 2 == 0 ? 1 : -1);  // > 0: black squares (a + b even) grow
      ++edges;
    }
  }
  for (int a = 0; a <= spec.inner_cols;
       ++a) {  // horizontal edges y = j·s, along square column a's middle
    const int u = static_cast<int>(std::lround(col((a - 0.5) * s)));
    for (int j = 0; j < spec.inner_rows; ++j) {
      const double e = row(j * s);
      const double found = integrate([&](int v) { return double(img.at(u, v, 0)); },
                                     static_cast<int>(std::floor(e)) - 4);
      worst = std::max(worst, std::abs(found - e));
      shift_sum += found - e;
      growth_sum += (found - e) * ((a + j) % 2 == 0 ? 1 : -1);
      ++edges;
    }
  }
  RecordProperty("worst_edge_px", std::to_string(worst));
  RecordProperty("mean_edge_shift_px", std::to_string(shift_sum / edges));
  RecordProperty("mean_edge_growth_px", std::to_string(growth_sum / edges));
  EXPECT_EQ(edges, 7 * 9 + 10 * 6);
  // 8-bit levels: every pixel's rounding (≤ 0.5 of ~210 levels) moves e by up to 0.0025 px, and
  // the shading's slow change rounds the plateaus up or down in steps: up to ~0.02 px in all.
  // A convention error would show in the means: a shift of all edges (a half-pixel offset) or
  // squares of one colour grown at the other's expense.
  EXPECT_LT(worst, 0.03);
  EXPECT_LT(std::abs(shift_sum / edges), 0.005);
  EXPECT_LT(std::abs(growth_sum / edges), 0.005);
}

TEST(RenderBoardView, NoiseIsGaussianWithTheGivenSigma) {
  // Two renders of one view that differ only in the noise draw: their difference has variance
  // 2σ² (away from clamping: the board's grey levels lie in 17 ... 200).
  render::Renderer r;
  const ChessboardSpec spec;
  const core::Mesh plate = make_chessboard_plate(spec);
  const core::Pose T = calibration_views(spec, kCam, {}, {.count = 1}).front();
  Random rng(1);
  const auto a = render_board_view(r, plate, kCam, {}, T, {.sigma_grey = 4}, rng);
  const auto b = render_board_view(r, plate, kCam, {}, T, {.sigma_grey = 4}, rng);
  const auto c = render_board_view(r, plate, kCam, {}, T, {.sigma_grey = 0}, rng);
  const auto d = render_board_view(r, plate, kCam, {}, T, {.sigma_grey = 0}, rng);
  EXPECT_EQ(c.data, d.data);  // noise-free renders are deterministic
  double sum = 0, sum2 = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.pixel_count(); ++i) {
    EXPECT_EQ(a.data[3 * i], a.data[3 * i + 2]);  // grey
    if (c.data[3 * i] < 20 || c.data[3 * i] > 235) continue;
    const double diff = double(a.data[3 * i]) - double(b.data[3 * i]);
    sum += diff;
    sum2 += diff * diff;
    ++n;
  }
  ASSERT_GT(n, 100000u);
  const double var = sum2 / double(n) - (sum / double(n)) * (sum / double(n));
  // 2·16 plus the rounding of both images (2 · 1/12).
  EXPECT_NEAR(var, 32 + 1.0 / 6, 1.0);
}

TEST(RenderBoardView, BadInputsThrow) {
  render::Renderer r;
  const ChessboardSpec spec;
  const core::Mesh plate = make_chessboard_plate(spec);
  const core::Pose T = calibration_views(spec, kCam, {}, {.count = 1}).front();
  Random rng(1);
  EXPECT_THROW_WITH(render_board_view(r, core::Mesh{}, kCam, {}, T, {}, rng), std::invalid_argument,
                    "empty");
  EXPECT_THROW_WITH(render_board_view(r, plate, kCam, {}, T, {.supersample = 0}, rng),
                    std::invalid_argument, "supersample");
  EXPECT_THROW_WITH(render_board_view(r, plate, kCam, {}, T, {.sigma_grey = std::nan("")}, rng),
                    std::invalid_argument, "sigma_grey");
  EXPECT_THROW_WITH(render_board_view(r, plate, kCam, {.p1 = INFINITY}, T, {}, rng),
                    std::invalid_argument, "finite");
  core::Pose bad = T;
  bad.translation().x() = std::nan("");
  EXPECT_THROW_WITH(render_board_view(r, plate, kCam, {}, bad, {}, rng), std::invalid_argument,
                    "rigid");
  // A lens that folds over inside the image cannot be rendered exactly.
  EXPECT_THROW_WITH(render_board_view(r, plate, kCam, {.k1 = -0.9}, T, {}, rng),
                    std::invalid_argument, "does not invert");
}

}  // namespace
}  // namespace wsm::sim
