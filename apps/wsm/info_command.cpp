// SPDX-License-Identifier: BSD-3-Clause
// `wsm info`: what a file, an RGB-D pair or a dataset folder holds.
#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "info_calibration.h"
#include "json_out.h"
#include "load_input.h"
#include "wsm/core/stage_timer.h"

namespace wsm::cli {

namespace {

nlohmann::json describe(const LoadedInput& in, const std::string& path) {
  nlohmann::json j;
  j["input"] = path;
  j["format"] = in.format;
  if (in.kind == InputKind::mesh) {
    const core::Mesh& m = in.mesh;
    const core::Bounds3 b = m.bounds();
    j["kind"] = "mesh";
    j["points"] = m.vertices.size();
    j["finite_points"] = m.vertices.size();
    j["vertices"] = m.vertices.size();
    j["triangles"] = m.triangles.size();
    j["width"] = m.vertices.size();
    j["height"] = 1;
    j["bounds_min"] = vec3(b.min);
    j["bounds_max"] = vec3(b.max);
    std::vector<std::string> fields{"x", "y", "z"};
    if (m.has_normals()) fields.insert(fields.end(), {"normal_x", "normal_y", "normal_z"});
    if (m.has_colors()) fields.emplace_back("rgb");
    if (!m.uvs.empty()) fields.insert(fields.end(), {"u", "v"});
    j["fields"] = fields;
    j["textured"] = m.has_texture();
    return j;
  }
  const core::Cloud& c = in.cloud;
  j["kind"] = in.kind == InputKind::dataset ? "dataset" : (in.kind == InputKind::rgbd ? "rgbd" : "cloud");
  if (in.kind == InputKind::dataset) {
    j["frames"] = in.dataset->size();
    if (in.dataset->size() > 0) {
      const io::Frame& f = in.first_frame;
      j["first_frame"] = f.name;
      j["color_size"] = {f.color.width, f.color.height};
      j["depth_size"] = {f.depth.width, f.depth.height};
      j["has_camera_pose"] = f.T_world_camera.has_value();
      j["ground_truth_objects"] = f.objects.size();
    }
  }
  const core::Bounds3 b = c.bounds();
  j["points"] = c.size();
  j["finite_points"] = c.count_finite();
  j["width"] = c.width;
  j["height"] = c.height;
  j["organized"] = c.is_organized();
  j["bounds_min"] = b.valid ? vec3(b.min) : nlohmann::json(nullptr);
  j["bounds_max"] = b.valid ? vec3(b.max) : nlohmann::json(nullptr);
  j["fields"] = c.field_names();
  return j;
}

void print_text(const nlohmann::json& j) {
  auto num = [](const nlohmann::json& v) { return v.dump(); };
  std::printf("input:   %s\n", j["input"].get<std::string>().c_str());
  std::printf("kind:    %s (%s)\n", j["kind"].get<std::string>().c_str(), j["format"].get<std::string>().c_str());
  if (j.contains("frames")) {
    std::printf("frames:  %s; first %s: colour %sx%s, depth %sx%s, camera pose %s, %s ground-truth objects\n",
                num(j["frames"]).c_str(), j.value("first_frame", std::string("-")).c_str(),
                num(j["color_size"][0]).c_str(), num(j["color_size"][1]).c_str(),
                num(j["depth_size"][0]).c_str(), num(j["depth_size"][1]).c_str(),
                j.value("has_camera_pose", false) ? "yes" : "no", num(j["ground_truth_objects"]).c_str());
  }
  if (j["kind"] == "mesh") {
    std::printf("mesh:    %s vertices, %s triangles%s\n", num(j["vertices"]).c_str(),
                num(j["triangles"]).c_str(), j["textured"].get<bool>() ? ", textured" : "");
  } else {
    std::printf("size:    %s x %s (%s)\n", num(j["width"]).c_str(), num(j["height"]).c_str(),
                j["organized"].get<bool>() ? "organized" : "unorganized");
    std::printf("points:  %s, finite %s\n", num(j["points"]).c_str(), num(j["finite_points"]).c_str());
  }
  if (j["bounds_min"].is_null()) {
    std::printf("bounds:  none (no finite point)\n");
  } else {
    const auto& lo = j["bounds_min"];
    const auto& hi = j["bounds_max"];
    std::printf("bounds:  x [%.4f, %.4f]  y [%.4f, %.4f]  z [%.4f, %.4f] m\n", lo[0].get<double>(),
                hi[0].get<double>(), lo[1].get<double>(), hi[1].get<double>(), lo[2].get<double>(),
                hi[2].get<double>());
  }
  std::string fields;
  for (const auto& f : j["fields"]) fields += (fields.empty() ? "" : " ") + f.get<std::string>();
  std::printf("fields:  %s\n", fields.c_str());
}

}  // namespace

void add_info_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("info", "Describe a point cloud, mesh, RGB-D pair, dataset folder or calibration file");
  struct Options {
    std::string input;
    RgbdOptions rgbd;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("INPUT", opt->input, "A .pcd or .ply file, a mesh (.obj .stl .dae .gltf ...), a dataset folder, or a "
                                       "calibration file (intrinsics, stereo rig or transform of wsm calibrate)");
  opt->rgbd.add_to(*cmd);
  cmd->footer(
      "Examples:\n"
      "  wsm info scan.pcd --json\n"
      "  wsm info --depth d.png --color c.png --intrinsics camera.yaml\n"
      "  wsm info path/to/7scenes/redkitchen\n"
      "  wsm info K.yaml   # intrinsics, a stereo rig or a transform (wsm calibrate)");
  cmd->callback([opt, &global] {
    if (!opt->rgbd.given()) {
      if (const auto cal = describe_calibration(opt->input)) {
        if (global.json) std::cout << cal->dump(2) << '\n';
        else if (!global.quiet) print_calibration(*cal);
        return;
      }
    }
    core::StageTimer timer;
    auto load_stage = timer.scope("load");
    const LoadedInput in = load_input(opt->input, opt->rgbd);
    load_stage.stop();
    auto describe_stage = timer.scope("describe");
    nlohmann::json j = describe(in, opt->rgbd.given() ? opt->rgbd.depth : opt->input);
    describe_stage.stop();
    j["timing_ms"] = timings_json(timer);
    if (global.json) std::cout << j.dump(2) << '\n';
    else if (!global.quiet) print_text(j);
    spdlog::debug("stage timings:\n{}", timer.table());
  });
}

}  // namespace wsm::cli
