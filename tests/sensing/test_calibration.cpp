// SPDX-License-Identifier: BSD-3-Clause
// Calibrations against exact truth: corners projected analytically from known cameras, poses
// and rigs (calibration_truth.h), with 0.1-0.2 px of noise, must give back the truth within
// the accuracy issue 12 asks of realistic noise (intrinsics 0.5 %, baseline 1 mm, hand-eye
// 2 mm / 0.2°); and every bad input gets an error that names its cause.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "calibration_truth.h"
#include "wsm/io/file_access.h"
#include "wsm/io/file_error.h"
#include "wsm/sensing/camera_calibration.h"
#include "wsm/sensing/depth_color_calibration.h"
#include "wsm/sensing/depth_registration.h"
#include "wsm/sensing/hand_eye.h"
#include "wsm/sensing/stereo_calibration.h"
#include "wsm/sensing/transform_file.h"

namespace wsm::sensing {
namespace {

using test::board_poses;
using test::pose_from;
using test::project_board;
using test::webcam_truth;

constexpr double kDeg = M_PI / 180.0;

std::vector<PatternView> camera_views(const PatternSpec& spec, const io::CameraInfo& truth, int count, double sigma_px,
                                      std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<PatternView> views;
  int k = 0;
  for (const auto& T : board_poses(spec, count, seed)) {
    views.push_back({"view_" + std::to_string(k++), project_board(spec, truth, T, sigma_px, rng)});
  }
  return views;
}

TEST(PatternSpec, ParsesSizesAndRejectsBadOnes) {
  PatternSpec spec;
  parse_pattern_size("7x5", spec);
  EXPECT_EQ(spec.cols, 7);
  EXPECT_EQ(spec.rows, 5);
  for (const char* bad : {"", "7", "7x", "x5", "1x5", "7x5x3", "axb", "7 x5", "-3x4"}) {
    EXPECT_THROW(parse_pattern_size(bad, spec), std::invalid_argument) << bad;
  }
  PatternSpec s;
  s.square_m = std::nan("");
  EXPECT_THROW(s.validate("t"), std::invalid_argument);
  s = PatternSpec{};
  s.kind = PatternKind::charuco;
  s.marker_m = 0.04;  // larger than the square
  EXPECT_THROW(s.validate("t"), std::invalid_argument);
}

TEST(PatternSpec, ObjectPointsFollowOpenCVConvention) {
  PatternSpec spec;
  spec.cols = 4;
  spec.rows = 3;
  spec.square_m = 0.02;
  const auto p = spec.object_points();
  ASSERT_EQ(p.size(), 12u);
  EXPECT_TRUE(p[0].isApprox(Eigen::Vector3d::Zero()));
  EXPECT_NEAR(p[5].x(), 0.02, 1e-12);  // id 5 = (i 1, j 1)
  EXPECT_NEAR(p[5].y(), 0.02, 1e-12);
  spec.kind = PatternKind::charuco;
  spec.marker_m = 0.015;
  EXPECT_NEAR(spec.object_points()[0].x(), 0.02, 1e-12);  // ChArUco: origin at the outer corner
}

TEST(DetectPattern, BadImagesGiveErrorsOrAReason) {
  EXPECT_THROW((void)detect_pattern(core::ImageU8{}, PatternSpec{}), std::invalid_argument);
  EXPECT_THROW((void)detect_pattern(core::ImageU8(10, 10, 2), PatternSpec{}), std::invalid_argument);
  const auto blank = detect_pattern(core::ImageU8(64, 48, 1, 128), PatternSpec{});
  EXPECT_FALSE(blank.found);
  EXPECT_NE(blank.reason.find("9x6"), std::string::npos) << blank.reason;
  PatternSpec charuco;
  charuco.kind = PatternKind::charuco;
  const auto none = detect_pattern(core::ImageU8(64, 48, 3, 200), charuco);
  EXPECT_FALSE(none.found);
  EXPECT_FALSE(none.reason.empty());
}

TEST(CalibrateCamera, RecoversIntrinsicsAndDistortionFromNoisyCorners) {
  const PatternSpec spec;
  const auto truth = webcam_truth();
  const auto views = camera_views(spec, truth, 20, 0.15, 7);
  const auto cal = calibrate_camera(views, spec, 640, 480);
  const auto& c = cal.info.camera;
  EXPECT_LT(std::abs(c.fx / truth.camera.fx - 1), 0.005) << c.fx;
  EXPECT_LT(std::abs(c.fy / truth.camera.fy - 1), 0.005) << c.fy;
  // The principal point trades off against the tangential distortion: its standard deviation
  // is about 1.5 px here (measured; 0.5 % of cx), so it is checked against that uncertainty,
  // which must itself be small.
  const auto& sd = cal.intrinsics_stddev_px;
  EXPECT_LT(sd[2], 2.5);
  EXPECT_LT(sd[3], 2.5);
  EXPECT_NEAR(c.cx, truth.camera.cx, 3 * sd[2]);
  EXPECT_NEAR(c.cy, truth.camera.cy, 3 * sd[3]);
  EXPECT_NEAR(cal.info.distortion[0], truth.distortion[0], 0.01);
  EXPECT_NEAR(cal.info.distortion[1], truth.distortion[1], 0.05);
  // The residual is the injected noise: rms of a 2D Gaussian of σ per axis is σ·√2.
  EXPECT_NEAR(cal.rms_px, 0.15 * std::sqrt(2.0), 0.05);
  for (const auto& v : cal.views) EXPECT_TRUE(v.used) << v.name;
  // Each view's board pose is the true one.
  const auto poses = board_poses(spec, 20, 7);
  for (std::size_t k = 0; k < poses.size(); ++k) {
    EXPECT_LT(core::translation_error_m(cal.T_camera_board[k], poses[k]), 0.006) << k;
    EXPECT_LT(core::rotation_error_rad(cal.T_camera_board[k], poses[k]), 0.5 * kDeg) << k;
  }
}

TEST(CalibrateCamera, DropsAMisdetectedView) {
  const PatternSpec spec;
  auto views = camera_views(spec, webcam_truth(), 15, 0.1, 3);
  // A view with two corners swapped: a detector's mistake.
  std::swap(views[4].detection.image_points[0], views[4].detection.image_points[20]);
  const auto cal = calibrate_camera(views, spec, 640, 480);
  EXPECT_FALSE(cal.views[4].used);
  EXPECT_GT(cal.views[4].rms_px, 1.0);
  EXPECT_LT(std::abs(cal.info.camera.fx / webcam_truth().camera.fx - 1), 0.005);
}

TEST(CalibrateCamera, TooFewViewsNamesWhereThePatternWasMissing) {
  const PatternSpec spec;
  auto views = camera_views(spec, webcam_truth(), 4, 0.1, 5);
  views[1].detection = PatternDetection{};
  views[3].detection = PatternDetection{};
  try {
    (void)calibrate_camera(views, spec, 640, 480);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("view_1"), std::string::npos) << what;
    EXPECT_NE(what.find("view_3"), std::string::npos) << what;
  }
  EXPECT_THROW((void)calibrate_camera({}, spec, 640, 480), std::invalid_argument);
  auto nan_views = camera_views(spec, webcam_truth(), 5, 0.1, 5);
  nan_views[2].detection.image_points[3].x() = std::nan("");
  EXPECT_THROW((void)calibrate_camera(nan_views, spec, 640, 480), std::invalid_argument);
  EXPECT_THROW((void)calibrate_camera(camera_views(spec, webcam_truth(), 5, 0.1, 5), spec, 0, 480),
               std::invalid_argument);
}

TEST(CalibrateStereo, RecoversBaselineAndRectifiesRows) {
  const PatternSpec spec;
  const auto left = webcam_truth();
  auto right = webcam_truth();
  right.camera.fx = 530.0;
  right.camera.cx = 318.0;
  right.distortion = {-0.1, 0.05, -0.0004, 0.0006, 0.0};
  const core::Pose T_left_right = pose_from(Eigen::Vector3d(0.3 * kDeg, 0.5 * kDeg, 0.1 * kDeg), {0.12, 0.001, -0.002});
  std::mt19937_64 rng(11);
  std::vector<StereoPatternView> views;
  int k = 0;
  for (const auto& T : board_poses(spec, 20, 11)) {
    StereoPatternView v;
    v.name = "pair_" + std::to_string(k++);
    v.left = project_board(spec, left, T, 0.15, rng);
    v.right = project_board(spec, right, T_left_right.inverse() * T, 0.15, rng);
    views.push_back(v);
  }
  const auto cal = calibrate_stereo(views, spec, 640, 480);
  EXPECT_NEAR(cal.rig.baseline_m, T_left_right.translation().norm(), 0.001);
  EXPECT_LT(core::translation_error_m(cal.rig.T_left_right, T_left_right), 0.001);
  EXPECT_LT(core::rotation_error_rad(cal.rig.T_left_right, T_left_right), 0.1 * kDeg);
  EXPECT_LT(cal.rectified_row_error_px, 0.3);
  EXPECT_LT(std::abs(cal.rig.left.camera.fx / left.camera.fx - 1), 0.005);
  EXPECT_LT(std::abs(cal.rig.right.camera.fx / right.camera.fx - 1), 0.005);
}

TEST(StereoRig, WritesAndReadsBackTheSameRig) {
  const auto left = webcam_truth();
  const core::Pose T = pose_from(Eigen::Vector3d(0, 0.01, 0), {0.1, 0, 0});
  const StereoRig rig = rectify_rig(left, left, T);
  const auto path = std::filesystem::temp_directory_path() / "wsm_test_rig.yaml";
  write_stereo_rig(path, rig);
  const StereoRig back = read_stereo_rig(path);
  EXPECT_NEAR(back.baseline_m, 0.1, 1e-9);
  EXPECT_LT(core::translation_error_m(back.T_left_right, T), 1e-9);
  EXPECT_NEAR(back.rectified.fx, rig.rectified.fx, 1e-6);
  EXPECT_NEAR(back.left.distortion[0], left.distortion[0], 1e-12);
  // Rectification: the right camera's rectified frame is the left's shifted along +x.
  const Eigen::Vector3d shift = rig.R_rect_left * T.translation();
  EXPECT_NEAR(shift.x(), 0.1, 1e-6);
  EXPECT_NEAR(shift.y(), 0.0, 1e-6);
  EXPECT_NEAR(shift.z(), 0.0, 1e-6);
  io::write_file_atomic(path, "%YAML:1.0\nimage_width: 640\n");
  EXPECT_THROW((void)read_stereo_rig(path), io::FileError);
  io::write_file_atomic(path, "not yaml at all: [");
  EXPECT_THROW((void)read_stereo_rig(path), io::FileError);
  std::filesystem::remove(path);
  EXPECT_THROW((void)rectify_rig(left, left, core::Pose::Identity()), std::invalid_argument);
  EXPECT_THROW((void)rectify_rig(left, left, pose_from(Eigen::Vector3d::Zero(), {-0.1, 0, 0})), std::invalid_argument);
}

TEST(StereoRectifier, RejectsImagesOfTheWrongSize) {
  const StereoRectifier rect(rectify_rig(webcam_truth(), webcam_truth(), pose_from(Eigen::Vector3d::Zero(), {0.1, 0, 0})));
  EXPECT_THROW((void)rect.rectify(core::ImageU8(320, 240, 1), core::ImageU8(320, 240, 1)), std::invalid_argument);
  EXPECT_THROW((void)rect.rectify(core::ImageU8(640, 480, 1), core::ImageU8(640, 480, 3)), std::invalid_argument);
  const auto pair = rect.rectify(core::ImageU8(640, 480, 3, 90), core::ImageU8(640, 480, 3, 90));
  EXPECT_EQ(pair.left.width, 640);
  EXPECT_EQ(pair.left.at(320, 240, 0), 90);
}

// Eye-in-hand stations: the arm moves the camera around a board on the table, tilting the
// gripper about varied axes (the motions AX = XB needs).
struct HandEyeScene {
  core::Pose X = pose_from(Eigen::Vector3d(0.2, -0.5, 0.9), {0.05, -0.03, 0.08});  // T_gripper_camera
  core::Pose W = pose_from(Eigen::Vector3d(0, 0, 0.3), {0.6, 0.1, 0.02});         // T_base_board
  std::vector<core::Pose> cameras;  // T_base_camera of each station
};

HandEyeScene hand_eye_scene(const PatternSpec& spec, int count, std::uint64_t seed) {
  HandEyeScene scene;
  for (const auto& T_camera_board : board_poses(spec, count, seed)) {
    scene.cameras.push_back(scene.W * T_camera_board.inverse());
  }
  return scene;
}

std::vector<HandEyePair> hand_eye_pairs(const HandEyeScene& scene, const PatternSpec& spec, const io::CameraInfo& camera,
                                        double sigma_px, double arm_mm, double arm_deg, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<HandEyePair> pairs;
  for (std::size_t k = 0; k < scene.cameras.size(); ++k) {
    HandEyePair p;
    p.name = "station_" + std::to_string(k);
    const core::Pose T_base_gripper = scene.cameras[k] * scene.X.inverse();
    const core::Pose noise =
        pose_from(Eigen::Vector3d(n(rng), n(rng), n(rng)) * arm_deg * kDeg, Eigen::Vector3d(n(rng), n(rng), n(rng)) * arm_mm * 1e-3);
    p.T_base_gripper = T_base_gripper * noise;
    p.detection = project_board(spec, camera, scene.cameras[k].inverse() * scene.W, sigma_px, rng);
    pairs.push_back(p);
  }
  return pairs;
}

TEST(CalibrateHandEye, EveryMethodRecoversTheCameraOnTheGripper) {
  const PatternSpec spec;
  const auto camera = webcam_truth();
  const auto scene = hand_eye_scene(spec, 15, 21);
  const auto pairs = hand_eye_pairs(scene, spec, camera, 0.15, 0.2, 0.02, 21);
  for (const auto method : {HandEyeMethod::tsai, HandEyeMethod::park, HandEyeMethod::horaud, HandEyeMethod::andreff,
                            HandEyeMethod::daniilidis}) {
    for (const bool refine : {false, true}) {
      HandEyeParams params;
      params.method = method;
      params.refine = refine;
      const auto cal = calibrate_hand_eye(pairs, spec, camera, params);
      // Issue 12's goal (2 mm, 0.2°) for the default (Park's closed form) and the refinement;
      // the other closed forms within 3 mm (Andreff's linear solution: 2.2 mm here).
      const bool goal = refine || method == HandEyeMethod::park;
      const double t_tol = goal ? 0.002 : 0.003, r_tol = (goal ? 0.2 : 0.3) * kDeg;
      EXPECT_LT(core::translation_error_m(cal.T_gripper_camera, scene.X), t_tol) << to_string(method) << refine;
      EXPECT_LT(core::rotation_error_rad(cal.T_gripper_camera, scene.X), r_tol) << to_string(method) << refine;
      EXPECT_LT(core::translation_error_m(cal.T_base_board, scene.W), 0.003) << to_string(method);
      EXPECT_EQ(cal.pairs.size(), pairs.size());
      EXPECT_LT(cal.rms_translation_m, 0.003);
      if (refine) {
        EXPECT_LT(cal.reprojection_rms_px, 1.0);
      }
    }
  }
  EXPECT_EQ(parse_hand_eye_method("daniilidis"), HandEyeMethod::daniilidis);
  EXPECT_THROW((void)parse_hand_eye_method("magic"), std::invalid_argument);
}

TEST(CalibrateHandEye, PureTranslationsAreDegenerate) {
  const PatternSpec spec;
  const auto camera = webcam_truth();
  HandEyeScene scene;
  const core::Pose base = board_poses(spec, 1, 3)[0];
  for (int k = 0; k < 6; ++k) {
    core::Pose T = base;
    T.translation() += Eigen::Vector3d(0.02 * k, 0.01 * (k % 2), 0.03 * (k % 3));
    scene.cameras.push_back(scene.W * T.inverse());
  }
  const auto pairs = hand_eye_pairs(scene, spec, camera, 0.1, 0, 0, 3);
  try {
    (void)calibrate_hand_eye(pairs, spec, camera);
    FAIL() << "expected a degenerate-motion error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pure translations"), std::string::npos) << e.what();
  }
}

