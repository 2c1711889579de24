// SPDX-License-Identifier: BSD-3-Clause
// `wsm model DATASET --frames A:B:STEP`: the multi-view workspace model (issue 7's path of the
// integrated command): every view registered to the growing model, its planes updated, known
// objects merged across views, and an obstacle octree fused from the registered views.
#include <spdlog/spdlog.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_out.h"
#include "load_input.h"
#include "registration_view.h"
#include "wsm/octree/build.h"
#include "wsm/octree/octomap_file.h"
#include "wsm/scene/workspace_file.h"
#include "wsm/recognize/object_database.h"
#include "wsm/recognize/recognizer.h"
#include "wsm/registration/model_registrar.h"
#include "wsm/scene/object_fusion.h"

namespace wsm::cli {

namespace {

struct ModelOptions {
  std::string input;
  std::string frames = "::";
  std::string method = "features+icp";
  bool guess = false;
  std::string db;
  std::vector<double> target;
  double radius_m = 0.4;
  std::string octree_out;
  std::string out;  ///< workspace model folder (workspace.json, models/, obstacles.bt)
  double min_depth_m = 0.3, max_depth_m = 3.0;
};

double angle_deg(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle() * 180.0 / M_PI; }

// Obstacle points of a view for the octree: not on its planes, not explained by a detection.
std::vector<std::uint8_t> obstacle_mask(const registration::PreparedView& v, const std::vector<std::uint8_t>& explained) {
  std::vector<std::uint8_t> keep(v.cloud.size(), 1);
  for (const planes::ExtractedPlane& p : v.planes) {
    for (const std::uint32_t i : p.inliers) keep[i] = 0;
  }
  for (std::size_t i = 0; i < explained.size() && i < keep.size(); ++i) {
    if (explained[i] != 0) keep[i] = 0;
  }
  return keep;
}

// The fused model as a workspace model: the tracked planes, the merged objects with their
// database meshes and accessible directions (the one nearest the --target point within 10 cm is
// the target), and the octree with its locality sphere.
void write_workspace(const std::string& dir, scene::WorkspaceModel& m, const registration::ModelRegistrar& registrar,
                     const std::vector<scene::FusedObject>& objects, const recognize::Recognizer* recognizer,
                     const std::vector<double>& target, double radius_m) {
  for (std::size_t i = 0; i < registrar.planes().size(); ++i) {
    m.planes.push_back({"plane_" + std::to_string(i), registrar.planes()[i].plane});
  }
  std::optional<Eigen::Vector3d> target_point;
  if (!target.empty()) {
    target_point = Eigen::Vector3d(target[0], target[1], target[2]);
    m.locality = octree::LocalitySphere{*target_point, radius_m};
  }
  int nearest = -1;
  double best = 0.1;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const scene::FusedObject& o = objects[i];
    scene::ModelObject mo;
    mo.id = static_cast<int>(i);
    mo.name = o.model;
    mo.T_world_object = o.T_world_object;
    if (recognizer != nullptr && o.model_index >= 0) {
      const recognize::ObjectEntry& e = recognizer->database().objects[static_cast<std::size_t>(o.model_index)];
      mo.mesh = e.mesh;
      mo.mesh.texture = {};  // the workspace keeps geometry only
      mo.mesh.uvs.clear();
      mo.access = e.access;
    }
    if (target_point) {
      const core::Bounds3 b = mo.mesh.bounds();
      const double d = (o.T_world_object * (0.5 * (b.min + b.max)) - *target_point).norm();
      if (d < best) {
        best = d;
        nearest = static_cast<int>(i);
      }
    }
    m.objects.push_back(std::move(mo));
  }
  if (nearest >= 0) m.objects[static_cast<std::size_t>(nearest)].target = true;
  scene::save_workspace(dir, m);
}

}  // namespace

