// SPDX-License-Identifier: BSD-3-Clause
// Calibration speed on rendered boards (wsm sim's calibration camera: 640 × 480, plumb_bob lens,
// grey noise): finding the board in one image, and each calibration from its detections.
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>

#include "wsm/render/renderer.h"
#include "wsm/sensing/camera_calibration.h"
#include "wsm/sensing/depth_registration.h"
#include "wsm/sensing/hand_eye.h"
#include "wsm/sensing/stereo_calibration.h"
#include "wsm/sim/calibration_target.h"

namespace {

using namespace wsm;

const core::PinholeCamera kCam{525 * 1.02, 525, 322.3, 237.9, 640, 480, 0.05, 20.0};
const sim::LensDistortion kLens{-0.12, 0.08, 0.0008, -0.0005, 0};

sensing::PatternSpec pattern() {
  sensing::PatternSpec spec;
  spec.cols = 9;
  spec.rows = 6;
  spec.square_m = 0.03;
  return spec;
}

io::CameraInfo truth_info() {
  io::CameraInfo info;
  info.camera = kCam;
  info.distortion_model = "plumb_bob";
  info.distortion = {kLens.k1, kLens.k2, kLens.p1, kLens.p2, kLens.k3};
  return info;
}

struct Renders {
  std::vector<core::Pose> poses;  // T_board_camera
  std::vector<core::ImageU8> images;
  std::vector<sensing::PatternView> views;
};

const Renders& renders() {
  static const Renders r = [] {
    Renders out;
    render::Renderer renderer;
    const auto plate = sim::make_chessboard_plate(sim::ChessboardSpec{});
    sim::CalibrationViewParams params;
    params.count = 20;
    out.poses = sim::calibration_views(sim::ChessboardSpec{}, kCam, kLens, params);
    sim::Random rng(1);
    for (std::size_t k = 0; k < out.poses.size(); ++k) {
      out.images.push_back(sim::render_board_view(renderer, plate, kCam, kLens, out.poses[k], sim::ImageNoise{}, rng));
      out.views.push_back({"view_" + std::to_string(k), sensing::detect_pattern(out.images.back(), pattern())});
    }
    return out;
  }();
  return r;
}

// The 20 views in turn, one per iteration.
void BM_DetectChessboard(benchmark::State& state) {
  const auto& r = renders();
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sensing::detect_pattern(r.images[k], pattern()));
    k = (k + 1) % r.images.size();
  }
}
BENCHMARK(BM_DetectChessboard)->Unit(benchmark::kMillisecond);

void BM_CalibrateCamera20Views(benchmark::State& state) {
  const auto& r = renders();
  for (auto _ : state) benchmark::DoNotOptimize(sensing::calibrate_camera(r.views, pattern(), 640, 480));
}
BENCHMARK(BM_CalibrateCamera20Views)->Unit(benchmark::kMillisecond);

void BM_HandEye15Stations(benchmark::State& state) {
  const auto& r = renders();
  const core::Pose W = Eigen::Translation3d(0.6, 0.05, 0.02) * Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ());
  const core::Pose X = Eigen::Translation3d(0.05, -0.03, 0.08) * Eigen::AngleAxisd(0.9, Eigen::Vector3d(0.3, -0.6, 0.8).normalized());
  std::vector<sensing::HandEyePair> pairs;
  for (std::size_t k = 0; k < 15; ++k) pairs.push_back({r.views[k].name, W * r.poses[k] * X.inverse(), r.views[k].detection});
  sensing::HandEyeParams params;
  params.refine = state.range(0) != 0;
  for (auto _ : state) benchmark::DoNotOptimize(sensing::calibrate_hand_eye(pairs, pattern(), truth_info(), params));
  state.SetLabel(params.refine ? "park + refinement" : "park");
}
BENCHMARK(BM_HandEye15Stations)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_RectifyPair(benchmark::State& state) {
  const auto& r = renders();
  const sensing::StereoRectifier rect(
      sensing::rectify_rig(truth_info(), truth_info(), core::Pose(Eigen::Translation3d(0.12, 0, 0))));
  for (auto _ : state) benchmark::DoNotOptimize(rect.rectify(r.images[0], r.images[1]));
}
BENCHMARK(BM_RectifyPair)->Unit(benchmark::kMillisecond);

void BM_RegisterDepthToColorQvga(benchmark::State& state) {
  io::CameraInfo tof;
  tof.camera = core::PinholeCamera{260, 260, 160, 120, 320, 240, 0.05, 20.0};
  tof.distortion_model = "plumb_bob";
  tof.distortion = {-0.04, 0.01, 0, 0, 0};
  const core::ImageF32 depth(320, 240, 1, 0.8f);
  const core::Pose T(Eigen::Translation3d(0.025, 0, 0));
  // A stream of frames from one rig: the rays are computed once, outside the loop.
  const sensing::DepthToColorRegistrar registrar(tof, truth_info(), T);
  for (auto _ : state) benchmark::DoNotOptimize(registrar.register_depth(depth));
}

// The same frame registered alone (the rays computed on every call, as a one-shot command does).
void BM_RegisterDepthToColorOneShot(benchmark::State& state) {
  io::CameraInfo tof;
  tof.camera = core::PinholeCamera{260, 260, 160, 120, 320, 240, 0.05, 20.0};
  tof.distortion_model = "plumb_bob";
  tof.distortion = {-0.04, 0.01, 0, 0, 0};
  const core::ImageF32 depth(320, 240, 1, 0.8f);
  const core::Pose T(Eigen::Translation3d(0.025, 0, 0));
  for (auto _ : state) benchmark::DoNotOptimize(sensing::register_depth_to_color(depth, tof, truth_info(), T));
}
BENCHMARK(BM_RegisterDepthToColorOneShot)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RegisterDepthToColorQvga)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