TEST(CalibrateHandEye, RotationsAboutOneAxisAreDegenerate) {
  const PatternSpec spec;
  const auto camera = webcam_truth();
  HandEyeScene scene;
  const core::Pose base = board_poses(spec, 1, 4)[0];
  for (int k = 0; k < 6; ++k) {
    // The camera turns about its own optical axis only: every relative motion shares that axis.
    scene.cameras.push_back(scene.W * (pose_from(Eigen::Vector3d(0, 0, 0.15 * k), Eigen::Vector3d::Zero()) * base).inverse());
  }
  const auto pairs = hand_eye_pairs(scene, spec, camera, 0.1, 0, 0, 4);
  try {
    (void)calibrate_hand_eye(pairs, spec, camera);
    FAIL() << "expected a degenerate-motion error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("one axis"), std::string::npos) << e.what();
  }
}

TEST(CalibrateHandEye, BadInputsNameTheirCause) {
  const PatternSpec spec;
  const auto camera = webcam_truth();
  const auto scene = hand_eye_scene(spec, 5, 8);
  auto pairs = hand_eye_pairs(scene, spec, camera, 0.1, 0, 0, 8);
  auto few = pairs;
  few[0].detection = few[2].detection = few[3].detection = PatternDetection{};
  try {
    (void)calibrate_hand_eye(few, spec, camera);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("station_2"), std::string::npos) << e.what();
  }
  auto skewed = pairs;
  skewed[1].T_base_gripper.linear() *= 1.1;
  EXPECT_THROW((void)calibrate_hand_eye(skewed, spec, camera), std::invalid_argument);
  EXPECT_THROW((void)calibrate_hand_eye({}, spec, camera), std::invalid_argument);
}

