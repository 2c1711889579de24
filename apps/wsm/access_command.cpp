// SPDX-License-Identifier: BSD-3-Clause
// `wsm access`: along which straight lines a gripper can reach, grasp and pull out the target
// (seed 000 §4), by visibility tests against a workspace model.
#include <chrono>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_out.h"
#include "workspace_target.h"
#include "wsm/access/accessibility.h"
#include "wsm/io/mesh_io.h"
#include "wsm/render/renderer.h"
#include "wsm/scene/workspace_file.h"

namespace wsm::cli {

namespace {

struct AccessOptions {
  std::string scene;
  int target = -1;  ///< object id; -1: the model's target
  std::string db;
  std::string gripper_mesh;
  std::vector<double> base;
  double radius_m = 0;
  bool allow_unknown = false;
  bool no_line_pass = false;
  bool sampled = false;
  int top = 5;
  access::AccessParams params{};
};

nlohmann::json result_json(const access::AccessResult& r, const scene::ModelObject& target, double load_ms) {
  nlohmann::json j;
  j["target"] = {{"id", target.id}, {"name", target.name}};
  j["status"] = core::to_string(r.status.code);
  if (!r.status.detail.empty()) j["status_detail"] = r.status.detail;
  j["locality_radius_m"] = r.locality.radius_m;
  j["locality_centre"] = vec3(r.locality.centre);
  j["obstacle_cells"] = r.obstacle_cells;
  j["directions"] = nlohmann::json::array();
  for (const auto& d : r.directions) {
    j["directions"].push_back({{"dir", vec3(d.direction_world)}, {"dir_object", vec3(d.direction_object)},
                               {"quality", d.quality}, {"target_px", d.target_px}, {"visible_px", d.visible_px},
                               {"accessible", d.accessible}, {"grasps", d.grasps}, {"time_ms", d.time_ms}});
  }
  j["grasps"] = nlohmann::json::array();
  for (const auto& g : r.grasps) {
    j["grasps"].push_back({{"score", g.score}, {"go", g.go}, {"ad", g.ad}, {"direction", g.direction},
                           {"overlap_m", g.overlap_m}, {"opening_m", g.opening_m}, {"gripper_px", g.gripper_px},
                           {"gripper_visible_px", g.gripper_visible_px}, {"shortfall_m", g.shortfall_m},
                           {"T_grasp", pose_row_major(g.T_world_grasp)}, {"T_access", pose_row_major(g.T_world_access)},
                           {"T_removal", pose_row_major(g.T_world_removal)}});
    if (g.planned) {
      auto& gj = j["grasps"].back();
      gj["planned_index"] = g.planned_index;
      gj["epsilon"] = g.epsilon;
      gj["force_closure"] = g.force_closure;
      gj["preshape"] = g.preshape;
    }
  }
  // Where the grasps come from (seed 000 §4.3 samples, or seed 002 §IV-C planned grasps tested
  // along their own lines), and what became of each planned grasp.
  j["grasp_source"] = std::string(access::to_string(r.grasp_source));
  if (!r.planned.empty()) {
    nlohmann::json counts;
    for (const auto st : {access::PlannedGraspStatus::accepted, access::PlannedGraspStatus::too_wide,
                          access::PlannedGraspStatus::off_target, access::PlannedGraspStatus::not_accessible,
                          access::PlannedGraspStatus::collides, access::PlannedGraspStatus::palm_meets_target}) {
      counts[std::string(access::to_string(st))] = r.planned_count(st);
    }
    j["planned_grasps"] = {{"tested", r.planned.size()}, {"outcomes", counts}};
  }
  j["timing_ms"] = {{"load", load_ms}, {"prepare", r.timing.prepare_ms}, {"directions", r.timing.directions_ms},
                    {"access_total", r.timing.total_ms}};
  if (r.grasp_source == access::GraspSource::volume) j["timing_ms"]["volume_grasps"] = r.timing.volume_grasps_ms;
  return j;
}

void print_text(const nlohmann::json& j, int top) {
  std::printf("target:   %d (%s)\n", j["target"]["id"].get<int>(), j["target"]["name"].get<std::string>().c_str());
  std::printf("sphere:   radius %.3f m, %zu obstacle cells drawn\n", j["locality_radius_m"].get<double>(),
              j["obstacle_cells"].get<std::size_t>());
  for (const auto& d : j["directions"]) {
    std::printf("  dir (%+.2f, %+.2f, %+.2f): %s  target %zu px, visible %zu px, %d grasps, %.2f ms\n",
                d["dir"][0].get<double>(), d["dir"][1].get<double>(), d["dir"][2].get<double>(),
                d["accessible"].get<bool>() ? "accessible    " : "not accessible", d["target_px"].get<std::size_t>(),
                d["visible_px"].get<std::size_t>(), d["grasps"].get<int>(), d["time_ms"].get<double>());
  }
  const auto& grasps = j["grasps"];
  if (j.contains("planned_grasps")) {
    std::string outcomes;
    for (const auto& [name, n] : j["planned_grasps"]["outcomes"].items()) {
      if (n.get<int>() > 0) outcomes += (outcomes.empty() ? "" : ", ") + std::to_string(n.get<int>()) + " " + name;
    }
    std::printf("planned:  %zu grasps tested: %s\n", j["planned_grasps"]["tested"].get<std::size_t>(), outcomes.c_str());
  }
  std::printf("source:   %s\n", j["grasp_source"].get<std::string>().c_str());
  std::printf("grasps:   %zu%s\n", grasps.size(), grasps.empty() ? (" (" + j.value("status_detail", std::string()) + ")").c_str() : "");
  for (std::size_t i = 0; i < grasps.size() && static_cast<int>(i) < top; ++i) {
    const auto& g = grasps[i];
    const auto& T = g["T_grasp"];
    std::printf("  #%zu score %.3f (go %.2f, ad %.2f) dir %d, fingertips at (%+.3f, %+.3f, %+.3f) m, opening %.3f m%s\n",
                i + 1, g["score"].get<double>(), g["go"].get<double>(), g["ad"].get<double>(), g["direction"].get<int>(),
                T[3].get<double>(), T[7].get<double>(), T[11].get<double>(), g["opening_m"].get<double>(),
                g["shortfall_m"].get<double>() > 0 ? ", stops short" : "");
  }
  std::printf("timing:   %s\n", timing_text(j["timing_ms"]).c_str());
}

void run(AccessOptions o, const GlobalOptions& global) {
  const auto t0 = std::chrono::steady_clock::now();
  scene::WorkspaceModel model = scene::load_workspace(o.scene);
  const std::size_t ti = target_index(model, o.target, o.scene);
  if (!o.db.empty()) use_database_entry(model, ti, o.db);
  if (o.radius_m < 0) throw std::invalid_argument("--radius must be > 0 (or 0 to estimate it)");
  if (o.radius_m > 0) {
    const core::Bounds3 b = model.objects[ti].mesh.bounds();
    model.locality = octree::LocalitySphere{model.objects[ti].T_world_object * (0.5 * (b.min + b.max)), o.radius_m};
  }
  if (!o.base.empty()) o.params.robot_base = Eigen::Vector3d(o.base[0], o.base[1], o.base[2]);
  if (!o.gripper_mesh.empty()) o.params.gripper_mesh = io::load_mesh(o.gripper_mesh);
  o.params.unknown_is_obstacle = !o.allow_unknown;
  o.params.line_pass = !o.no_line_pass;
  o.params.planned_grasps = !o.sampled;
  const double load_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();

  render::Renderer renderer;
  const access::AccessResult r = access::analyze_access(renderer, model, ti, o.params);
  nlohmann::json j = result_json(r, model.objects[ti], load_ms);
  j["scene"] = o.scene;
  if (global.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else if (!global.quiet) {
    print_text(j, o.top);
  }
}

}  // namespace

void add_access_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand(
      "access", "Find along which straight lines a gripper can reach, grasp and pull out the target (visibility tests)");
  auto opt = std::make_shared<AccessOptions>();
  cmd->add_option("scene", opt->scene, "A workspace model folder (workspace.json) or a wsm sim scene (its ground truth)")
      ->required();
  cmd->add_option("--target", opt->target, "Object id of the target (default: the one the scene marks as target)");
  cmd->add_option("--db", opt->db, "Object database (wsm db build): take the target's accessible directions and planned grasps from it");
  auto& p = opt->params;
  cmd->add_option("--radius", opt->radius_m, "Locality sphere radius, metres; 0: the model's, or estimated from the "
                                             "obstacles around the target")->capture_default_str();
  cmd->add_flag("--allow-unknown", opt->allow_unknown, "Unknown octree cells do not block (default: they do)");
  cmd->add_flag("--sampled", opt->sampled,
                "Sample grasps along the accessible directions even when the target has planned grasps (its "
                "database's, or its bounding volume's)");
  cmd->add_flag("--no-line-pass", opt->no_line_pass, "Skip the boundary-offset line pass (thin obstacles may be missed)");
  cmd->add_option("--pixel", p.pixel_m, "Pixel edge of the visibility images, metres")->capture_default_str();
  cmd->add_option("--samples", p.samples_per_axis, "Grasp samples across the face per closing axis")->capture_default_str();
  cmd->add_option("--clearance", p.clearance_m, "Jaw clearance each side and gap kept to obstacles, metres")
      ->capture_default_str();
  cmd->add_option("--k-o", p.k_o, "Weight of the gripper-object overlap in the grasp score (seed 000 eq. 1)")
      ->capture_default_str();
  cmd->add_option("--k-d", p.k_d, "Weight of the direction quality in the grasp score")->capture_default_str();
  cmd->add_option("--base", opt->base, "Robot base x y z (world): favour directions facing it")->expected(3);
  cmd->add_option("--opening", p.gripper.max_opening_m, "Gripper stroke, metres")->capture_default_str();
  cmd->add_option("--finger-length", p.gripper.finger_length_m, "Finger length, metres")->capture_default_str();
  cmd->add_option("--gripper-mesh", opt->gripper_mesh,
                  "Gripper mesh (PLY/OBJ/STL; frame: origin between the fingertips, +z approach, +y closing; fingers "
                  "open at --opening) instead of the box gripper");
  cmd->add_option("--top", opt->top, "Grasps to print (text output)")->capture_default_str();
  cmd->callback([opt, &global] { run(*opt, global); });
}

}  // namespace wsm::cli
