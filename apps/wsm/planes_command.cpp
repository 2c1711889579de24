// SPDX-License-Identifier: BSD-3-Clause
// `wsm planes`: the bounded global planes of one view (two-stage RANSAC, seed 001 §III).
#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_out.h"
#include "plane_options.h"
#include "wsm/core/status.h"

namespace wsm::cli {

namespace {

nlohmann::json planes_json(const PlaneRun& run, const std::string& input) {
  nlohmann::json j;
  j["input"] = input;
  j["frame"] = run.in_world ? "world" : "sensor";
  j["status"] = std::string(core::to_string(run.extraction.status));
  j["points"] = run.cloud.size();
  nlohmann::json list = nlohmann::json::array();
  for (const planes::ExtractedPlane& p : run.extraction.planes) {
    nlohmann::json pj = plane_json(p.plane);
    pj["inliers"] = p.inliers.size();
    pj["rmse_m"] = p.rmse_m;
    pj["iterations"] = p.iterations;
    list.push_back(pj);
  }
  j["planes"] = list;
  return j;
}

void print_text(const nlohmann::json& j) {
  std::printf("input:   %s (%s frame)\n", j["input"].get<std::string>().c_str(), j["frame"].get<std::string>().c_str());
  std::printf("planes:  %zu (%s)\n", j["planes"].size(), j["status"].get<std::string>().c_str());
  int k = 0;
  for (const auto& p : j["planes"]) {
    const auto& n = p["normal"];
    std::printf("  %d: n = (%+.4f, %+.4f, %+.4f)  d = %+.4f m  inliers %d  area %.3f m^2  box %.2f x %.2f m\n", k++,
                n[0].get<double>(), n[1].get<double>(), n[2].get<double>(), p["d"].get<double>(),
                p["inliers"].get<int>(), p.value("area_m2", 0.0), 2 * p["obb"]["half_extents"][0].get<double>(),
                2 * p["obb"]["half_extents"][1].get<double>());
  }
  std::printf("timing:  %s\n", timing_text(j["timing_ms"]).c_str());
}

}  // namespace

void add_planes_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("planes", "Extract the bounded planes (tables, walls, floor) of a view");
  auto opt = std::make_shared<PlaneOptions>();
  opt->add_to(*cmd);
  cmd->footer(
      "Planes are n.x + d = 0 with n towards the sensor, in the cloud's frame (the camera's,\n"
      "or the world's with --world). Each has its inliers' oriented box and convex hull.\n"
      "Examples:\n"
      "  wsm planes scene.pcd\n"
      "  wsm planes --depth d.png --color c.png --intrinsics camera.yaml --json\n"
      "  wsm planes sim_out --world --threshold 0.008");
  cmd->callback([opt, &global] {
    core::StageTimer timer;
    const PlaneRun run = run_planes(*opt, timer);
    nlohmann::json j = planes_json(run, opt->rgbd.given() ? opt->rgbd.depth : opt->input);
    j["timing_ms"] = timings_json(timer);
    if (global.json) std::cout << j.dump(2) << '\n';
    else if (!global.quiet) print_text(j);
    spdlog::debug("stage timings:\n{}", timer.table());
  });
}

}  // namespace wsm::cli
