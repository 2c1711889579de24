// SPDX-License-Identifier: BSD-3-Clause
// Calibration accuracy against the simulator's truth, as a user runs it: each wsm sim
// --calibration data set is written to a folder, its images are read back, the board is found
// and the calibration run; the errors against the rendering's exact parameters are printed for
// every seed, with their medians (issue 12's goals: intrinsics 0.5 %, baseline 1 mm, hand-eye
// 2 mm / 0.2°).
// Usage: eval_calibration [SEEDS (default 3)] [camera: the camera data sets only]
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "wsm/io/image_io.h"
#include "wsm/io/pose_list.h"
#include "wsm/render/renderer.h"
#include "wsm/sensing/camera_calibration.h"
#include "wsm/sensing/depth_color_calibration.h"
#include "wsm/sensing/hand_eye.h"
#include "wsm/sensing/stereo_calibration.h"
#include "wsm/sim/calibration_dataset.h"

namespace {

using namespace wsm;
namespace fs = std::filesystem;
constexpr double kDeg = 180.0 / M_PI;

sensing::PatternSpec pattern() {
  sensing::PatternSpec spec;
  spec.cols = 9;
  spec.rows = 6;
  spec.square_m = 0.03;
  return spec;
}

std::vector<sensing::PatternView> detect(const fs::path& dir, const std::string& prefix, int count) {
  std::vector<sensing::PatternView> views;
  char name[64];
  for (int k = 0; k < count; ++k) {
    std::snprintf(name, sizeof name, "%s_%03d.png", prefix.c_str(), k);
    views.push_back({name, sensing::detect_pattern(io::read_image(dir / name), pattern())});
  }
  return views;
}

// Largest relative error of fx, fy, cx, cy, percent.
double intrinsics_error_percent(const io::CameraInfo& got, const sim::DistortedCamera& truth) {
  const auto& a = got.camera;
  const auto& b = truth.camera;
  return 100 * std::max({std::abs(a.fx / b.fx - 1), std::abs(a.fy / b.fy - 1), std::abs(a.cx / b.cx - 1),
                         std::abs(a.cy / b.cy - 1)});
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? std::nan("") : v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  const int seeds = argc > 1 ? std::atoi(argv[1]) : 3;
  const bool camera_only = argc > 2 && std::string(argv[2]) == "camera";
  const fs::path root = fs::temp_directory_path() / "wsm_eval_calibration";
  render::Renderer renderer;
  std::vector<double> cam_err, stereo_err, stereo_rot, he_t, he_r, he_t_closed, he_r_closed, dc_t[2], dc_r[2];
  std::printf("%-5s %-12s %s\n", "seed", "kind", "error against the truth");
  for (int seed = 1; seed <= seeds; ++seed) {
    sim::CalibrationDatasetParams p;
    p.seed = static_cast<std::uint64_t>(seed);
    {  // camera
      p.kind = sim::CalibrationKind::camera;
      const fs::path dir = root / "camera";
      const auto info = sim::write_calibration_dataset(renderer, dir, p);
      const auto cal = sensing::calibrate_camera(detect(dir, "view", info.views), pattern(), 640, 480);
      cam_err.push_back(intrinsics_error_percent(cal.info, p.camera));
      const auto& c = cal.info.camera;
      const auto& t = p.camera.camera;
      std::printf("%-5d %-12s fx fy cx cy within %.3f %% (%+.2f %+.2f %+.2f %+.2f px; sd %.2f %.2f %.2f %.2f), rms %.3f px\n",
                  seed, "camera", cam_err.back(), c.fx - t.fx, c.fy - t.fy, c.cx - t.cx, c.cy - t.cy,
                  cal.intrinsics_stddev_px[0], cal.intrinsics_stddev_px[1], cal.intrinsics_stddev_px[2],
                  cal.intrinsics_stddev_px[3], cal.rms_px);
    }
    if (camera_only) continue;
    {  // stereo
      p.kind = sim::CalibrationKind::stereo;
      const fs::path dir = root / "stereo";
      const auto info = sim::write_calibration_dataset(renderer, dir, p);
      const auto left = detect(dir, "left", info.views), right = detect(dir, "right", info.views);
      std::vector<sensing::StereoPatternView> pairs;
      for (int k = 0; k < info.views; ++k) pairs.push_back({left[k].name, left[k].detection, right[k].detection});
      const auto cal = sensing::calibrate_stereo(pairs, pattern(), 640, 480);
      stereo_err.push_back(std::abs(cal.rig.baseline_m - p.T_left_right.translation().norm()) * 1000);
      stereo_rot.push_back(core::rotation_error_rad(cal.rig.T_left_right, p.T_left_right) * kDeg);
      std::printf("%-5d %-12s baseline %.3f mm off, rotation %.4f deg, rectified rows %.3f px, intrinsics %.3f / %.3f %%\n",
                  seed, "stereo", stereo_err.back(), stereo_rot.back(), cal.rectified_row_error_px,
                  intrinsics_error_percent(cal.rig.left, p.camera), intrinsics_error_percent(cal.rig.right, p.right_camera));
    }
    {  // hand-eye: intrinsics from the same images first, as a user would
      p.kind = sim::CalibrationKind::hand_eye;
      const fs::path dir = root / "hand-eye";
      const auto info = sim::write_calibration_dataset(renderer, dir, p);
      const auto views = detect(dir, "view", info.views);
      const auto camera = sensing::calibrate_camera(views, pattern(), 640, 480).info;
      const auto arm = io::read_pose_list(dir / "arm_poses.txt");
      std::vector<sensing::HandEyePair> pairs;
      for (int k = 0; k < info.views; ++k) pairs.push_back({views[k].name, arm[k].pose, views[k].detection});
      for (const bool refine : {false, true}) {
        sensing::HandEyeParams hp;
        hp.refine = refine;
        const auto cal = sensing::calibrate_hand_eye(pairs, pattern(), camera, hp);
        const double t = core::translation_error_m(cal.T_gripper_camera, p.T_gripper_camera) * 1000;
        const double r = core::rotation_error_rad(cal.T_gripper_camera, p.T_gripper_camera) * kDeg;
        (refine ? he_t : he_t_closed).push_back(t);
        (refine ? he_r : he_r_closed).push_back(r);
        std::printf("%-5d %-12s %s: %.3f mm, %.4f deg (stations %.2f mm rms)\n", seed, "hand-eye",
                    refine ? "park + refinement" : "park", t, r, cal.rms_translation_m * 1000);
      }
    }
    {  // depth-color: both cameras' intrinsics from their own images, then the extrinsics
      p.kind = sim::CalibrationKind::depth_color;
      const fs::path dir = root / "depth-color";
      const auto info = sim::write_calibration_dataset(renderer, dir, p);
      const auto color = detect(dir, "color", info.views), ir = detect(dir, "ir", info.views);
      const auto color_camera = sensing::calibrate_camera(color, pattern(), 640, 480).info;
      const auto depth_camera = sensing::calibrate_camera(ir, pattern(), 320, 240).info;
      std::vector<sensing::DepthColorView> views;
      char name[64];
      for (int k = 0; k < info.views; ++k) {
        std::snprintf(name, sizeof name, "depth_%03d.png", k);
        views.push_back({color[k].name, color[k].detection, ir[k].detection, io::read_depth_image(dir / name)});
      }
      int m = 0;
      for (const auto method : {sensing::DepthColorMethod::depth_points, sensing::DepthColorMethod::board_poses}) {
        sensing::DepthColorParams dp;
        dp.method = method;
        const auto cal = sensing::calibrate_depth_to_color(views, pattern(), color_camera, depth_camera, dp);
        dc_t[m].push_back(core::translation_error_m(cal.T_color_depth, p.T_color_depth) * 1000);
        dc_r[m].push_back(core::rotation_error_rad(cal.T_color_depth, p.T_color_depth) * kDeg);
        std::printf("%-5d %-12s %s: %.3f mm, %.4f deg, rms %.3f px over %d corners (TOF intrinsics %.3f %%)\n", seed,
                    "depth-color", std::string(sensing::to_string(method)).c_str(), dc_t[m].back(), dc_r[m].back(),
                    cal.reprojection_rms_px, cal.points, intrinsics_error_percent(depth_camera, p.depth_camera));
        ++m;
      }
    }
  }
  std::printf("\nmedians over %d seeds:\n", seeds);
  std::printf("  camera intrinsics        %.3f %% (goal 0.5 %%)\n", median(cam_err));
  std::printf("  stereo baseline          %.3f mm, rotation %.4f deg (goal 1 mm)\n", median(stereo_err), median(stereo_rot));
  std::printf("  hand-eye park            %.3f mm, %.4f deg\n", median(he_t_closed), median(he_r_closed));
  std::printf("  hand-eye park + refine   %.3f mm, %.4f deg (goal 2 mm, 0.2 deg)\n", median(he_t), median(he_r));
  std::printf("  depth-color depth_points %.3f mm, %.4f deg\n", median(dc_t[0]), median(dc_r[0]));
  std::printf("  depth-color board_poses  %.3f mm, %.4f deg\n", median(dc_t[1]), median(dc_r[1]));
  fs::remove_all(root);
  return 0;
}
