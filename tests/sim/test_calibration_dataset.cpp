// SPDX-License-Identifier: BSD-3-Clause
// The calibration data sets against the truth they are made from: OpenCV's calibration (an
// independent implementation) run on the written files recovers the cameras and poses given as
// parameters, within the bounds issue 12 sets for wsm's own calibration; truth.json holds those
// parameters; the depth images lie on the true board plane.
#include <opencv2/aruco/charuco.hpp>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <sstream>

#include "support/test_support.h"
#include "wsm/io/file_access.h"
#include "wsm/io/image_io.h"
#include "wsm/sim/calibration_dataset.h"

namespace wsm::sim {
namespace {

using nlohmann::json;

json read_truth(const std::filesystem::path& dir) {
  return json::parse(io::read_file(dir / "truth.json"));
}

core::Pose pose_of(const json& a) {
  core::Pose T = core::Pose::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c)
      T.matrix()(r, c) = a.at(static_cast<std::size_t>(4 * r + c)).get<double>();
  }
  return T;
}

// The truth file's camera equals the parameter it was written from.
void expect_camera(const json& j, const DistortedCamera& c) {
  EXPECT_EQ(j.at("fx").get<double>(), c.camera.fx);
  EXPECT_EQ(j.at("fy").get<double>(), c.camera.fy);
  EXPECT_EQ(j.at("cx").get<double>(), c.camera.cx);
  EXPECT_EQ(j.at("cy").get<double>(), c.camera.cy);
  EXPECT_EQ(j.at("width").get<int>(), c.camera.width);
  EXPECT_EQ(j.at("height").get<int>(), c.camera.height);
  EXPECT_EQ(j.at("distortion_model").get<std::string>(), "plumb_bob");
  const std::vector<double> d = j.at("distortion").get<std::vector<double>>();
  EXPECT_EQ(d, (std::vector<double>{c.distortion.k1, c.distortion.k2, c.distortion.p1,
                                    c.distortion.p2, c.distortion.k3}));
}

std::vector<cv::Point3f> board_points(const ChessboardSpec& spec) {
  std::vector<cv::Point3f> out;
  for (const auto& p : chessboard_corners(spec))
    out.emplace_back(float(p.x()), float(p.y()), float(p.z()));
  return out;
}

// Corners as a calibration finds them; empty when the board is not found.
std::vector<cv::Point2f> detect(const std::filesystem::path& file, const ChessboardSpec& spec,
                                int window) {
  const core::ImageU8 img = io::read_image(file);
  cv::Mat grey(img.height, img.width, CV_8UC1);
  for (int v = 0; v < img.height; ++v) {
    for (int u = 0; u < img.width; ++u) grey.at<std::uint8_t>(v, u) = img.at(u, v, 0);
  }
  std::vector<cv::Point2f> c;
  if (!cv::findChessboardCorners(grey, cv::Size(spec.inner_cols, spec.inner_rows), c,
                                 cv::CALIB_CB_ADAPTIVE_THRESH | cv::CALIB_CB_NORMALIZE_IMAGE)) {
    return {};
  }
  cv::cornerSubPix(grey, c, cv::Size(window, window), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 100, 1e-4));
  return c;
}

struct Calibration {
  cv::Mat K, dist;
  std::vector<cv::Mat> rvecs, tvecs;
  std::vector<std::size_t> used;  // views where the board was found
  double rms = 0;
};

Calibration calibrate(const std::vector<std::filesystem::path>& files, const ChessboardSpec& spec,
                      const core::PinholeCamera& size, int window = 5) {
  Calibration c;
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> image;
  for (std::size_t k = 0; k < files.size(); ++k) {
    auto corners = detect(files[k], spec, window);
    if (corners.empty()) continue;
    object.push_back(board_points(spec));
    image.push_back(std::move(corners));
    c.used.push_back(k);
  }
  if (object.size() >= 3) {
    c.rms = cv::calibrateCamera(object, image, cv::Size(size.width, size.height), c.K, c.dist,
                                c.rvecs, c.tvecs);
  }
  return c;
}

