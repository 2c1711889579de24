// SPDX-License-Identifier: BSD-3-Clause
// Calibrations end to end on rendered images with known truth (wsm's simulator: a chessboard
// plate through a plumb_bob lens, anti-aliased, grey noise σ = 2): corner detection, then each
// calibration, against issue 12's goals — intrinsics within 0.5 %, baseline within 1 mm,
// hand-eye within 2 mm and 0.2°.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "calibration_truth.h"
#include "wsm/render/renderer.h"
#include "wsm/sensing/camera_calibration.h"
#include "wsm/sensing/hand_eye.h"
#include "wsm/sensing/stereo_calibration.h"
#include "wsm/sim/calibration_target.h"
#include "wsm/sim/charuco_target.h"

namespace wsm::sensing {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The data sets' camera of wsm sim --calibration.
const core::PinholeCamera kCam{525 * 1.02, 525, 322.3, 237.9, 640, 480, 0.05, 20.0};
const sim::LensDistortion kLens{-0.12, 0.08, 0.0008, -0.0005, 0};

io::CameraInfo info_of(const core::PinholeCamera& c, const sim::LensDistortion& d) {
  io::CameraInfo info;
  info.camera = c;
  info.distortion_model = "plumb_bob";
  info.distortion = {d.k1, d.k2, d.p1, d.p2, d.k3};
  return info;
}

sim::ChessboardSpec board() { return sim::ChessboardSpec{}; }

PatternSpec pattern() {
  PatternSpec spec;
  spec.cols = board().inner_cols;
  spec.rows = board().inner_rows;
  spec.square_m = board().square_m;
  return spec;
}

class CalibrationSim : public ::testing::Test {
 protected:
  render::Renderer renderer;
  core::Mesh plate = sim::make_chessboard_plate(board());

  PatternView view(const std::string& name, const core::PinholeCamera& cam, const sim::LensDistortion& lens,
                   const core::Pose& T_board_camera, sim::Random& rng) {
    const auto image = sim::render_board_view(renderer, plate, cam, lens, T_board_camera, sim::ImageNoise{}, rng);
    return {name, detect_pattern(image, pattern())};
  }
};

TEST_F(CalibrationSim, CameraIntrinsicsWithinHalfAPercent) {
  sim::CalibrationViewParams params;
  params.count = 20;
  const auto poses = sim::calibration_views(board(), kCam, kLens, params);
  sim::Random rng(1);
  std::vector<PatternView> views;
  for (std::size_t k = 0; k < poses.size(); ++k) views.push_back(view("view_" + std::to_string(k), kCam, kLens, poses[k], rng));
  const auto cal = calibrate_camera(views, pattern(), 640, 480);
  for (const auto& v : cal.views) EXPECT_TRUE(v.used) << v.name;
  const auto& c = cal.info.camera;
  std::printf("rendered: fx %.3f (%.3f) fy %.3f (%.3f) cx %.3f (%.3f) cy %.3f (%.3f) k1 %.4f k2 %.4f rms %.3f px\n", c.fx,
              kCam.fx, c.fy, kCam.fy, c.cx, kCam.cx, c.cy, kCam.cy, cal.info.distortion[0], cal.info.distortion[1],
              cal.rms_px);
  EXPECT_LT(std::abs(c.fx / kCam.fx - 1), 0.005);
  EXPECT_LT(std::abs(c.fy / kCam.fy - 1), 0.005);
  EXPECT_LT(std::abs(c.cx / kCam.cx - 1), 0.005);
  EXPECT_LT(std::abs(c.cy / kCam.cy - 1), 0.005);
  EXPECT_NEAR(cal.info.distortion[0], kLens.k1, 0.02);
  EXPECT_LT(cal.rms_px, 0.3);
  for (std::size_t k = 0; k < poses.size(); ++k) {
    EXPECT_LT(core::translation_error_m(cal.T_camera_board[k], poses[k].inverse()), 0.005) << k;
  }
}

TEST_F(CalibrationSim, StereoBaselineWithinAMillimetre) {
  const core::PinholeCamera right_cam{530, 527, 318.5, 241.0, 640, 480, 0.05, 20.0};
  const sim::LensDistortion right_lens{-0.10, 0.06, -0.0004, 0.0006, 0};
  const core::Pose T_left_right =
      test::pose_from(Eigen::Vector3d(0.3 * kDeg, 0.5 * kDeg, 0), Eigen::Vector3d(0.12, 0.001, -0.002));
  const std::vector<sim::RigCamera> rig{{{kCam, kLens}, core::Pose::Identity()}, {{right_cam, right_lens}, T_left_right}};
  sim::CalibrationViewParams params;
  params.count = 20;
  params.seed = 2;
  const auto poses = sim::calibration_views(board(), rig, params);
  sim::Random rng(2);
  std::vector<StereoPatternView> pairs;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const auto l = view("l", kCam, kLens, poses[k], rng);
    const auto r = view("r", right_cam, right_lens, poses[k] * T_left_right, rng);
    pairs.push_back({"pair_" + std::to_string(k), l.detection, r.detection});
  }
  const auto cal = calibrate_stereo(pairs, pattern(), 640, 480);
  std::printf("rendered stereo: baseline %.5f m (truth %.5f), rms %.3f px, rectified rows %.3f px\n", cal.rig.baseline_m,
              T_left_right.translation().norm(), cal.rms_px, cal.rectified_row_error_px);
  EXPECT_NEAR(cal.rig.baseline_m, T_left_right.translation().norm(), 0.001);
  EXPECT_LT(core::rotation_error_rad(cal.rig.T_left_right, T_left_right), 0.1 * kDeg);
  EXPECT_LT(cal.rectified_row_error_px, 0.3);
}