void add_model_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<ModelOptions>();
  auto* cmd = app.add_subcommand("model", "Build one workspace model from a sequence of views: register each view to "
                                          "the growing model, update the planes, merge known objects across views, "
                                          "fuse an obstacle octree");
  cmd->add_option("input", opt->input, "A dataset folder (7-Scenes, TUM, `wsm sim` scene, ...)")->required();
  cmd->add_option("--frames", opt->frames, "Frames A:B:STEP (B exclusive; default all)")->capture_default_str();
  cmd->add_option("--method", opt->method, "Registration: features, icp or features+icp")
      ->capture_default_str()
      ->check(CLI::IsMember({"features", "icp", "features+icp"}));
  cmd->add_flag("--guess", opt->guess, "Start each view from its camera pose in the input (arm kinematics); the "
                                      "model's world frame is then the input's");
  cmd->add_option("--db", opt->db, "Object database (wsm db build): recognize known objects in each view and merge them");
  cmd->add_option("--target", opt->target, "Fuse an obstacle octree around this point (world frame of the model: the "
                                          "first view's camera frame, or the input's world with --guess), metres")
      ->expected(3);
  cmd->add_option("--radius", opt->radius_m, "Locality sphere radius for --target, metres")->capture_default_str();
  cmd->add_option("--octree-out", opt->octree_out, "Write the fused octree as OctoMap .bt (needs --target)");
  cmd->add_option("--out", opt->out, "Write the workspace model to this folder (workspace.json: planes, objects with "
                                     "their meshes, the octree and locality sphere with --target), for wsm access");
  cmd->add_option("--min-depth", opt->min_depth_m, "Stereo views: nearest depth matched, metres")->capture_default_str();
  cmd->add_option("--max-depth", opt->max_depth_m, "Stereo views: farthest depth matched, metres")->capture_default_str();
  cmd->footer(
      "Example:\n"
      "  wsm model kitchen --frames 0:100:10 --json\n"
      "  wsm sim --out scene --views 5 && wsm db build --sim-catalog --out db && wsm model scene --db db --json\n"
      "Views that do not register are reported and left out. With ground-truth camera poses in the input, each "
      "view's error relative to the first view is reported.");
  cmd->callback([opt, &global] {
    if (!opt->octree_out.empty() && opt->target.empty()) throw std::invalid_argument("--octree-out needs --target x y z");
    if (!(opt->radius_m > 0)) throw std::invalid_argument("--radius must be > 0");
    LoadedInput in = load_input(opt->input, {});
    if (in.kind != InputKind::dataset) {
      throw std::invalid_argument(opt->input + " is not a dataset folder; wsm model registers a sequence of views "
                                               "(use wsm register for two files)");
    }
    const std::vector<std::size_t> frames = parse_frames(opt->frames, in.dataset->size());
    std::unique_ptr<recognize::Recognizer> recognizer;
    if (!opt->db.empty()) recognizer = std::make_unique<recognize::Recognizer>(recognize::load_database(opt->db));
    registration::ModelRegistrarParams mp;
    mp.registration.method = *registration::parse_method(opt->method);
    registration::ModelRegistrar registrar(mp);
    std::vector<scene::FusedObject> objects;
    std::unique_ptr<octree::OctreeBuilder> builder;
    if (!opt->target.empty()) {
      builder = std::make_unique<octree::OctreeBuilder>(
          octree::OctreeParams{}, octree::LocalitySphere{{opt->target[0], opt->target[1], opt->target[2]}, opt->radius_m});
    }
    nlohmann::json views = nlohmann::json::array();
    std::optional<core::Pose> G0, M0;  // first view: input pose and model pose
    std::vector<io::GroundTruthObject> truth_world;  // ground-truth objects in the input's world
    std::vector<double> t_err, r_err;
    double total_ms = 0;
    std::size_t registered = 0;
    for (const std::size_t i : frames) {
      const auto t0 = std::chrono::steady_clock::now();
      ViewInput v = frame_view(in.dataset->read(i), opt->min_depth_m, opt->max_depth_m);
      const registration::ModelStep step =
          registrar.add(v.prepared.view(), opt->guess ? v.T_world_camera : std::nullopt);
      std::vector<std::uint8_t> explained;
      nlohmann::json dets = nlohmann::json::array();
      if (step.registered && recognizer && v.has_image) {
        const recognize::Recognition rec =
            recognizer->recognize({&v.prepared.keypoints, nullptr, &v.prepared.cloud, v.camera});
        scene::merge_detections(objects, rec.detections, step.T_world_view);
        explained = rec.explained;
        for (const auto& d : rec.detections) dets.push_back(d.model);
      }
      if (step.registered && builder && v.camera) {
        builder->add_view(octree::make_view(v.prepared.cloud, *v.camera, step.T_world_view,
                                            obstacle_mask(v.prepared, explained)));
      }
      const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      total_ms += ms;
      registered += step.registered ? 1 : 0;
      nlohmann::json vj = {{"frame", v.name},
                           {"registered", step.registered},
                           {"status", core::to_string(step.result.status)},
                           {"T_world_camera", pose_row_major(step.T_world_view)},
                           {"inliers", step.result.inliers},
                           {"rmse_m", step.result.rmse_m},
                           {"used_planes", step.result.used_planes},
                           {"keypoints", v.prepared.keypoints.size()},
                           {"detections", dets},
                           {"timing_ms", {{"keypoints", v.keypoints_ms}, {"registration", step.result.timing.total_ms},
                                          {"view", ms}}}};
      if (v.T_world_camera) {
        if (!G0) {
          G0 = v.T_world_camera;
          M0 = step.T_world_view;
        }
        for (const auto& g : v.truth) {
          io::GroundTruthObject w = g;
          w.T_camera_object = *v.T_world_camera * g.T_camera_object;  // now world ← object
          if (std::none_of(truth_world.begin(), truth_world.end(), [&](const auto& o) { return o.object_id == g.object_id; })) {
            truth_world.push_back(w);
          }
        }
        const core::Pose truth = G0->inverse() * *v.T_world_camera;
        const core::Pose model = M0->inverse() * step.T_world_view;
        const core::Pose E = truth.inverse() * model;
        // A view left out has no pose of its own to compare (it sits at its start pose).
        vj["error_vs_truth"] = nullptr;
        if (step.registered) {
          vj["error_vs_truth"] = {{"translation_m", E.translation().norm()}, {"rotation_deg", angle_deg(E.linear())}};
          t_err.push_back(E.translation().norm());
          r_err.push_back(angle_deg(E.linear()));
        }
      }
      views.push_back(vj);
      if (!global.quiet && !global.json) {
        std::fprintf(stderr, "%s: %s (%zu inliers, %.0f ms)\n", v.name.c_str(),
                     step.registered ? "registered" : core::to_string(step.result.status).data(), step.result.inliers, ms);
      }
    }
    nlohmann::json planes = nlohmann::json::array();
    for (const planes::TrackedPlane& p : registrar.planes()) {
      nlohmann::json pj = plane_json(p.plane);
      pj["views"] = p.views;
      planes.push_back(pj);
    }
    nlohmann::json objs = nlohmann::json::array();
    for (const scene::FusedObject& o : objects) {
      nlohmann::json oj = {{"model", o.model}, {"T_world_object", pose_row_major(o.T_world_object)}, {"views", o.views},
                           {"matches", o.weight}};
      if (G0) {
        // The object in the input's world: G0 · M0⁻¹ · T_world_object.
        const core::Pose in_truth_world = *G0 * M0->inverse() * o.T_world_object;
        const io::GroundTruthObject* near = nullptr;
        double best = 0.1;
        for (const auto& g : truth_world) {
          const double d = (g.T_camera_object.translation() - in_truth_world.translation()).norm();
          if (g.model == o.model && d < best) {
            best = d;
            near = &g;
          }
        }
        if (near != nullptr) {
          const Eigen::Vector3d e = in_truth_world.translation() - near->T_camera_object.translation();
          const Eigen::Vector3d view_axis = G0->linear().col(2);  // the first camera's optical axis
          oj["error_vs_truth"] = {{"translation_m", e.norm()},
                                  {"depth_m", std::abs(e.dot(view_axis))},
                                  {"rotation_deg", angle_deg(near->T_camera_object.linear().transpose() *
                                                             in_truth_world.linear())},
                                  {"target", near->target}};
        }
      }
      objs.push_back(oj);
    }
    nlohmann::json octree_json = nullptr;
    scene::WorkspaceModel workspace;
    if (builder) {
      const octree::Octree tree = builder->build();
      if (!opt->out.empty()) workspace.obstacles = tree;
      const octree::StateCounts c = tree.counts();
      octree_json = {{"occupied", c.occupied}, {"empty", c.empty}, {"unknown", c.unknown}, {"views", builder->view_count()}};
      if (!opt->octree_out.empty()) {
        octree::write_octomap_bt(tree, opt->octree_out);
        octree_json["file"] = opt->octree_out;
      }
    }
    if (!opt->out.empty()) {
      write_workspace(opt->out, workspace, registrar, objects, recognizer.get(), opt->target, opt->radius_m);
    }
    auto median = [](std::vector<double> x) -> nlohmann::json {
      if (x.empty()) return nullptr;
      std::sort(x.begin(), x.end());
      return x[x.size() / 2];
    };
    auto maximum = [](const std::vector<double>& x) -> nlohmann::json {
      if (x.empty()) return nullptr;
      return *std::max_element(x.begin(), x.end());
    };
    nlohmann::json j = {{"input", opt->input},
                        {"method", opt->method},
                        {"views", views},
                        {"registered", registered},
                        {"planes", planes},
                        {"objects", objs},
                        {"octree", octree_json},
                        {"error_vs_truth",
                         {{"median_translation_m", median(t_err)}, {"max_translation_m", maximum(t_err)},
                          {"median_rotation_deg", median(r_err)}, {"max_rotation_deg", maximum(r_err)}}},
                        {"timing_ms", {{"total", total_ms}}}};
    if (global.json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    if (global.quiet) return;
    std::printf("%zu of %zu views registered by %s, %zu planes, %zu objects, %.0f ms\n", registered, frames.size(),
                opt->method.c_str(), registrar.planes().size(), objects.size(), total_ms);
    if (!t_err.empty()) {
      std::printf("against the input's poses: median %.2f cm, %.2f°; worst %.2f cm, %.2f°\n",
                  j["error_vs_truth"]["median_translation_m"].get<double>() * 100,
                  j["error_vs_truth"]["median_rotation_deg"].get<double>(),
                  j["error_vs_truth"]["max_translation_m"].get<double>() * 100,
                  j["error_vs_truth"]["max_rotation_deg"].get<double>());
    }
    for (const auto& oj : objs) {
      const int seen = oj["views"].get<int>();
      std::printf("  %s seen in %d view%s", oj["model"].get<std::string>().c_str(), seen, seen == 1 ? "" : "s");
      if (oj.contains("error_vs_truth")) {
        std::printf(": %.1f mm from the truth (%.1f mm in depth), %.1f°",
                    oj["error_vs_truth"]["translation_m"].get<double>() * 1000,
                    oj["error_vs_truth"]["depth_m"].get<double>() * 1000,
                    oj["error_vs_truth"]["rotation_deg"].get<double>());
      }
      std::printf("\n");
    }
    if (!octree_json.is_null()) {
      std::printf("octree: %zu occupied, %zu empty, %zu unknown leaves\n", octree_json["occupied"].get<std::size_t>(),
                  octree_json["empty"].get<std::size_t>(), octree_json["unknown"].get<std::size_t>());
    }
  });
}

}  // namespace wsm::cli