void expect_intrinsics_within(const Calibration& c, const core::PinholeCamera& truth,
                              double fraction) {
  ASSERT_FALSE(c.K.empty());
  EXPECT_NEAR(c.K.at<double>(0, 0), truth.fx, fraction * truth.fx);
  EXPECT_NEAR(c.K.at<double>(1, 1), truth.fy, fraction * truth.fy);
  EXPECT_NEAR(c.K.at<double>(0, 2), truth.cx, fraction * truth.fx);
  EXPECT_NEAR(c.K.at<double>(1, 2), truth.cy, fraction * truth.fy);
}

Eigen::Matrix3d eigen3(const cv::Mat& m) {
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) out(r, k) = m.at<double>(r, k);
  }
  return out;
}

core::Pose pose_from(const cv::Mat& R, const cv::Mat& t) {
  core::Pose T = core::Pose::Identity();
  T.linear() = eigen3(R);
  T.translation() = Eigen::Vector3d(t.at<double>(0), t.at<double>(1), t.at<double>(2));
  return T;
}

TEST(CalibrationDataset, CameraIntrinsicsRecoveredByOpenCv) {
  test::ScratchDir dir;
  render::Renderer r;
  CalibrationDatasetParams p;
  p.views = 12;
  p.seed = 4;
  const CalibrationDatasetInfo info = write_calibration_dataset(r, dir.path(), p);
  EXPECT_EQ(info.views, 12);
  EXPECT_EQ(info.files.size(), 13u);
  const json truth = read_truth(dir.path());
  EXPECT_EQ(truth.at("kind"), "camera");
  expect_camera(truth.at("camera"), p.camera);
  EXPECT_EQ(truth.at("pattern").at("inner_cols"), 9);
  EXPECT_EQ(truth.at("pattern").at("square_m"), 0.03);
  ASSERT_EQ(truth.at("T_board_camera").size(), 12u);
  // The poses are those of calibration_views with the same seed.
  const auto views =
      calibration_views(p.board, p.camera.camera, p.camera.distortion, {.count = 12, .seed = 4});
  std::vector<std::filesystem::path> files;
  for (std::size_t k = 0; k < 12; ++k) {
    EXPECT_TRUE(pose_of(truth.at("T_board_camera")[k]).isApprox(views[k], 1e-15));
    files.push_back(dir / truth.at("views")[k].get<std::string>());
  }
  const Calibration c = calibrate(files, p.board, p.camera.camera);
  EXPECT_EQ(c.used.size(), 12u);
  EXPECT_LT(c.rms, 0.1);                                // the detector's own error at noise σ = 2
  expect_intrinsics_within(c, p.camera.camera, 0.005);  // issue 12: within 0.5 %
  EXPECT_NEAR(c.dist.at<double>(0), p.camera.distortion.k1, 0.01);
  RecordProperty("fx_error_percent",
                 std::to_string(100 * (c.K.at<double>(0, 0) / p.camera.camera.fx - 1)));
  RecordProperty("fy_error_percent",
                 std::to_string(100 * (c.K.at<double>(1, 1) / p.camera.camera.fy - 1)));
  // Each image shows the board at its true pose: cv::solvePnP with the true camera finds it, to
  // a single view's precision (corners to ~0.05 px leave ~0.1° of tilt, 2 mm of camera position
  // at 1 m); a frame or ordering mistake would be off by centimetres.
  const cv::Mat K = (cv::Mat_<double>(3, 3) << p.camera.camera.fx, 0, p.camera.camera.cx, 0,
                     p.camera.camera.fy, p.camera.camera.cy, 0, 0, 1);
  const LensDistortion& ld = p.camera.distortion;
  const cv::Mat D = (cv::Mat_<double>(1, 5) << ld.k1, ld.k2, ld.p1, ld.p2, ld.k3);
  double worst_mm = 0, worst_deg = 0;
  for (std::size_t k = 0; k < files.size(); ++k) {
    const auto corners = detect(files[k], p.board, 5);
    ASSERT_FALSE(corners.empty());
    cv::Mat rvec, tvec, R;
    ASSERT_TRUE(cv::solvePnP(board_points(p.board), corners, K, D, rvec, tvec));
    cv::Rodrigues(rvec, R);
    const core::Pose found = pose_from(R, tvec).inverse();
    worst_mm = std::max(worst_mm, 1000 * core::translation_error_m(found, views[k]));
    worst_deg =
        std::max(worst_deg, core::rotation_error_rad(found, views[k]) * 180 / std::numbers::pi);
  }
  RecordProperty("pnp_worst_mm", std::to_string(worst_mm));
  RecordProperty("pnp_worst_deg", std::to_string(worst_deg));
  EXPECT_LT(worst_mm, 3.0);
  EXPECT_LT(worst_deg, 0.25);
}