// A depth camera's depth image of the board plane, exact (z along the ray through each pixel).
core::ImageF32 plane_depth(const io::CameraInfo& camera, const core::Pose& T_camera_board) {
  core::ImageF32 depth(camera.camera.width, camera.camera.height, 1, std::nanf(""));
  const Eigen::Vector3d n = T_camera_board.linear().col(2);
  const double d = n.dot(T_camera_board.translation());
  for (int v = 0; v < depth.height; ++v) {
    for (int u = 0; u < depth.width; ++u) {
      const Eigen::Vector3d ray((u - camera.camera.cx) / camera.camera.fx, (v - camera.camera.cy) / camera.camera.fy, 1);
      depth.at(u, v) = static_cast<float>(d / n.dot(ray));
    }
  }
  return depth;
}

TEST(CalibrateDepthToColor, BothMethodsRecoverTheExtrinsics) {
  const PatternSpec spec;
  const auto color = webcam_truth();
  io::CameraInfo tof;
  tof.camera.fx = tof.camera.fy = 260;
  tof.camera.cx = 160;
  tof.camera.cy = 120;
  tof.camera.width = 320;
  tof.camera.height = 240;
  const core::Pose T_color_depth = pose_from(Eigen::Vector3d(0.01, -0.02, 0.005), {0.025, 0.002, -0.001});
  std::mt19937_64 rng(5);
  std::normal_distribution<float> depth_noise(0.0f, 0.004f);
  std::vector<DepthColorView> views;
  int k = 0;
  for (const auto& T_color_board : board_poses(spec, 12, 5)) {
    DepthColorView v;
    v.name = "view_" + std::to_string(k++);
    const core::Pose T_depth_board = T_color_depth.inverse() * T_color_board;
    v.color = project_board(spec, color, T_color_board, 0.15, rng);
    v.depth = project_board(spec, tof, T_depth_board, 0.1, rng);
    v.depth_m = plane_depth(tof, T_depth_board);
    for (auto& z : v.depth_m.data) z += depth_noise(rng);
    views.push_back(v);
  }
  for (const auto method : {DepthColorMethod::depth_points, DepthColorMethod::board_poses}) {
    DepthColorParams params;
    params.method = method;
    const auto cal = calibrate_depth_to_color(views, spec, color, tof, params);
    EXPECT_LT(core::translation_error_m(cal.T_color_depth, T_color_depth), 0.002) << to_string(method);
    EXPECT_LT(core::rotation_error_rad(cal.T_color_depth, T_color_depth), 0.2 * kDeg) << to_string(method);
    EXPECT_LT(cal.reprojection_rms_px, 1.5) << to_string(method);
    EXPECT_GT(cal.points, 500);
  }
  auto holes = views;
  for (auto& v : holes) std::fill(v.depth_m.data.begin(), v.depth_m.data.end(), std::nanf(""));
  EXPECT_THROW((void)calibrate_depth_to_color(holes, spec, color, tof), std::invalid_argument);
  auto wrong = views;
  wrong[0].depth_m = core::ImageF32(10, 10, 1);
  EXPECT_THROW((void)calibrate_depth_to_color(wrong, spec, color, tof), std::invalid_argument);
  EXPECT_THROW((void)parse_depth_color_method("guess"), std::invalid_argument);
}

}  // namespace
}  // namespace wsm::sensing

