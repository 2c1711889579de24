// SPDX-License-Identifier: BSD-3-Clause
// `wsm calibrate hand-eye` and `wsm calibrate depth-color`: rigid transforms between a camera
// and the gripper, and between a depth camera and a colour camera.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include "calibrate_common.h"
#include "commands.h"
#include "json_out.h"
#include "wsm/core/stage_timer.h"
#include "wsm/io/image_io.h"
#include "wsm/io/intrinsics.h"
#include "wsm/io/pose_list.h"
#include "wsm/sensing/depth_color_calibration.h"
#include "wsm/sensing/hand_eye.h"
#include "wsm/sensing/transform_file.h"

namespace wsm::cli {

namespace {

constexpr double kDeg = 180.0 / M_PI;

void check_camera_size(const io::CameraInfo& camera, int width, int height, const std::string& what) {
  if (camera.camera.width != width || camera.camera.height != height) {
    throw std::invalid_argument(what + " is calibrated for " + std::to_string(camera.camera.width) + "x" +
                                std::to_string(camera.camera.height) + " images, the images are " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
}

struct HandEyeOptions {
  std::vector<std::string> images;
  std::string arm_poses;
  std::string camera;
  PatternOptions pattern;
  std::string method = "park";
  bool refine = false;
  std::string out;
};

struct DepthColorOptions {
  std::vector<std::string> folder;
  std::vector<std::string> color, ir, depth;
  std::string color_camera, depth_camera;
  PatternOptions pattern;
  std::string method = "depth_points";
  double depth_scale = 0.001;
  std::string out;
};

}  // namespace

void add_calibrate_hand_eye_command(CLI::App& calibrate, const GlobalOptions& global) {
  auto* cmd = calibrate.add_subcommand("hand-eye", "Eye-in-hand: the camera's pose on the gripper, from arm poses and "
                                                   "images of a fixed board");
  auto opt = std::make_shared<HandEyeOptions>();
  cmd->add_option("IMAGES", opt->images, "The camera's images of the board at each arm station, or a folder of them")
      ->required();
  cmd->add_option("--arm-poses", opt->arm_poses,
                  "The gripper's pose in the robot base frame at each image: lines NAME x y z qx qy qz qw (or NAME and "
                  "a row-major 4x4), NAME the image's file name")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--camera", opt->camera, "The camera's intrinsics (wsm calibrate camera, or any format wsm info reads)")
      ->required()
      ->check(CLI::ExistingFile);
  add_pattern_options(*cmd, opt->pattern);
  cmd->add_option("--method", opt->method, "Closed form: tsai | park | horaud | andreff | daniilidis")
      ->capture_default_str()
      ->check(CLI::IsMember({"tsai", "park", "horaud", "andreff", "daniilidis"}));
  cmd->add_flag("--refine", opt->refine,
                "Refine by the reprojection error of all corners, the arm poses taken as exact (for arms far more "
                "precise than the camera; with usual kinematic noise the closed form is better)");
  cmd->add_option("--out", opt->out, "Write T_gripper_camera (YAML: T, translation, quaternion, residuals)")->required();
  cmd->footer(
      "Move the arm to 10-20 stations that tilt the camera about different axes (15-45 degrees); pure translations\n"
      "leave the rotation undetermined and are refused.\n"
      "Example:\n"
      "  wsm sim --calibration hand-eye --out /tmp/he && \\\n"
      "    wsm calibrate camera /tmp/he --pattern 9x6 --square 0.03 --out /tmp/he/K.yaml && \\\n"
      "    wsm calibrate hand-eye /tmp/he --arm-poses /tmp/he/arm_poses.txt --camera /tmp/he/K.yaml \\\n"
      "      --pattern 9x6 --square 0.03 --out /tmp/he/hand_eye.yaml");
  cmd->callback([opt, &global] {
    const sensing::PatternSpec spec = pattern_spec(opt->pattern);
    const io::CameraInfo camera = io::read_intrinsics(opt->camera);
    const auto poses = io::read_pose_list(opt->arm_poses);
    std::map<std::string, core::Pose> by_name;
    for (const auto& p : poses) by_name[p.name] = p.pose;
    const auto files = image_list(opt->images, "", "IMAGES");
    core::StageTimer timer;
    auto detect = timer.scope("detect");
    int width = 0, height = 0;
    const auto views = detect_views(files, spec, width, height);
    detect.stop();
    check_camera_size(camera, width, height, opt->camera);
    std::vector<sensing::HandEyePair> pairs;
    for (const auto& v : views) {
      const auto it = by_name.find(v.name);
      if (it == by_name.end()) {
        throw std::invalid_argument(opt->arm_poses + " has no pose for image " + v.name +
                                    " (each line: NAME x y z qx qy qz qw, NAME the image's file name)");
      }
      pairs.push_back({v.name, it->second, v.detection});
    }
    sensing::HandEyeParams params;
    params.method = sensing::parse_hand_eye_method(opt->method);
    params.refine = opt->refine;
    auto solve = timer.scope("calibrate");
    const auto cal = sensing::calibrate_hand_eye(pairs, spec, camera, params);
    solve.stop();
    sensing::TransformRecord record;
    record.parent_frame = "gripper";
    record.child_frame = "camera";
    record.T_parent_child = cal.T_gripper_camera;
    record.method = "hand-eye " + opt->method + (cal.refined ? " + reprojection refinement" : "");
    record.rms_error = cal.reprojection_rms_px;
    record.rms_error_unit = "px";
    sensing::write_transform(opt->out, record);

    nlohmann::json stations = nlohmann::json::array();
    for (std::size_t k = 0; k < cal.pairs.size(); ++k) {
      const auto& r = cal.pairs[k];
      nlohmann::json s{{"name", r.name}, {"used", r.used}};
      if (r.used) {
        s["board_translation_mm"] = r.translation_m * 1000;
        s["board_rotation_deg"] = r.rotation_rad * kDeg;
        s["reprojection_rms_px"] = r.reprojection_rms_px;
      } else {
        s["not_found"] = views[k].detection.reason;
      }
      stations.push_back(s);
    }
    nlohmann::json j{{"command", "calibrate hand-eye"},
                     {"method", opt->method},
                     {"refined", cal.refined},
                     {"T_gripper_camera", transform_json(cal.T_gripper_camera)},
                     {"T_base_board", transform_json(cal.T_base_board)},
                     {"rms_board_translation_mm", cal.rms_translation_m * 1000},
                     {"rms_board_rotation_deg", cal.rms_rotation_rad * kDeg},
                     {"reprojection_rms_px", cal.reprojection_rms_px},
                     {"stations", stations},
                     {"out", opt->out},
                     {"timing_ms", timings_json(timer)}};
    if (global.json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    if (global.quiet) return;
    std::printf("stations (the board pose each implies, against the common one):\n");
    for (const auto& s : stations) {
      if (s["used"].get<bool>()) {
        std::printf("  %-24s %.2f mm, %.3f deg, reprojection %.3f px\n", s["name"].get<std::string>().c_str(),
                    s["board_translation_mm"].get<double>(), s["board_rotation_deg"].get<double>(),
                    s["reprojection_rms_px"].get<double>());
      } else {
        std::printf("  %-24s not used: %s\n", s["name"].get<std::string>().c_str(),
                    s["not_found"].get<std::string>().c_str());
      }
    }
    print_transform("gripper->camera:", j["T_gripper_camera"]);
    print_transform("base->board:    ", j["T_base_board"]);
    std::printf("residual:        rms %.2f mm, %.3f deg between stations; reprojection %.3f px (%s%s)\n",
                cal.rms_translation_m * 1000, cal.rms_rotation_rad * kDeg, cal.reprojection_rms_px,
                opt->method.c_str(), cal.refined ? " + refinement" : "");
    std::printf("wrote:           %s\n", opt->out.c_str());
    std::printf("timing:          %s\n", timing_text(j["timing_ms"]).c_str());
  });
}

void add_calibrate_depth_color_command(CLI::App& calibrate, const GlobalOptions& global) {
  auto* cmd = calibrate.add_subcommand("depth-color", "The depth camera's pose in the colour camera's frame, from "
                                                      "views of a board seen by both");
  auto opt = std::make_shared<DepthColorOptions>();
  cmd->add_option("FOLDER", opt->folder, "A folder of color_*.png, ir_*.png, depth_*.png (or give the lists)")
      ->expected(0, 1);
  cmd->add_option("--color", opt->color, "Colour images, in view order");
  cmd->add_option("--ir", opt->ir, "The depth camera's intensity (IR / amplitude) images, same order");
  cmd->add_option("--depth", opt->depth, "Depth images (16-bit, see --depth-scale), same order");
  cmd->add_option("--color-camera", opt->color_camera, "Colour camera intrinsics (wsm calibrate camera on the colour images)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--depth-camera", opt->depth_camera, "Depth camera intrinsics (wsm calibrate camera on the IR images)")
      ->required()
      ->check(CLI::ExistingFile);
  add_pattern_options(*cmd, opt->pattern);
  cmd->add_option("--method", opt->method,
                  "depth_points: corners lifted to 3D by the depth (seed 003) | board_poses: from both images only")
      ->capture_default_str()
      ->check(CLI::IsMember({"depth_points", "board_poses"}));
  cmd->add_option("--depth-scale", opt->depth_scale, "Metres per unit of the 16-bit depth images")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--out", opt->out, "Write T_color_depth (YAML: T, translation, quaternion, residual)")->required();
  cmd->footer(
      "Example:\n"
      "  wsm sim --calibration depth-color --out /tmp/dc && \\\n"
      "    wsm calibrate camera /tmp/dc/color_*.png --pattern 9x6 --square 0.03 --out /tmp/dc/color.yaml && \\\n"
      "    wsm calibrate camera /tmp/dc/ir_*.png --pattern 9x6 --square 0.03 --out /tmp/dc/depth.yaml && \\\n"
      "    wsm calibrate depth-color /tmp/dc --color-camera /tmp/dc/color.yaml --depth-camera /tmp/dc/depth.yaml \\\n"
      "      --pattern 9x6 --square 0.03 --out /tmp/dc/T_color_depth.yaml");
  cmd->callback([opt, &global] {
    const sensing::PatternSpec spec = pattern_spec(opt->pattern);
    std::vector<std::string> color, ir, depth;
    if (!opt->folder.empty()) {
      color = image_list(opt->folder, "color_", "FOLDER");
      ir = image_list(opt->folder, "ir_", "FOLDER");
      depth = image_list(opt->folder, "depth_", "FOLDER");
    } else {
      if (opt->color.empty() || opt->ir.empty() || opt->depth.empty()) {
        throw std::invalid_argument("give FOLDER, or --color, --ir and --depth");
      }
      color = image_list(opt->color, "", "--color");
      ir = image_list(opt->ir, "", "--ir");
      depth = image_list(opt->depth, "", "--depth");
    }
    if (color.size() != ir.size() || color.size() != depth.size()) {
      throw std::invalid_argument(std::to_string(color.size()) + " colour, " + std::to_string(ir.size()) + " IR and " +
                                  std::to_string(depth.size()) + " depth images: give one of each per view");
    }
    const io::CameraInfo color_camera = io::read_intrinsics(opt->color_camera);
    const io::CameraInfo depth_camera = io::read_intrinsics(opt->depth_camera);
    core::StageTimer timer;
    auto detect = timer.scope("detect");
    int wc = 0, hc = 0, wi = 0, hi = 0;
    const auto cv_views = detect_views(color, spec, wc, hc);
    const auto ir_views = detect_views(ir, spec, wi, hi);
    detect.stop();
    check_camera_size(color_camera, wc, hc, opt->color_camera);
    check_camera_size(depth_camera, wi, hi, opt->depth_camera);
    io::DepthReadParams depth_params;
    depth_params.metres_per_unit = opt->depth_scale;
    std::vector<sensing::DepthColorView> views;
    for (std::size_t k = 0; k < color.size(); ++k) {
      views.push_back({cv_views[k].name, cv_views[k].detection, ir_views[k].detection,
                       io::read_depth_image(depth[k], depth_params)});
    }
    sensing::DepthColorParams params;
    params.method = sensing::parse_depth_color_method(opt->method);
    auto solve = timer.scope("calibrate");
    const auto cal = sensing::calibrate_depth_to_color(views, spec, color_camera, depth_camera, params);
    solve.stop();
    sensing::TransformRecord record;
    record.parent_frame = "color_camera";
    record.child_frame = "depth_camera";
    record.T_parent_child = cal.T_color_depth;
    record.method = "depth-color " + opt->method;
    record.rms_error = cal.reprojection_rms_px;
    record.rms_error_unit = "px";
    sensing::write_transform(opt->out, record);
    nlohmann::json j{{"command", "calibrate depth-color"},
                     {"method", opt->method},
                     {"T_color_depth", transform_json(cal.T_color_depth)},
                     {"reprojection_rms_px", cal.reprojection_rms_px},
                     {"points", cal.points},
                     {"views", views_json(cal.views, cv_views)},
                     {"out", opt->out},
                     {"timing_ms", timings_json(timer)}};
    if (global.json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    if (global.quiet) return;
    print_views(j["views"]);
    print_transform("colour->depth:", j["T_color_depth"]);
    std::printf("residual:      rms %.3f px in the colour image over %d corners (%s)\n", cal.reprojection_rms_px,
                cal.points, opt->method.c_str());
    std::printf("wrote:         %s\n", opt->out.c_str());
    std::printf("timing:        %s\n", timing_text(j["timing_ms"]).c_str());
  });
}

}  // namespace wsm::cli