TEST(CalibrationDataset, StereoBaselineRecoveredByOpenCv) {
  test::ScratchDir dir;
  render::Renderer r;
  CalibrationDatasetParams p;
  p.kind = CalibrationKind::stereo;
  p.views = 10;
  write_calibration_dataset(r, dir.path(), p);
  const json truth = read_truth(dir.path());
  expect_camera(truth.at("left_camera"), p.camera);
  expect_camera(truth.at("right_camera"), p.right_camera);
  EXPECT_TRUE(pose_of(truth.at("T_left_right")).isApprox(p.T_left_right, 1e-15));
  EXPECT_NEAR(truth.at("baseline_m").get<double>(),
              std::sqrt(0.12 * 0.12 + 0.001 * 0.001 + 0.002 * 0.002), 1e-12);
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> left, right;
  for (const auto& v : truth.at("views")) {
    auto a = detect(dir / v[0].get<std::string>(), p.board, 5),
         b = detect(dir / v[1].get<std::string>(), p.board, 5);
    if (a.empty() || b.empty()) continue;
    object.push_back(board_points(p.board));
    left.push_back(std::move(a));
    right.push_back(std::move(b));
  }
  ASSERT_EQ(object.size(), 10u);
  const cv::Size size(640, 480);
  cv::Mat K1, D1, K2, D2, R, t, E, F;
  std::vector<cv::Mat> rv, tv;
  cv::calibrateCamera(object, left, size, K1, D1, rv, tv);
  cv::calibrateCamera(object, right, size, K2, D2, rv, tv);
  cv::stereoCalibrate(object, left, right, K1, D1, K2, D2, size, R, t, E, F,
                      cv::CALIB_USE_INTRINSIC_GUESS);
  // OpenCV's (R, t) maps left-camera points to the right camera: T_right_left.
  const core::Pose T_left_right = pose_from(R, t).inverse();
  RecordProperty("baseline_error_mm",
                 std::to_string(1000 * (cv::norm(t) - truth.at("baseline_m").get<double>())));
  RecordProperty("rotation_error_deg",
                 std::to_string(core::rotation_error_rad(T_left_right, p.T_left_right) * 180 /
                                std::numbers::pi));
  EXPECT_NEAR(cv::norm(t), truth.at("baseline_m").get<double>(), 0.001);  // issue 12: within 1 mm
  EXPECT_LT(core::translation_error_m(T_left_right, p.T_left_right), 0.001);
  EXPECT_LT(core::rotation_error_rad(T_left_right, p.T_left_right), 0.1 * std::numbers::pi / 180);
}