namespace wsm::sensing {
namespace {

TEST(TransformFile, WritesAndReadsBackAndRejectsBadFiles) {
  TransformRecord record;
  record.parent_frame = "gripper";
  record.child_frame = "camera";
  record.T_parent_child = test::pose_from(Eigen::Vector3d(0.2, -0.5, 0.9), {0.05, -0.03, 0.08});
  record.method = "park";
  record.rms_error = 0.25;
  record.rms_error_unit = "px";
  const auto path = std::filesystem::temp_directory_path() / "wsm_test_transform.yaml";
  write_transform(path, record);
  const auto back = read_transform(path);
  EXPECT_TRUE(back.T_parent_child.isApprox(record.T_parent_child, 1e-12));
  EXPECT_EQ(back.parent_frame, "gripper");
  EXPECT_EQ(back.child_frame, "camera");
  EXPECT_EQ(back.method, "park");
  EXPECT_DOUBLE_EQ(back.rms_error, 0.25);
  io::write_file_atomic(path, "%YAML:1.0\nparent_frame: gripper\n");
  EXPECT_THROW((void)read_transform(path), io::FileError);
  io::write_file_atomic(path, "%YAML:1.0\nT: !!opencv-matrix\n  rows: 4\n  cols: 4\n  dt: d\n  data: [2, 0, 0, 0, 0, 1, 0, 0, "
                              "0, 0, 1, 0, 0, 0, 0, 1]\n");
  EXPECT_THROW((void)read_transform(path), io::FileError);
  io::write_file_atomic(path, "{{{{");
  EXPECT_THROW((void)read_transform(path), io::FileError);
  std::filesystem::remove(path);
  EXPECT_THROW((void)read_transform(path), io::FileError);
}

}  // namespace
}  // namespace wsm::sensing