TEST_F(CalibrationSim, HandEyeWithinTwoMillimetresAndAFifthOfADegree) {
  // The board on the table in the base frame; the camera on the gripper.
  const core::Pose W = test::pose_from(Eigen::Vector3d(0, 0, 0.4), {0.6, 0.05, 0.02});
  const core::Pose X = test::pose_from(Eigen::Vector3d(0.3, -0.6, 0.8), {0.05, -0.03, 0.08});
  sim::CalibrationViewParams params;
  params.count = 15;
  params.seed = 3;
  const auto poses = sim::calibration_views(board(), kCam, kLens, params);
  sim::Random rng(3);
  std::mt19937_64 arm_rng(3);
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<HandEyePair> pairs;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    HandEyePair p;
    p.name = "station_" + std::to_string(k);
    // Kinematic noise of a good arm: 0.2 mm and 0.02° per axis.
    const core::Pose noise = test::pose_from(Eigen::Vector3d(n(arm_rng), n(arm_rng), n(arm_rng)) * 0.02 * kDeg,
                                             Eigen::Vector3d(n(arm_rng), n(arm_rng), n(arm_rng)) * 0.0002);
    p.T_base_gripper = W * poses[k] * X.inverse() * noise;
    p.detection = view(p.name, kCam, kLens, poses[k], rng).detection;
    pairs.push_back(p);
  }
  const auto camera = info_of(kCam, kLens);
  for (const bool refine : {false, true}) {
    HandEyeParams hp;
    hp.refine = refine;
    const auto cal = calibrate_hand_eye(pairs, pattern(), camera, hp);
    std::printf("rendered hand-eye (park%s): %.3f mm, %.4f deg; stations rms %.2f mm, reprojection %.3f px\n",
                refine ? " + refinement" : "", core::translation_error_m(cal.T_gripper_camera, X) * 1000,
                core::rotation_error_rad(cal.T_gripper_camera, X) / kDeg, cal.rms_translation_m * 1000,
                cal.reprojection_rms_px);
    EXPECT_LT(core::translation_error_m(cal.T_gripper_camera, X), 0.002);
    EXPECT_LT(core::rotation_error_rad(cal.T_gripper_camera, X), 0.2 * kDeg);
  }
}

TEST_F(CalibrationSim, CharucoCornersAtTheTruthAndPartialViewsUsed) {
  const sim::CharucoSpec board_spec;
  PatternSpec spec;
  spec.kind = PatternKind::charuco;
  spec.cols = board_spec.inner_cols;
  spec.rows = board_spec.inner_rows;
  spec.square_m = board_spec.square_m;
  spec.marker_m = board_spec.marker_m;
  spec.dictionary = board_spec.dictionary;
  const core::Mesh charuco = sim::make_charuco_plate(board_spec);
  const std::vector<sim::RigCamera> rig{{{kCam, kLens}, core::Pose::Identity()}};
  sim::CalibrationViewParams params;
  params.count = 15;
  params.seed = 4;
  auto poses = sim::calibration_views(board_spec, rig, params);
  // Two views with the board half out of the image: a ChArUco board is still found there.
  for (int k = 0; k < 2; ++k) {
    core::Pose shifted = poses[static_cast<std::size_t>(k)];
    shifted.translation() += shifted.linear() * Eigen::Vector3d(0.12 * (k == 0 ? 1 : -1), 0, 0);
    poses.push_back(shifted);
  }
  sim::Random rng(4);
  std::vector<PatternView> views;
  const auto board_points = spec.object_points();
  double sum = 0, max_err = 0;
  Eigen::Vector2d bias = Eigen::Vector2d::Zero();
  int n = 0;
  for (std::size_t k = 0; k < poses.size(); ++k) {
    const auto image = sim::render_board_view(renderer, charuco, kCam, kLens, poses[k], sim::ImageNoise{}, rng);
    PatternView v{"view_" + std::to_string(k), detect_pattern(image, spec)};
    ASSERT_TRUE(v.detection.found) << v.name << ": " << v.detection.reason;
    for (std::size_t c = 0; c < v.detection.ids.size(); ++c) {
      const auto truth = sim::project({kCam, kLens}, poses[k].inverse() * board_points[static_cast<std::size_t>(v.detection.ids[c])]);
      ASSERT_TRUE(truth.has_value());
      const Eigen::Vector2d e = v.detection.image_points[c] - *truth;
      sum += e.norm();
      max_err = std::max(max_err, e.norm());
      bias += e;
      ++n;
    }
    if (k >= 15) {
      EXPECT_LT(v.detection.ids.size(), 54u) << "a partial view";
    }
    views.push_back(std::move(v));
  }
  bias /= n;
  std::printf("rendered ChArUco: corner error mean %.3f px, max %.3f px, bias (%.3f, %.3f) px\n", sum / n, max_err,
              bias.x(), bias.y());
  EXPECT_LT(sum / n, 0.12);  // 0.09 measured
  EXPECT_LT(bias.norm(), 0.05);  // no half-pixel shift (OpenCV 4.6's interpolated corners have one)
  const auto cal = calibrate_camera(views, spec, 640, 480);
  EXPECT_LT(std::abs(cal.info.camera.fx / kCam.fx - 1), 0.005);
  EXPECT_LT(std::abs(cal.info.camera.fy / kCam.fy - 1), 0.005);
  EXPECT_LT(std::abs(cal.info.camera.cx / kCam.cx - 1), 0.005);
  EXPECT_LT(std::abs(cal.info.camera.cy / kCam.cy - 1), 0.005);
  EXPECT_TRUE(cal.views[15].used && cal.views[16].used);
}

}  // namespace
}  // namespace wsm::sensing