TEST(CalibrationDataset, HandEyeRecoveredByOpenCvFromNoisyArmPoses) {
  test::ScratchDir dir;
  render::Renderer r;
  CalibrationDatasetParams p;
  p.kind = CalibrationKind::hand_eye;
  p.views = 12;
  write_calibration_dataset(r, dir.path(), p);
  const json truth = read_truth(dir.path());
  EXPECT_TRUE(pose_of(truth.at("T_gripper_camera")).isApprox(p.T_gripper_camera, 1e-15));
  EXPECT_TRUE(pose_of(truth.at("T_base_board")).isApprox(p.T_base_board, 1e-15));
  // arm_poses.txt: name x y z qx qy qz qw, the true T_base_gripper plus the kinematic noise.
  std::istringstream lines(io::read_file(dir / "arm_poses.txt"));
  std::vector<core::Pose> measured;
  std::vector<std::filesystem::path> files;
  std::string name;
  double x, y, z, qx, qy, qz, qw;
  double sq_t = 0;
  while (lines >> name >> x >> y >> z >> qx >> qy >> qz >> qw) {
    const std::size_t k = measured.size();
    ASSERT_LT(k, 12u);
    EXPECT_EQ(name, truth.at("views")[k].get<std::string>());
    EXPECT_NEAR(qx * qx + qy * qy + qz * qz + qw * qw, 1, 1e-9);
    EXPECT_GE(qw, 0);
    measured.push_back(
        core::make_pose(Eigen::Vector3d(x, y, z), Eigen::Quaterniond(qw, qx, qy, qz)));
    const core::Pose true_gripper = pose_of(truth.at("T_base_gripper")[k]);
    // The truth chain: base → board → camera → gripper.
    EXPECT_TRUE(true_gripper.isApprox(
        p.T_base_board * pose_of(truth.at("T_board_camera")[k]) * p.T_gripper_camera.inverse(),
        1e-12));
    sq_t += (measured.back().translation() - true_gripper.translation()).squaredNorm();
    EXPECT_LT(core::rotation_error_rad(measured.back(), true_gripper),
              5 * std::sqrt(3.0) * p.pose_noise_rad);
    files.push_back(dir / name);
  }
  ASSERT_EQ(measured.size(), 12u);
  // 3 axes of σ = 0.2 mm: E|Δt|² = 3σ²; the mean over 12 views within a factor 2.
  EXPECT_GT(sq_t / 12, 0.25 * 3 * p.pose_noise_m * p.pose_noise_m);
  EXPECT_LT(sq_t / 12, 2.0 * 3 * p.pose_noise_m * p.pose_noise_m);
  const Calibration c = calibrate(files, p.board, p.camera.camera);
  ASSERT_EQ(c.used.size(), 12u);
  std::vector<cv::Mat> R_gripper, t_gripper, R_target, t_target;
  for (std::size_t i = 0; i < 12; ++i) {
    const core::Pose& T = measured[i];
    cv::Mat R(3, 3, CV_64F), t(3, 1, CV_64F), Rc;
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) R.at<double>(a, b) = T.linear()(a, b);
      t.at<double>(a) = T.translation()(a);
    }
    R_gripper.push_back(R);
    t_gripper.push_back(t);
    cv::Rodrigues(c.rvecs[i], Rc);
    R_target.push_back(Rc);
    t_target.push_back(c.tvecs[i]);
  }
  cv::Mat R, t;
  cv::calibrateHandEye(R_gripper, t_gripper, R_target, t_target, R, t,
                       cv::CALIB_HAND_EYE_DANIILIDIS);
  const core::Pose found = pose_from(R, t);
  RecordProperty("translation_error_mm",
                 std::to_string(1000 * core::translation_error_m(found, p.T_gripper_camera)));
  RecordProperty(
      "rotation_error_deg",
      std::to_string(core::rotation_error_rad(found, p.T_gripper_camera) * 180 / std::numbers::pi));
  // Issue 12's bounds at realistic noise: 2 mm and 0.2°.
  EXPECT_LT(core::translation_error_m(found, p.T_gripper_camera), 0.002);
  EXPECT_LT(core::rotation_error_rad(found, p.T_gripper_camera), 0.2 * std::numbers::pi / 180);
}

