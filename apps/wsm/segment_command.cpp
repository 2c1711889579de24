// SPDX-License-Identifier: BSD-3-Clause
// `wsm segment`: the table and the object clusters standing on it (seed 003 §IV-A).
#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_out.h"
#include "plane_options.h"
#include "wsm/core/status.h"
#include "wsm/segment/search_space.h"
#include "wsm/segment/table_scene.h"

namespace wsm::cli {

namespace {

struct SegmentOptions {
  PlaneOptions planes;
  std::vector<double> up;
  segment::TableSceneParams params{};
  std::string keypoints;  ///< a cloud file of 3D keypoints, for the search-space reduction
  segment::SearchSpaceParams search{};
};

nlohmann::json segment_json(const PlaneRun& run, const segment::TableScene& scene, const std::string& input) {
  nlohmann::json j;
  j["input"] = input;
  j["frame"] = run.in_world ? "world" : "sensor";
  j["status"] = std::string(core::to_string(scene.status));
  j["up"] = vec3(scene.table.up);
  if (scene.table.index >= 0) {
    const planes::ExtractedPlane& t = run.extraction.planes[static_cast<std::size_t>(scene.table.index)];
    j["table"] = plane_json(t.plane);
    j["table"]["inliers"] = t.inliers.size();
    j["table"]["plane_index"] = scene.table.index;
  } else {
    j["table"] = nullptr;
  }
  j["candidate_points"] = scene.candidate_points;
  nlohmann::json list = nlohmann::json::array();
  for (const segment::ObjectCluster& c : scene.clusters) {
    nlohmann::json cj;
    cj["points"] = c.indices.size();
    cj["centroid"] = vec3(c.centroid);
    cj["aabb_min"] = vec3(c.aabb_min);
    cj["aabb_max"] = vec3(c.aabb_max);
    cj["height_m"] = c.height_m;
    const Eigen::Matrix3d r = c.obb.T_cloud_box.linear();
    cj["obb"] = {{"center", vec3(c.obb.T_cloud_box.translation())},
                 {"axes", {vec3(r.col(0)), vec3(r.col(1)), vec3(r.col(2))}},
                 {"half_extents", vec3(c.obb.half_extents_m)}};
    cj["roi"] = c.roi.empty() ? nlohmann::json(nullptr) : nlohmann::json{c.roi.x, c.roi.y, c.roi.width, c.roi.height};
    list.push_back(cj);
  }
  j["clusters"] = list;
  return j;
}

void print_text(const nlohmann::json& j) {
  std::printf("input:    %s (%s frame)\n", j["input"].get<std::string>().c_str(), j["frame"].get<std::string>().c_str());
  if (j["table"].is_null()) {
    std::printf("table:    none found (no plane within the tilt limit of up; try --up or --world)\n");
  } else {
    const auto& t = j["table"];
    const auto& n = t["normal"];
    std::printf("table:    plane %d, n = (%+.4f, %+.4f, %+.4f)  d = %+.4f m  area %.3f m^2  inliers %d\n",
                t["plane_index"].get<int>(), n[0].get<double>(), n[1].get<double>(), n[2].get<double>(),
                t["d"].get<double>(), t.value("area_m2", 0.0), t["inliers"].get<int>());
  }
  if (j.contains("search_space")) {
    const auto& k = j["search_space"];
    std::printf("search:   %d of %d keypoints within %.2f m above the table\n", k["kept"].get<int>(),
                k["keypoints"].get<int>(), k["object_height_m"].get<double>());
  }
  std::printf("clusters: %zu (from %d points above the table)\n", j["clusters"].size(), j["candidate_points"].get<int>());
  int k = 0;
  for (const auto& c : j["clusters"]) {
    const auto& m = c["centroid"];
    const auto& e = c["obb"]["half_extents"];
    std::printf("  %d: %d points, centroid (%+.3f, %+.3f, %+.3f) m, %.0f x %.0f x %.0f mm", k++, c["points"].get<int>(),
                m[0].get<double>(), m[1].get<double>(), m[2].get<double>(), 2e3 * e[0].get<double>(),
                2e3 * e[1].get<double>(), 2e3 * e[2].get<double>());
    if (!c["roi"].is_null()) {
      std::printf(", roi %d,%d %dx%d", c["roi"][0].get<int>(), c["roi"][1].get<int>(), c["roi"][2].get<int>(),
                  c["roi"][3].get<int>());
    }
    std::printf("\n");
  }
  std::printf("timing:   %s\n", timing_text(j["timing_ms"]).c_str());
}

}  // namespace

void add_segment_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("segment", "Find the table and the object clusters standing on it");
  auto opt = std::make_shared<SegmentOptions>();
  opt->planes.add_to(*cmd);
  cmd->add_option("--up", opt->up, "Up direction in the cloud's frame, e.g. --up 0 0 1 (default: +z with --world, "
                                   "else the camera's -y, for an upright camera)")
      ->expected(3);
  auto& objects = opt->params.objects;
  cmd->add_option("--max-height", objects.max_height_m, "Tallest object on the table, metres")->capture_default_str();
  cmd->add_option("--tolerance", objects.clustering.tolerance_m, "Points closer than this are one cluster, metres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--min-cluster-points", objects.clustering.min_points, "Smaller clusters are dropped")
      ->capture_default_str();
  cmd->add_option("--keypoints", opt->keypoints,
                  "A .pcd/.ply of 3D keypoints in the input's sensor frame: report how many lie within "
                  "--object-height above the table (the recognition search space, seed 000 3.2)");
  cmd->add_option("--object-height", opt->search.max_height_m, "Height of the target object, metres")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->footer(
      "Clusters: points above the table (by 1 cm to --max-height), inside its hull, grouped\n"
      "by Euclidean distance; each with centroid, boxes and image region (roi: x y w h).\n"
      "Examples:\n"
      "  wsm segment table_scene_mug_stereo_textured.pcd\n"
      "  wsm segment sim_out --world --json");
  cmd->callback([opt, &global] {
    core::StageTimer timer;
    const PlaneRun run = run_planes(opt->planes, timer);
    segment::TableSceneParams params = opt->params;
    params.threads = opt->planes.params.threads;
    if (opt->up.size() == 3) params.table.up = Eigen::Vector3d(opt->up[0], opt->up[1], opt->up[2]);
    else if (run.in_world) params.table.up = Eigen::Vector3d::UnitZ();
    if (params.table.up && !(params.table.up->norm() > 0)) throw std::invalid_argument("--up must not be zero");
    const core::PinholeCamera* camera = run.input.first_frame.camera ? &*run.input.first_frame.camera : nullptr;
    segment::TableScene scene;
    {
      auto stage = timer.scope("segment");
      scene = segment::segment_table_scene(run.cloud, run.extraction.planes, params, camera);
    }
    nlohmann::json j = segment_json(run, scene, opt->planes.rgbd.given() ? opt->planes.rgbd.depth : opt->planes.input);
    if (!opt->keypoints.empty()) {
      core::Cloud keys = load_input(opt->keypoints, {}).cloud;
      if (run.in_world) keys = core::transformed(keys, *run.input.first_frame.T_world_camera);
      std::vector<core::Plane> tables;
      if (scene.table.index >= 0) tables.push_back(run.extraction.planes[static_cast<std::size_t>(scene.table.index)].plane);
      segment::SearchSpace space;
      {
        auto stage = timer.scope("search_space");
        space = segment::reduce_search_space(keys.positions, tables, opt->search);
      }
      j["search_space"] = {{"keypoints", space.total}, {"kept", space.kept.size()},
                           {"object_height_m", opt->search.max_height_m}};
    }
    j["timing_ms"] = timings_json(timer);
    if (global.json) std::cout << j.dump(2) << '\n';
    else if (!global.quiet) print_text(j);
    spdlog::debug("stage timings:\n{}", timer.table());
  });
}

}  // namespace wsm::cli