namespace wsm::sensing {
namespace {

TEST(RegisterDepthToColor, AnalyticPlaneLandsAtItsDepthInTheColourCamera) {
  const auto color = webcam_truth();
  io::CameraInfo tof;
  tof.camera.fx = tof.camera.fy = 260;
  tof.camera.cx = 160;
  tof.camera.cy = 120;
  tof.camera.width = 320;
  tof.camera.height = 240;
  tof.distortion_model = "plumb_bob";
  tof.distortion = {-0.05, 0.01, 0, 0, 0};
  const core::Pose T_color_depth = pose_from(Eigen::Vector3d(0.01, -0.02, 0.005), {0.025, 0.002, -0.001});
  // A plane 0.8 m ahead of the colour camera, tilted 20° about x.
  const Eigen::Vector3d n_color = Eigen::AngleAxisd(20 * kDeg, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ();
  const double d_color = 0.8;  // n · p = d in the colour frame
  // The depth camera's image of it: distorted pixels, ray through the undistorted point.
  core::ImageF32 depth(320, 240, 1);
  const Eigen::Vector3d n_depth = T_color_depth.linear().transpose() * n_color;
  const double d_depth = d_color - n_color.dot(T_color_depth.translation());
  std::vector<Eigen::Vector2d> px;
  for (int v = 0; v < 240; ++v) {
    for (int u = 0; u < 320; ++u) px.emplace_back(u, v);
  }
  const auto ideal = undistort_pixels(px, tof);
  for (std::size_t k = 0; k < px.size(); ++k) {
    const Eigen::Vector3d ray((ideal[k].x() - 160) / 260, (ideal[k].y() - 120) / 260, 1);
    depth.at(static_cast<int>(px[k].x()), static_cast<int>(px[k].y())) = static_cast<float>(d_depth / n_depth.dot(ray));
  }
  const auto reg = register_depth_to_color(depth, tof, color, T_color_depth);
  EXPECT_EQ(reg.source_valid, 320u * 240u);
  std::vector<Eigen::Vector2d> cpx;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) cpx.emplace_back(u, v);
  }
  const auto cideal = undistort_pixels(cpx, color);
  std::size_t inside = 0, covered = 0;
  double worst = 0;
  for (std::size_t k = 0; k < cpx.size(); ++k) {
    const Eigen::Vector3d ray((cideal[k].x() - color.camera.cx) / color.camera.fx,
                              (cideal[k].y() - color.camera.cy) / color.camera.fy, 1);
    const double z = d_color / n_color.dot(ray);
    // Is this point seen by the depth camera (well inside its image)?
    const Eigen::Vector3d q = T_color_depth.inverse() * (ray * z);
    const double u = 260 * q.x() / q.z() + 160, v = 260 * q.y() / q.z() + 120;
    if (u < 20 || v < 20 || u > 300 || v > 220) continue;
    ++inside;
    const float r = reg.depth.at(static_cast<int>(cpx[k].x()), static_cast<int>(cpx[k].y()));
    if (!std::isfinite(r)) continue;
    ++covered;
    worst = std::max(worst, std::abs(r - z));
  }
  ASSERT_GT(inside, 100000u);
  EXPECT_GT(static_cast<double>(covered) / static_cast<double>(inside), 0.99);
  EXPECT_LT(worst, 0.004);  // a splat spans ~2 colour pixels of a tilted plane
  EXPECT_THROW((void)register_depth_to_color(core::ImageF32(10, 10, 1), tof, color, T_color_depth), std::invalid_argument);
  core::Pose skew = T_color_depth;
  skew.linear() *= 2;
  EXPECT_THROW((void)register_depth_to_color(depth, tof, color, skew), std::invalid_argument);
  const auto empty = register_depth_to_color(core::ImageF32(320, 240, 1, std::nanf("")), tof, color, T_color_depth);
  EXPECT_EQ(empty.source_valid, 0u);
}

}  // namespace
}  // namespace wsm::sensing