TEST(CalibrationDataset, DepthColorDepthOnTheBoardAndExtrinsicsRecovered) {
  test::ScratchDir dir;
  render::Renderer r;
  CalibrationDatasetParams p;
  p.kind = CalibrationKind::depth_color;
  p.views = 10;
  write_calibration_dataset(r, dir.path(), p);
  const json truth = read_truth(dir.path());
  expect_camera(truth.at("color_camera"), p.camera);
  expect_camera(truth.at("depth_camera"), p.depth_camera);
  EXPECT_TRUE(pose_of(truth.at("T_color_depth")).isApprox(p.T_color_depth, 1e-15));
  std::vector<std::filesystem::path> color_files, ir_files;
  for (std::size_t k = 0; k < 10; ++k) {
    const json& v = truth.at("views")[k];
    color_files.push_back(dir / v.at("color").get<std::string>());
    ir_files.push_back(dir / v.at("ir").get<std::string>());
    const core::ImageU8 color = io::read_image(color_files.back()),
                        ir = io::read_image(ir_files.back());
    EXPECT_EQ(color.channels, 3);
    EXPECT_EQ(ir.channels, 1);
    EXPECT_EQ(ir.width, 320);
    // Depth against the true board plane: a depth pixel (u, v) sees the ray of its undistorted
    // point; it meets the printed face z_board = 0 at depth z = -d / (n · ray) with the plane
    // n·p + d = 0 in the depth camera's frame. TOF noise σ ≈ 4 mm + 0.2 % of z.
    const core::ImageF32 depth = io::read_depth_image(dir / v.at("depth").get<std::string>());
    ASSERT_EQ(depth.width, 320);
    const core::Pose T_depth_board =
        (pose_of(truth.at("T_board_color")[k]) * p.T_color_depth).inverse();
    const Eigen::Vector3d n = T_depth_board.linear().col(2);
    const double d = -n.dot(T_depth_board.translation());
    std::vector<double> err;
    const DistortedCamera& dc = p.depth_camera;
    for (int y = 0; y < depth.height; y += 2) {
      for (int x = 0; x < depth.width; x += 2) {
        const auto xy = undistort(
            dc.distortion,
            Eigen::Vector2d((x - dc.camera.cx) / dc.camera.fx, (y - dc.camera.cy) / dc.camera.fy));
        ASSERT_TRUE(xy);
        const Eigen::Vector3d ray(xy->x(), xy->y(), 1);
        const double z = -d / n.dot(ray);
        // Inside the squares' area, 1 cm from its border (no flying pixels there).
        const Eigen::Vector3d b = T_depth_board.inverse() * (z * ray);
        if (b.x() < -0.02 || b.y() < -0.02 || b.x() > 0.26 || b.y() > 0.17) continue;
        ASSERT_TRUE(std::isfinite(depth.at(x, y))) << "view " << k << " pixel " << x << ", " << y;
        err.push_back(depth.at(x, y) - z);
      }
    }
    ASSERT_GT(err.size(), 200u);
    std::sort(err.begin(), err.end());
    EXPECT_LT(std::abs(err[err.size() / 2]), 0.002) << "view " << k;  // median: no bias
    EXPECT_LT(err[err.size() * 9 / 10] - err[err.size() / 10], 0.025)
        << "view " << k;  // ±1.28 σ ≈ ±7 mm
  }
  const Calibration c = calibrate(color_files, p.board, p.camera.camera);
  const Calibration t = calibrate(ir_files, p.board, p.depth_camera.camera, 3);
  EXPECT_GE(t.used.size(), 8u);  // the 320 x 240 amplitude images lose a board now and then
  expect_intrinsics_within(c, p.camera.camera, 0.005);
  expect_intrinsics_within(t, p.depth_camera.camera, 0.005);
  // T_color_depth from the views both see.
  std::vector<std::vector<cv::Point3f>> object;
  std::vector<std::vector<cv::Point2f>> a, b;
  for (std::size_t k = 0; k < 10; ++k) {
    auto ca = detect(color_files[k], p.board, 5), cb = detect(ir_files[k], p.board, 3);
    if (ca.empty() || cb.empty()) continue;
    object.push_back(board_points(p.board));
    a.push_back(std::move(ca));
    b.push_back(std::move(cb));
  }
  cv::Mat K1 = c.K.clone(), D1 = c.dist.clone(), K2 = t.K.clone(), D2 = t.dist.clone(), R, tt, E, F;
  cv::stereoCalibrate(object, a, b, K1, D1, K2, D2, cv::Size(640, 480), R, tt, E, F,
                      cv::CALIB_FIX_INTRINSIC);
  const core::Pose found = pose_from(R, tt).inverse();  // OpenCV's (R, t): colour → depth camera
  RecordProperty("ir_views_found", std::to_string(t.used.size()));
  RecordProperty("translation_error_mm",
                 std::to_string(1000 * core::translation_error_m(found, p.T_color_depth)));
  RecordProperty(
      "rotation_error_deg",
      std::to_string(core::rotation_error_rad(found, p.T_color_depth) * 180 / std::numbers::pi));
  EXPECT_LT(core::translation_error_m(found, p.T_color_depth), 0.002);
  EXPECT_LT(core::rotation_error_rad(found, p.T_color_depth), 0.2 * std::numbers::pi / 180);
}

