// SPDX-License-Identifier: BSD-3-Clause
// `wsm calibrate camera | stereo | hand-eye | depth-color`: calibrations from images of a
// calibration board. Each writes a file the rest of wsm reads and reports its residuals.
#include <cstdio>
#include <iostream>
#include <memory>

#include "calibrate_common.h"
#include "commands.h"
#include "json_out.h"
#include "wsm/core/stage_timer.h"
#include "wsm/io/intrinsics.h"
#include "wsm/sensing/stereo_calibration.h"

namespace wsm::cli {

void add_calibrate_hand_eye_command(CLI::App& calibrate, const GlobalOptions& global);
void add_calibrate_depth_color_command(CLI::App& calibrate, const GlobalOptions& global);

namespace {

struct ModelOptions {
  std::string distortion = "plumb_bob";
  bool fix_aspect = false;
  bool fix_principal_point = false;
};

void add_model_options(CLI::App& cmd, ModelOptions& opt) {
  cmd.add_option("--distortion", opt.distortion,
                 "Distortion estimated: none | radial2 (k1 k2) | plumb_bob (k1 k2 p1 p2) | plumb_bob_k3 (wide angle)")
      ->capture_default_str()
      ->check(CLI::IsMember({"none", "radial2", "plumb_bob", "plumb_bob_k3"}));
  cmd.add_flag("--fix-aspect", opt.fix_aspect, "Keep fx = fy");
  cmd.add_flag("--fix-principal-point", opt.fix_principal_point, "Keep the principal point at the image centre");
}

sensing::CameraCalibrationParams model_params(const ModelOptions& opt) {
  sensing::CameraCalibrationParams p;
  p.distortion = opt.distortion == "none"      ? sensing::DistortionModel::none
                 : opt.distortion == "radial2" ? sensing::DistortionModel::radial2
                 : opt.distortion == "plumb_bob_k3" ? sensing::DistortionModel::plumb_bob_k3
                                                    : sensing::DistortionModel::plumb_bob;
  p.fix_aspect_ratio = opt.fix_aspect;
  p.fix_principal_point = opt.fix_principal_point;
  return p;
}

struct CameraOptions {
  std::vector<std::string> images;
  PatternOptions pattern;
  ModelOptions model;
  std::string out;
};

void add_calibrate_camera(CLI::App& calibrate, const GlobalOptions& global) {
  auto* cmd = calibrate.add_subcommand("camera", "Intrinsics and lens distortion of one camera");
  auto opt = std::make_shared<CameraOptions>();
  cmd->add_option("IMAGES", opt->images, "Images of the board, or folders of them (all their images)")->required();
  add_pattern_options(*cmd, opt->pattern);
  add_model_options(*cmd, opt->model);
  cmd->add_option("--out", opt->out, "Write the calibration: ROS camera_info YAML (.json: wsm JSON); wsm info and "
                                     "every --intrinsics option read it")
      ->required();
  cmd->footer(
      "Show the board in 15-30 images, tilted up to 45 degrees, covering the whole image including its corners.\n"
      "Example:\n"
      "  wsm sim --calibration camera --out /tmp/cal && \\\n"
      "    wsm calibrate camera /tmp/cal --pattern 9x6 --square 0.03 --out /tmp/cal/K.yaml");
  cmd->callback([opt, &global] {
    const sensing::PatternSpec spec = pattern_spec(opt->pattern);
    core::StageTimer timer;
    auto detect = timer.scope("detect");
    int width = 0, height = 0;
    const auto views = detect_views(image_list(opt->images, "", "IMAGES"), spec, width, height);
    detect.stop();
    auto solve = timer.scope("calibrate");
    const auto cal = sensing::calibrate_camera(views, spec, width, height, model_params(opt->model));
    solve.stop();
    io::write_intrinsics(opt->out, cal.info);
    nlohmann::json j{{"command", "calibrate camera"},
                     {"pattern", pattern_json(spec)},
                     {"camera", camera_json(cal.info)},
                     {"rms_px", cal.rms_px},
                     {"stddev_px", {{"fx", cal.intrinsics_stddev_px[0]}, {"fy", cal.intrinsics_stddev_px[1]},
                                    {"cx", cal.intrinsics_stddev_px[2]}, {"cy", cal.intrinsics_stddev_px[3]}}},
                     {"views", views_json(cal.views, views)},
                     {"out", opt->out},
                     {"timing_ms", timings_json(timer)}};
    if (global.json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    if (global.quiet) return;
    print_views(j["views"]);
    print_camera("camera:   ", j["camera"]);
    std::printf("stddev:    fx %.2f  fy %.2f  cx %.2f  cy %.2f px\n", cal.intrinsics_stddev_px[0],
                cal.intrinsics_stddev_px[1], cal.intrinsics_stddev_px[2], cal.intrinsics_stddev_px[3]);
    std::printf("residual:  rms %.3f px over the used views\n", cal.rms_px);
    std::printf("wrote:     %s\n", opt->out.c_str());
    std::printf("timing:    %s\n", timing_text(j["timing_ms"]).c_str());
  });
}

struct StereoCalOptions {
  std::vector<std::string> folder;
  std::vector<std::string> left, right;
  PatternOptions pattern;
  ModelOptions model;
  bool fix_intrinsics = false;
  double alpha = 0;
  std::string out;
};

void add_calibrate_stereo(CLI::App& calibrate, const GlobalOptions& global) {
  auto* cmd = calibrate.add_subcommand("stereo", "A stereo rig: both cameras, their relative pose, the rectification");
  auto opt = std::make_shared<StereoCalOptions>();
  cmd->add_option("FOLDER", opt->folder, "A folder of pairs left_*.png / right_*.png (or give --left and --right)")
      ->expected(0, 1);
  cmd->add_option("--left", opt->left, "Left images (or folders), in pair order");
  cmd->add_option("--right", opt->right, "Right images (or folders), in the same order");
  add_pattern_options(*cmd, opt->pattern);
  add_model_options(*cmd, opt->model);
  cmd->add_flag("--fix-intrinsics", opt->fix_intrinsics,
                "Keep each camera's own calibration; estimate only their relative pose");
  cmd->add_option("--alpha", opt->alpha, "Rectification: 0 keeps only valid pixels, 1 keeps all source pixels")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--out", opt->out, "Write the rig (OpenCV YAML: K1 D1 K2 D2 R T R1 R2 P1 P2); wsm stereo --rig reads it")
      ->required();
  cmd->footer(
      "Example:\n"
      "  wsm sim --calibration stereo --out /tmp/rig && \\\n"
      "    wsm calibrate stereo /tmp/rig --pattern 9x6 --square 0.03 --out /tmp/rig/rig.yaml && \\\n"
      "    wsm stereo LEFT RIGHT --rig /tmp/rig/rig.yaml --out cloud.pcd");
  cmd->callback([opt, &global] {
    const sensing::PatternSpec spec = pattern_spec(opt->pattern);
    std::vector<std::string> left, right;
    if (!opt->folder.empty()) {
      if (!opt->left.empty() || !opt->right.empty()) throw std::invalid_argument("give FOLDER or --left/--right, not both");
      left = image_list(opt->folder, "left_", "FOLDER");
      right = image_list(opt->folder, "right_", "FOLDER");
    } else {
      if (opt->left.empty() || opt->right.empty()) throw std::invalid_argument("give FOLDER, or both --left and --right");
      left = image_list(opt->left, "", "--left");
      right = image_list(opt->right, "", "--right");
    }
    if (left.size() != right.size()) {
      throw std::invalid_argument(std::to_string(left.size()) + " left and " + std::to_string(right.size()) +
                                  " right images: give the images in pairs");
    }
    core::StageTimer timer;
    auto detect = timer.scope("detect");
    int wl = 0, hl = 0, wr = 0, hr = 0;
    const auto lv = detect_views(left, spec, wl, hl);
    const auto rv = detect_views(right, spec, wr, hr);
    detect.stop();
    if (wl != wr || hl != hr) throw std::invalid_argument("the left and right images differ in size");
    std::vector<sensing::StereoPatternView> pairs;
    for (std::size_t k = 0; k < lv.size(); ++k) pairs.push_back({lv[k].name, lv[k].detection, rv[k].detection});
    sensing::StereoCalibrationParams params;
    params.camera = model_params(opt->model);
    params.refine_intrinsics = !opt->fix_intrinsics;
    params.alpha = opt->alpha;
    auto solve = timer.scope("calibrate");
    const auto cal = sensing::calibrate_stereo(pairs, spec, wl, hl, params);
    solve.stop();
    sensing::write_stereo_rig(opt->out, cal.rig);
    const auto& r = cal.rig.rectified;
    nlohmann::json j{{"command", "calibrate stereo"},
                     {"pattern", pattern_json(spec)},
                     {"left", camera_json(cal.rig.left)},
                     {"right", camera_json(cal.rig.right)},
                     {"T_left_right", pose_row_major(cal.rig.T_left_right)},
                     {"baseline_m", cal.rig.baseline_m},
                     {"rectified", {{"fx", r.fx}, {"fy", r.fy}, {"cx", r.cx}, {"cy", r.cy}}},
                     {"rms_px", cal.rms_px},
                     {"rectified_row_error_px", cal.rectified_row_error_px},
                     {"pairs", views_json(cal.views, lv)},
                     {"out", opt->out},
                     {"timing_ms", timings_json(timer)}};
    if (global.json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    if (global.quiet) return;
    print_views(j["pairs"]);
    print_camera("left:     ", j["left"]);
    print_camera("right:    ", j["right"]);
    const Eigen::Vector3d t = cal.rig.T_left_right.translation();
    std::printf("rig:       right camera at (%.4f, %.4f, %.4f) m, baseline %.4f m\n", t.x(), t.y(), t.z(),
                cal.rig.baseline_m);
    std::printf("rectified: fx %.2f px, cx %.2f, cy %.2f; rows agree to %.3f px rms\n", r.fx, r.cx, r.cy,
                cal.rectified_row_error_px);
    std::printf("residual:  rms %.3f px\n", cal.rms_px);
    std::printf("wrote:     %s\n", opt->out.c_str());
    std::printf("timing:    %s\n", timing_text(j["timing_ms"]).c_str());
  });
}

}  // namespace

void add_calibrate_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("calibrate", "Calibrate cameras, stereo rigs, depth-to-colour and hand-eye from "
                                              "images of a calibration board");
  cmd->require_subcommand(1);
  add_calibrate_camera(*cmd, global);
  add_calibrate_stereo(*cmd, global);
  add_calibrate_hand_eye_command(*cmd, global);
  add_calibrate_depth_color_command(*cmd, global);
}

}  // namespace wsm::cli
