// SPDX-License-Identifier: BSD-3-Clause
// `wsm register A B`: the rigid transform T_a_b taking B's coordinates into A's (seeds 000 §3.4,
// 001 §VI): SIFT + plane features, ICP, or features refined by ICP.
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_out.h"
#include "registration_view.h"
#include "wsm/core/status.h"

namespace wsm::cli {

namespace {

struct RegisterOptions {
  std::string a, b;
  std::size_t frame_a = 0, frame_b = 0;
  std::string method = "auto";
  bool guess = false;
  bool no_planes = false;
  double max_distance_m = 0.05;
  double min_depth_m = 0.3, max_depth_m = 3.0;
  std::uint64_t seed = 1;
};

nlohmann::json covariance_json(const Eigen::Matrix<double, 6, 6>& C) {
  nlohmann::json sd = nlohmann::json::array();
  for (int i = 0; i < 6; ++i) {
    const double v = C(i, i);
    if (std::isfinite(v) && v >= 0) {
      sd.push_back(std::sqrt(v));
    } else {
      sd.push_back(nullptr);  // unconstrained
    }
  }
  nlohmann::json full = nlohmann::json::array();
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) full.push_back(std::isfinite(C(r, c)) ? nlohmann::json(C(r, c)) : nlohmann::json(nullptr));
  }
  return {{"order", "rx ry rz (rad) tx ty tz (m), a correction applied on the left of T_a_b"},
          {"std_dev", sd},
          {"matrix", full}};
}

}  // namespace