// A ChArUco data set calibrates too: OpenCV's marker detection and corner interpolation (its
// corners moved back by the ½ px OpenCV 4.6 adds, see test_charuco_target.cpp) on the written
// images, then cv::calibrateCamera on the corners with their ids' object points.
TEST(CalibrationDataset, CharucoCameraIntrinsicsRecoveredByOpenCv) {
  test::ScratchDir dir;
  render::Renderer r;
  CalibrationDatasetParams p;
  p.pattern = CalibrationPattern::charuco;
  p.views = 10;
  write_calibration_dataset(r, dir.path(), p);
  const json truth = read_truth(dir.path());
  EXPECT_EQ(truth.at("pattern").at("type"), "charuco");
  EXPECT_EQ(truth.at("pattern").at("marker_m"), p.charuco.marker_m);
  const CharucoSpec& c = p.charuco;
  const auto board = cv::aruco::CharucoBoard::create(
      c.inner_cols + 1, c.inner_rows + 1, float(c.square_m), float(c.marker_m),
      cv::aruco::getPredefinedDictionary(c.dictionary));
  const auto object = charuco_corners(c);
  std::vector<std::vector<cv::Point3f>> object_points;
  std::vector<std::vector<cv::Point2f>> image_points;
  for (const auto& name : truth.at("views")) {
    const core::ImageU8 img = io::read_image(dir / name.get<std::string>());
    ASSERT_EQ(img.channels, 1);  // the camera kind's images are grey
    cv::Mat grey(img.height, img.width, CV_8UC1, const_cast<std::uint8_t*>(img.data.data()));
    std::vector<int> ids, corner_ids;
    std::vector<std::vector<cv::Point2f>> markers;
    std::vector<cv::Point2f> corners;
    cv::aruco::detectMarkers(grey, board->dictionary, markers, ids);
    if (cv::aruco::interpolateCornersCharuco(markers, ids, grey, board, corners, corner_ids) < 10)
      continue;
    std::vector<cv::Point3f> obj;
    for (std::size_t i = 0; i < corners.size(); ++i) {
      corners[i] -= cv::Point2f(0.5f, 0.5f);
      const Eigen::Vector3d& q = object[static_cast<std::size_t>(corner_ids[i])];
      obj.emplace_back(float(q.x()), float(q.y()), float(q.z()));
    }
    object_points.push_back(obj);
    image_points.push_back(corners);
  }
  ASSERT_GE(object_points.size(), 9u);
  cv::Mat K, D;
  std::vector<cv::Mat> rv, tv;
  cv::calibrateCamera(object_points, image_points, cv::Size(640, 480), K, D, rv, tv);
  Calibration result;
  result.K = K;
  RecordProperty("fx_error_percent",
                 std::to_string(100 * (K.at<double>(0, 0) / p.camera.camera.fx - 1)));
  expect_intrinsics_within(result, p.camera.camera, 0.005);
}

TEST(CalibrationDataset, BadParametersThrow) {
  test::ScratchDir dir;
  render::Renderer r;
  CalibrationDatasetParams p;
  p.views = -1;
  EXPECT_THROW_WITH(write_calibration_dataset(r, dir.path(), p), std::invalid_argument, "views=-1");
  p = {};
  p.pose_noise_m = std::nan("");
  EXPECT_THROW_WITH(write_calibration_dataset(r, dir.path(), p), std::invalid_argument,
                    "pose_noise_m");
  p = {};
  p.kind = CalibrationKind::depth_color;
  p.wall_distance_m = 0.5;
  EXPECT_THROW_WITH(write_calibration_dataset(r, dir.path(), p), std::invalid_argument,
                    "wall_distance_m");
  p = {};
  p.board.square_m = 0.3;
  EXPECT_THROW_WITH(write_calibration_dataset(r, dir.path(), p), std::invalid_argument,
                    "raise max_distance_m");
  EXPECT_TRUE(std::filesystem::is_empty(dir.path()));  // nothing written before the checks
  EXPECT_EQ(parse_calibration_kind("hand-eye"), CalibrationKind::hand_eye);
  EXPECT_EQ(parse_calibration_kind("depth-color"), CalibrationKind::depth_color);
  EXPECT_FALSE(parse_calibration_kind("handeye"));
}

}  // namespace
}  // namespace wsm::sim
