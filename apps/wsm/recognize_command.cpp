// SPDX-License-Identifier: BSD-3-Clause
// `wsm recognize`: known objects and their 6D poses in one view (seeds 000 §3.2, 002 §IV-A).
#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_out.h"
#include "load_input.h"
#include "recognize_cad.h"
#include "view_keypoints.h"
#include "wsm/core/depth_to_cloud.h"
#include "wsm/core/stage_timer.h"
#include "wsm/features/keypoints.h"
#include "wsm/recognize/recognizer.h"
#include "wsm/segment/search_space.h"

namespace wsm::cli {

namespace {

struct RecognizeOptions {
  std::string input;
  RgbdOptions rgbd;
  std::string db;
  std::string right;        ///< a stereo pair: INPUT is the left image
  double baseline_m = 0;
  std::size_t frame = 0;
  bool world = false;
  bool no_search_space = false;
  double object_height_m = 0;  ///< 0: the tallest database object
  double min_depth_m = 0.3, max_depth_m = 3.0;
  recognize::RecognizeParams params{};
  std::string method = "auto";  ///< sift, cad, auto
  CadOptions cad{};
  std::vector<double> distance{};
};

/// What recognition needs from the input: an image, an organized cloud registered with it, and
/// for stereo the right image.
struct View {
  core::ImageU8 image;
  core::ImageU8 right;
  double baseline_m = 0;
  core::Cloud cloud;
  std::optional<core::PinholeCamera> camera;
  std::optional<core::Pose> T_world_camera;
  std::vector<io::GroundTruthObject> truth;
  std::string frame = "camera";  ///< "cloud" for cloud files: their own frame (PCD VIEWPOINT)
};

View load_view(const RecognizeOptions& o, core::StageTimer& timer) {
  auto stage = timer.scope("load");
  if (!o.right.empty()) {
    if (o.rgbd.intrinsics.empty()) throw std::invalid_argument("--right needs --intrinsics and --baseline (the pair's calibration)");
    StereoPairInput pair = read_stereo_pair(o.input, o.right, o.rgbd.intrinsics, o.baseline_m);
    View v;
    v.image = std::move(pair.left);
    v.right = std::move(pair.right);
    v.camera = pair.camera;
    v.baseline_m = pair.baseline_m;
    return v;
  }
  LoadedInput in = load_input_frame(o.input, o.rgbd, o.frame);
  View v;
  if (in.kind == InputKind::mesh) throw std::invalid_argument(o.input + " is a mesh; recognize needs an image and depth");
  if (in.kind == InputKind::dataset || in.kind == InputKind::rgbd) {
    io::Frame& f = in.first_frame;
    v.image = f.color;
    v.right = f.right;
    v.baseline_m = f.baseline_m;
    v.camera = f.camera;
    v.T_world_camera = f.T_world_camera;
    v.truth = f.objects;
    if (v.right.empty()) v.cloud = std::move(in.cloud);
  } else {
    if (!in.cloud.is_organized() || !in.cloud.has_colors()) {
      throw std::invalid_argument(o.input + " is not an organized coloured cloud; recognize needs an image registered "
                                  "with depth (an organized RGB cloud, an RGB-D pair, or a dataset folder)");
    }
    v.image = core::color_image(in.cloud);
    v.cloud = std::move(in.cloud);
    v.frame = "cloud";
    spdlog::warn("{}: no intrinsics with a cloud file, so detections are not checked against the depth image and "
                 "feature scales are not compared; an RGB-D pair or dataset folder gets both", o.input);
  }
  if (v.image.empty()) throw std::invalid_argument(o.input + " has no colour image to detect SIFT features in");
  return v;
}

}  // namespace

void add_recognize_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("recognize", "Recognize known objects and their 6D poses (3D SIFT + triangle constraint; CAD edges for textureless ones)");
  auto opt = std::make_shared<RecognizeOptions>();
  cmd->add_option("input", opt->input, "An organized RGB cloud (.pcd), an RGB-D pair (--depth/--color), a dataset or "
                                       "`wsm sim` folder (RGB-D or stereo views)");
  opt->rgbd.add_to(*cmd);
  cmd->add_option("--db", opt->db, "Object database folder (wsm db build)")->required();
  cmd->add_option("--right", opt->right, "A rectified stereo pair: INPUT is the left image, this the right one "
                                         "(with --intrinsics of the left camera and --baseline)");
  cmd->add_option("--min-depth", opt->min_depth_m, "Stereo: nearest depth matched, metres")->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--max-depth", opt->max_depth_m, "Stereo: farthest depth matched, metres")->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--baseline", opt->baseline_m, "Stereo baseline, metres (the right camera along the left's +x)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--frame", opt->frame, "Frame of a dataset folder")->capture_default_str();
  cmd->add_flag("--world", opt->world, "Report poses in the world frame (inputs with a camera pose)");
  cmd->add_flag("--no-search-space", opt->no_search_space,
                "Match every keypoint, not only those within the object height above the table");
  cmd->add_option("--object-height", opt->object_height_m, "Search-space height above the table, metres (default: "
                                                           "the tallest database object + 2 cm)");
  cmd->add_flag("!--no-triangle", opt->params.triangle_constraint,
                "Skip the 3D triangle constraint (ablation: all ratio-test matches fit one pose)");
  cmd->add_flag("!--no-icp", opt->params.icp, "Keep the feature pose (no ICP refinement on the scene points)");
  cmd->add_option("--min-matches", opt->params.min_matches, "Verified matches for a detection")
      ->capture_default_str()
      ->check(CLI::Range(3, 1000));
  cmd->add_option("--ratio", opt->params.ratio, "Descriptor ratio test")->capture_default_str()->check(CLI::Range(0.1, 1.0));
  cmd->add_option("--threads", opt->params.threads, "Worker threads (0: all cores)")->capture_default_str();
  cmd->add_option("--method", opt->method,
                  "sift: 3D SIFT features; cad: CAD-model edges (textureless objects, seed 003); auto: SIFT, and "
                  "CAD for the models with fewer than 500 SIFT features")
      ->capture_default_str()
      ->check(CLI::IsMember({"sift", "cad", "auto"}));
  cmd->add_flag("--whole-image", opt->cad.whole_image,
                "CAD: search the whole image, not only the regions of the object clusters on the table");
  cmd->add_option("--distance", opt->distance,
                  "CAD without depth (or --whole-image): nearest and farthest object distance, metres")
      ->expected(2);
  cmd->footer(
      "Prints each detection: model, pose T (4x4 row-major, camera frame or --world), verified\n"
      "matches, ICP RMSE, score. Examples:\n"
      "  wsm db build --sim-catalog --out db && wsm sim --out scene\n"
      "  wsm recognize scene --db db --world\n"
      "  wsm recognize scene_stereo --db db --json\n"
      "  wsm recognize left.png --right right.png --intrinsics left.yaml --baseline 0.12 --db db\n"
      "  wsm db build --sim-catalog --textureless --out db_plain && wsm sim --textureless --out plain\n"
      "  wsm recognize plain --db db_plain --method cad");
  cmd->callback([opt, &global] {
    core::StageTimer timer;
    recognize::ObjectDatabase db;
    {
      auto stage = timer.scope("load_db");
      db = recognize::load_database(opt->db);
    }
    View v = load_view(*opt, timer);
    if (opt->world && !v.T_world_camera) {
      throw std::invalid_argument(opt->input + " has no camera pose; drop --world");
    }
    if (!v.right.empty()) {
      if (!v.camera) throw std::invalid_argument(opt->input + ": a stereo view needs its intrinsics");
      auto stage = timer.scope("stereo");
      v.cloud = stereo_view_cloud(v.image, v.right, *v.camera, v.baseline_m, opt->min_depth_m, opt->max_depth_m);
    }
    // CAD matching first (the SIFT recognizer takes the database over).
    std::vector<int> cad_models;
    if (opt->method == "cad") {
      for (std::size_t i = 0; i < db.objects.size(); ++i) cad_models.push_back(static_cast<int>(i));
    } else if (opt->method == "auto") {
      cad_models = recognize::featureless_models(db);
    }
    if (!cad_models.empty() && !v.camera) {
      if (opt->method == "cad") {
        throw std::invalid_argument(opt->input + ": CAD matching needs the camera's intrinsics (an RGB-D pair with "
                                    "--intrinsics, a dataset folder or a wsm sim folder)");
      }
      spdlog::warn("{}: no camera intrinsics, so the {} models with few SIFT features are not matched by their CAD "
                   "edges", opt->input, cad_models.size());
      cad_models.clear();
    }
    if (opt->distance.size() == 2) {
      if (!(opt->distance[0] > 0 && opt->distance[1] >= opt->distance[0])) {
        throw std::invalid_argument("--distance needs 0 < MIN <= MAX (metres)");
      }
      opt->cad.min_distance_m = opt->distance[0];
      opt->cad.max_distance_m = opt->distance[1];
    }
    opt->cad.threads = opt->params.threads;
    std::optional<CadRun> cad;
    if (!cad_models.empty()) cad = run_cad(db, cad_models, v.image, v.cloud, *v.camera, v.T_world_camera, opt->cad, timer);
    const bool run_sift = opt->method != "cad";
    features::KeypointSet keys;
    if (run_sift) {
      auto stage = timer.scope("keypoints");
      keys = view_keypoints(v.image, v.right, v.cloud, v.camera, v.baseline_m, opt->min_depth_m, opt->max_depth_m);
    }
    std::vector<std::uint32_t> search;
    nlohmann::json space_json = nullptr;
    if (run_sift && !opt->no_search_space) {
      double height = opt->object_height_m;
      if (height != 0 && !(height > 0.02)) {
        throw std::invalid_argument("--object-height must be above 0.02 m (the search space starts 1 cm above the table)");
      }
      if (!(height > 0)) {
        for (const auto& e : db.objects) height = std::max(height, e.height_m + 0.02);
      }
      segment::TableSearchParams sp;
      sp.planes.threads = opt->params.threads;
      sp.search.max_height_m = height;
      sp.search.min_height_m = 0.01;  // the table's own texture is not searched
      if (v.T_world_camera) sp.table.up = v.T_world_camera->linear().transpose() * Eigen::Vector3d::UnitZ();
      std::vector<Eigen::Vector3f> positions;
      for (const auto& k : keys.keypoints) positions.push_back(k.position);
      const segment::TableSearch ts = segment::table_search_space(v.cloud, positions, sp);
      timer.record("planes", ts.planes_ms / 1000.0);
      timer.record("search_space", ts.search_ms / 1000.0);
      search = ts.space.kept;
      space_json = {{"table_found", ts.table_plane.has_value()}, {"keypoints", ts.space.total},
                    {"kept", ts.space.kept.size()}, {"object_height_m", height}};
    }
    recognize::Recognition r;
    if (run_sift) {
      auto index_stage = timer.scope("index");
      const recognize::Recognizer rec(std::move(db), opt->params);
      index_stage.stop();
      r = rec.recognize({&keys, opt->no_search_space ? nullptr : &search, &v.cloud, v.camera});
      timer.record("match", r.stats.match_ms / 1000.0);
      timer.record("verify", r.stats.verify_ms / 1000.0);
      timer.record("pose", r.stats.pose_ms / 1000.0);
    }
    // Both paths' detections: a CAD detection of a model that SIFT found at the same place
    // (3 cm) is the same object.
    std::vector<recognize::Detection> all = r.detections;
    if (cad) {
      for (const recognize::Detection& d : cad->result.detections) {
        const bool duplicate = std::any_of(r.detections.begin(), r.detections.end(), [&](const recognize::Detection& s) {
          return s.model == d.model && core::translation_error_m(s.T_scene_object, d.T_scene_object) < 0.03;
        });
        if (!duplicate) all.push_back(d);
      }
    }
    if (!run_sift) r.status = {cad && !all.empty() ? core::StatusCode::ok : core::StatusCode::not_found, ""};
    if (run_sift && r.detections.empty() && all.size() > r.detections.size()) r.status = {core::StatusCode::ok, ""};
    const bool in_world = opt->world;
    nlohmann::json dets = nlohmann::json::array();
    for (const recognize::Detection& d : all) {
      const core::Pose T = in_world ? *v.T_world_camera * d.T_scene_object : d.T_scene_object;
      nlohmann::json dj = {{"model", d.model},
                           {"method", d.method},
                           {"T", pose_row_major(T)},
                           {"matches", d.matches},
                           {"rmse_m", d.rmse_m},
                           {"feature_rmse_m", d.feature_rmse_m},
                           {"score", d.score},
                           {"visible_fraction", d.visible_fraction},
                           {"icp_converged", d.icp_converged},
                           {"sigma_rot_rad", std::sqrt(d.covariance.diagonal().head<3>().sum())},
                           {"sigma_trans_m", std::sqrt(d.covariance.diagonal().tail<3>().sum())}};
      // Inputs with ground truth (wsm sim, BOP): the error against the nearest true instance.
      double best = 1e9;
      for (const io::GroundTruthObject& g : v.truth) {
        if (g.model != d.model) continue;
        const double e = core::translation_error_m(d.T_scene_object, g.T_camera_object);
        if (e < best) {
          best = e;
          dj["truth_error"] = {{"translation_m", e},
                               {"rotation_deg", core::rotation_error_rad(d.T_scene_object, g.T_camera_object) * 180 / M_PI}};
        }
      }
      dets.push_back(dj);
    }
    nlohmann::json j = {{"input", opt->input},
                        {"frame", in_world ? "world" : v.frame},
                        {"status", std::string(core::to_string(r.status.code))},
                        {"status_detail", r.status.detail},
                        {"keypoints", keys.size()},
                        {"search_space", space_json},
                        {"matches", r.stats.matches},
                        {"verified", r.stats.verified},
                        {"detections", dets},
                        {"method", opt->method},
                        {"cad", cad ? cad->summary : nlohmann::json(nullptr)},
                        {"explained_points", std::count(r.explained.begin(), r.explained.end(), 1)},
                        {"timing_ms", timings_json(timer)}};
    if (global.json) {
      std::cout << j.dump(2) << '\n';
      return;
    }
    if (global.quiet) return;
    std::printf("input:      %s (%s frame)\n", opt->input.c_str(), in_world ? "world" : v.frame.c_str());
    if (cad) {
      const auto& c = cad->summary;
      std::printf("cad:        %zu models by their edges, %s (%d searches): %d views rendered, %d reused; "
                  "generation %.0f ms, search %.0f ms, verification %.0f ms\n",
                  c["models"].size(), c["search"].get<std::string>().c_str(), c["searches"].get<int>(),
                  c["views_rendered"].get<int>(), c["views_reused"].get<int>(), c["generation_ms"].get<double>(),
                  c["search_ms"].get<double>(), c["verify_ms"].get<double>());
    }
    if (!run_sift) {
      std::printf("detections: %zu\n", all.size());
    } else {
    std::printf("keypoints:  %zu", keys.size());
    if (!space_json.is_null()) {
      std::printf(", %d in the search space (%s)", space_json["kept"].get<int>(),
                  space_json["table_found"].get<bool>() ? "above the table" : "no table found: all");
    }
    std::printf("\nmatches:    %zu after the ratio test, %zu verified\n", r.stats.matches, r.stats.verified);
    std::printf("detections: %zu (%s%s%s)\n", all.size(), std::string(core::to_string(r.status.code)).c_str(),
                r.status.detail.empty() ? "" : ": ", r.status.detail.c_str());
    }
    for (const auto& dj : dets) {
      const auto& T = dj["T"];
      if (dj["method"] == "cad") {
        std::printf("  %-16s t = (%+.3f, %+.3f, %+.3f) m  cad edges  rmse %.1f mm  score %.2f",
                    dj["model"].get<std::string>().c_str(), T[3].get<double>(), T[7].get<double>(), T[11].get<double>(),
                    1e3 * dj["rmse_m"].get<double>(), dj["score"].get<double>());
      } else {
        std::printf("  %-16s t = (%+.3f, %+.3f, %+.3f) m  %d matches  rmse %.1f mm  score %.1f",
                    dj["model"].get<std::string>().c_str(), T[3].get<double>(), T[7].get<double>(), T[11].get<double>(),
                    dj["matches"].get<int>(), 1e3 * dj["rmse_m"].get<double>(), dj["score"].get<double>());
      }
      if (dj.contains("truth_error")) {
        std::printf("  truth: %.1f mm %.2f deg", 1e3 * dj["truth_error"]["translation_m"].get<double>(),
                    dj["truth_error"]["rotation_deg"].get<double>());
      }
      std::printf("\n");
    }
    std::printf("timing:     %s\n", timing_text(j["timing_ms"]).c_str());
  });
}

}  // namespace wsm::cli
