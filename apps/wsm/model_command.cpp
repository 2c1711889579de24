// SPDX-License-Identifier: BSD-3-Clause
// `wsm model INPUT...`: the integrated cycle on real input (issue 10): every view through the
// modelling pipeline (keypoints, planes, registration into the growing model, recognition,
// masking, octree), then on the fused model the target's accessibility and the pick plan, and
// the outputs; with an evaluation when the input is a `wsm sim` folder.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cycle_run.h"
#include "wsm/io/pose_list.h"
#include "wsm/registration/register_views.h"
#include "wsm/sensing/transform_file.h"

namespace wsm::cli {

namespace fs = std::filesystem;

void add_model_command(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::vector<std::string> inputs;
    std::string frames;
    std::string db;
    std::string target;
    std::vector<double> target_at;
    std::string out;
    std::string config;
    std::string arm_poses;
    std::string hand_eye;
    std::string robot;
    std::string method;
    bool guess = false;
    bool no_plan = false;
    double radius_m = 0;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("model", "Build one workspace model from views (register each to the growing model, "
                                          "planes, known objects, obstacle octree), then find how to reach the target "
                                          "and plan the pick; write the model and the report");
  cmd->add_option("inputs", opt->inputs, "Dataset folders (7-Scenes, TUM, BOP, wsm sim, PCD sequences) or cloud "
                                         "files (PCD, PLY), one view each")
      ->required();
  cmd->add_option("--frames", opt->frames, "Frames of the dataset folders, A:B:STEP (B exclusive; default all)");
  cmd->add_option("--db", opt->db, "Object database (wsm db build): recognize its objects and replace them by their "
                                   "models");
  cmd->add_option("--target", opt->target, "The target: a database object's name (wsm db info DIR lists them)");
  cmd->add_option("--target-at", opt->target_at, "Or the target's position, world frame of the model, metres: the "
                                                 "object nearest it within 10 cm, else the octree's centre")
      ->expected(3);
  cmd->add_option("--radius", opt->radius_m, "Locality sphere radius, metres (default: estimated from the obstacles "
                                             "around the target)");
  cmd->add_flag("--guess", opt->guess, "Start each view from its camera pose in the input (the arm's kinematics); "
                                      "the model's world is then the input's. Default: registration alone, the first "
                                      "view's camera frame is the world");
  cmd->add_option("--method", opt->method, "Registration: features, icp or features+icp (default)")
      ->check(CLI::IsMember({"features", "icp", "features+icp"}));
  cmd->add_option("--arm-poses", opt->arm_poses,
                  "Eye-in-hand camera: the gripper's pose in the robot base frame at each view, in view order (lines "
                  "NAME x y z qx qy qz qw); with --hand-eye, the views start from these camera poses (as --guess)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--hand-eye", opt->hand_eye, "The camera on the gripper, T_gripper_camera (wsm calibrate hand-eye)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--config", opt->config, "Configuration file (wsm config --print-defaults); options override it");
  cmd->add_option("--robot", opt->robot, "The arm's URDF (default: the built-in 7-joint arm)");
  cmd->add_flag("--no-plan", opt->no_plan, "Model only: no accessibility analysis, no pick plan");
  cmd->add_option("--out", opt->out, "Output folder (replaced): workspace.json, scene.glb, obstacles.bt, plan.json, "
                                     "timings.csv, summary.json, report.html");
  cmd->footer(
      "Examples:\n"
      "  wsm model table_scene_mug_stereo_textured.pcd --out mug\n"
      "  wsm model sevenscenes_redkitchen --frames 0:100:10 --out kitchen\n"
      "  wsm sim --out scene --views 5 && wsm db build --sim-catalog --out db &&\n"
      "    wsm model scene --db db --target cereal_box --guess --out model && wsm view model\n"
      "Views that do not register are reported and left out. A wsm sim folder is also evaluated against its "
      "ground truth; other inputs with camera poses get the registration error against them.");
  cmd->callback([opt, &global] {
    CycleRequest rq;
    if (!opt->config.empty()) rq.config = cycle::load_config(opt->config);
    rq.config.model.use_camera_poses = opt->guess;
    if (!opt->method.empty()) rq.config.model.registration.registration.method = *registration::parse_method(opt->method);
    if (opt->radius_m != 0) {
      if (!(opt->radius_m > 0) || !std::isfinite(opt->radius_m)) throw std::invalid_argument("--radius must be > 0");
      rq.config.model.locality_radius_m = opt->radius_m;
    }
    if (!opt->target.empty() && !opt->target_at.empty()) throw std::invalid_argument("--target and --target-at: give one");
    if (!opt->target.empty() && opt->db.empty()) {
      throw std::invalid_argument("--target " + opt->target + " names a database object: give the database with --db DIR");
    }
    rq.target.model = opt->target;
    if (!opt->target_at.empty()) {
      rq.target.point = Eigen::Vector3d(opt->target_at[0], opt->target_at[1], opt->target_at[2]);
      if (!rq.target.point->allFinite()) throw std::invalid_argument("--target-at must be three finite numbers");
    }
    rq.db = opt->db;
    rq.robot = opt->robot;
    rq.plan = !opt->no_plan;
    rq.views = list_views(opt->inputs, opt->frames);
    if (opt->arm_poses.empty() != opt->hand_eye.empty()) {
      throw std::invalid_argument("--arm-poses and --hand-eye go together: the camera pose is gripper pose x hand-eye");
    }
    if (!opt->hand_eye.empty()) {
      const sensing::TransformRecord X = sensing::read_transform(opt->hand_eye);
      if (X.parent_frame != "gripper" || X.child_frame != "camera") {
        throw std::invalid_argument(opt->hand_eye + " holds " + X.parent_frame + " -> " + X.child_frame +
                                    ", not gripper -> camera (write it with wsm calibrate hand-eye)");
      }
      rq.T_gripper_camera = X.T_parent_child;
      for (const auto& p : io::read_pose_list(opt->arm_poses)) rq.T_base_gripper.push_back(p.pose);
      rq.config.model.use_camera_poses = true;
    }
    rq.input = opt->inputs.front() + (opt->inputs.size() > 1 ? " (+" + std::to_string(opt->inputs.size() - 1) + ")" : "");
    if (opt->inputs.size() == 1 && fs::exists(fs::path(opt->inputs.front()) / "scene.json")) rq.truth = opt->inputs.front();
    const cycle::CycleRecord record = run_cycle(rq, global);
    if (!opt->out.empty()) cycle::write_outputs(opt->out, record, viewer_assets_or_warn());
    print_cycle(record, global);
    if (!opt->out.empty() && !global.quiet && !global.json) {
      std::printf("wrote %s (open it with: wsm view %s)\n", opt->out.c_str(), opt->out.c_str());
    }
  });
}

}  // namespace wsm::cli