void add_register_command(CLI::App& app, const GlobalOptions& global) {
  auto opt = std::make_shared<RegisterOptions>();
  auto* cmd = app.add_subcommand("register", "Register view B onto view A: the transform T_a_b taking B's coordinates "
                                             "into A's (SIFT + planes, ICP, or both)");
  cmd->add_option("a", opt->a, "The target view: anything `wsm info` reads (a dataset folder with --frame-a, a cloud, "
                               "a `wsm sim` view)")->required();
  cmd->add_option("b", opt->b, "The view to move onto A (same kinds; may be the same folder with --frame-b)")->required();
  cmd->add_option("--frame-a", opt->frame_a, "Frame of A when A is a dataset folder")->capture_default_str();
  cmd->add_option("--frame-b", opt->frame_b, "Frame of B when B is a dataset folder")->capture_default_str();
  cmd->add_option("--method", opt->method,
                  "features: SIFT keypoints on the planes of A, matched, RANSAC + Horn, refined with the planes; "
                  "icp: point-to-plane ICP; features+icp: features, then ICP from their result; auto: features+icp "
                  "when both views have images, else icp")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "features", "icp", "features+icp"}));
  cmd->add_flag("--guess", opt->guess, "Start from the inputs' camera poses (arm kinematics, or a dataset's poses): "
                                      "T_a_b = inverse(T_world_a) · T_world_b");
  cmd->add_flag("--no-planes", opt->no_planes, "Features: match all keypoints of A, not only those on its planes");
  cmd->add_option("--max-distance", opt->max_distance_m, "ICP: point pairs farther apart are rejected, metres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--min-depth", opt->min_depth_m, "Stereo views: nearest depth matched, metres")->capture_default_str();
  cmd->add_option("--max-depth", opt->max_depth_m, "Stereo views: farthest depth matched, metres")->capture_default_str();
  cmd->add_option("--seed", opt->seed, "RANSAC's random seed")->capture_default_str();
  cmd->footer(
      "Examples:\n"
      "  wsm register kitchen kitchen --frame-a 0 --frame-b 10 --json\n"
      "  wsm register bun000.ply bun045.ply --method icp\n"
      "The result is printed with status ok, not_found (no consistent transform: too little overlap or texture; try "
      "--method icp, with --guess when the views have poses) or too_few_points. When both inputs carry camera poses "
      "(datasets, `wsm sim`), the error against them is printed too.");
  cmd->callback([opt, &global] {
    ViewInput a = load_view_input(opt->a, {}, opt->frame_a, "--frame-a", opt->min_depth_m, opt->max_depth_m);
    ViewInput b = load_view_input(opt->b, {}, opt->frame_b, "--frame-b", opt->min_depth_m, opt->max_depth_m);
    registration::RegisterParams params;
    if (opt->method == "auto") {
      params.method = a.has_image && b.has_image ? registration::Method::features_icp : registration::Method::icp;
    } else {
      params.method = *registration::parse_method(opt->method);
    }
    if (params.method != registration::Method::icp) {
      for (const ViewInput* v : {&a, &b}) {
        if (!v->has_image) {
          throw std::invalid_argument(v->name + " has no image registered with its points, so it has no SIFT "
                                                "features: use --method icp");
        }
      }
    }
    params.features.use_planes = !opt->no_planes;
    params.features.seed = opt->seed;
    params.icp.max_correspondence_m = opt->max_distance_m;
    std::optional<core::Pose> initial;
    if (opt->guess) {
      if (!a.T_world_camera || !b.T_world_camera) {
        throw std::invalid_argument("--guess needs camera poses in both inputs; " +
                                    (a.T_world_camera ? b.name : a.name) + " has none");
      }
      initial = a.T_world_camera->inverse() * *b.T_world_camera;
    }
    const registration::RegistrationResult r =
        registration::register_views(a.prepared.view(), b.prepared.view(), params, initial);
    nlohmann::json truth = nullptr;
    if (a.T_world_camera && b.T_world_camera) {
      const core::Pose T_true = a.T_world_camera->inverse() * *b.T_world_camera;
      const core::Pose E = T_true.inverse() * r.T_target_source;
      truth = {{"T_a_b", pose_row_major(T_true)},
               {"translation_error_m", E.translation().norm()},
               {"rotation_error_deg", Eigen::AngleAxisd(E.linear()).angle() * 180.0 / M_PI}};
    }
    const nlohmann::json timing = {{"keypoints_a", a.keypoints_ms}, {"keypoints_b", b.keypoints_ms},
                                   {"planes_a", a.prepared.planes_ms}, {"planes_b", b.prepared.planes_ms},
                                   {"match", r.timing.match_ms},       {"ransac", r.timing.ransac_ms},
                                   {"refine", r.timing.refine_ms},     {"icp", r.timing.icp_ms},
                                   {"registration", r.timing.total_ms}};
    nlohmann::json j = {{"a", a.name},
                        {"b", b.name},
                        {"method", registration::to_string(params.method)},
                        {"status", core::to_string(r.status)},
                        {"T_a_b", pose_row_major(r.T_target_source)},
                        {"inliers", r.inliers},
                        {"rmse_m", r.rmse_m},
                        {"converged", r.converged},
                        {"iterations", r.iterations},
                        {"keypoints", {{"a", a.prepared.keypoints.size()}, {"b", b.prepared.keypoints.size()}}},
                        {"planes", {{"a", a.prepared.planes.size()}, {"b", b.prepared.planes.size()}}},
                        {"matches", r.matches},
                        {"keypoint_inliers", r.keypoint_inliers},
                        {"ransac_draws", r.ransac_draws},
                        {"hypotheses", r.hypotheses},
                        {"overlap", r.overlap >= 0 ? nlohmann::json(r.overlap) : nlohmann::json(nullptr)},
                        {"planar_keypoints", r.planar_keypoints},
                        {"used_planes", r.used_planes},
                        {"plane_pairs", r.plane_pairs},
                        {"initial_guess", initial.has_value()},
                        {"covariance", covariance_json(r.covariance)},
                        {"ground_truth", truth},
                        {"timing_ms", timing}};
    if (global.json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    if (global.quiet) return;
    std::printf("%s: %s onto %s by %s\n", core::to_string(r.status).data(), b.name.c_str(), a.name.c_str(),
                std::string(registration::to_string(params.method)).c_str());
    std::printf("T_a_b =\n");
    for (int row = 0; row < 4; ++row) {
      const auto m = r.T_target_source.matrix();
      std::printf("  % .6f % .6f % .6f % .6f\n", m(row, 0), m(row, 1), m(row, 2), m(row, 3));
    }
    std::printf("%zu inliers, RMSE %.2f mm, %d iterations, %.1f ms", r.inliers, r.rmse_m * 1000, r.iterations,
                r.timing.total_ms);
    if (params.method != registration::Method::icp) {
      std::printf("; %zu matches, %s, %zu plane pairs", r.matches,
                  r.used_planes ? "keypoints on A's planes" : "all keypoints of A", r.plane_pairs);
    }
    std::printf("\n");
    if (!truth.is_null()) {
      std::printf("against the inputs' poses: %.2f cm, %.2f°\n", truth["translation_error_m"].get<double>() * 100,
                  truth["rotation_error_deg"].get<double>());
    }
    if (r.status == core::StatusCode::not_found) {
      std::printf("no consistent transform: too little overlap or texture; try --method icp%s\n",
                  a.T_world_camera && b.T_world_camera && !opt->guess ? " --guess" : "");
    }
  });
}

}  // namespace wsm::cli
