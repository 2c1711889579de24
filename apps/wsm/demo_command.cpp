// SPDX-License-Identifier: BSD-3-Clause
// `wsm demo`: the whole loop of seed 000 on the simulator's default cluttered table — model the
// workspace from several views, recognize the target, find how to reach it, plan the motion —
// with the stage table, an evaluation against the ground truth, and the report.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "cycle_run.h"
#include "wsm/io/file_error.h"
#include "wsm/recognize/object_database.h"
#include "wsm/render/renderer.h"
#include "wsm/sim/objects.h"
#include "wsm/sim/scene_writer.h"
#include "wsm/sim/sensors.h"

namespace wsm::cli {

namespace fs = std::filesystem;

void add_demo_command(CLI::App& app, const GlobalOptions& global) {
  struct Options {
    std::string out = "wsm-demo";
    // Seed 2: a mug the jaws can take (seed 1's target mug is wider than the 85 mm stroke
    // across every side, so it has no grasp).
    std::uint64_t seed = 2;
    int views = 5;
    std::string sensor = "rgbd";
    std::string db;
    std::string config;
    std::string robot;
    double pose_noise_mm = 5, pose_noise_deg = 0.5;
    bool unknown_is_obstacle = false;
  };
  auto opt = std::make_shared<Options>();
  auto* cmd = app.add_subcommand("demo", "The whole cycle on a simulated cluttered table: model it from several views, "
                                         "recognize the target, find how to reach it, plan the arm's motion; print the "
                                         "stage table and the errors against the ground truth; write the report");
  cmd->add_option("--out", opt->out, "Output folder (replaced): workspace.json, scene.glb, report.html, ...")
      ->capture_default_str();
  cmd->add_option("--seed", opt->seed, "Scene and sensor noise seed")->capture_default_str();
  cmd->add_option("--views", opt->views, "Views of the target")->capture_default_str()->check(CLI::Range(1, 50));
  cmd->add_option("--sensor", opt->sensor, "rgbd | stereo")->capture_default_str()->check(CLI::IsMember({"rgbd", "stereo"}));
  cmd->add_option("--db", opt->db, "An object database of the simulator's catalog to reuse (wsm db build "
                                   "--sim-catalog); default: built now");
  cmd->add_option("--config", opt->config, "Configuration file (wsm config --print-defaults)");
  cmd->add_option("--robot", opt->robot, "The arm's URDF (default: the built-in 7-joint arm)");
  cmd->add_option("--pose-noise-mm", opt->pose_noise_mm, "The arm's kinematic error on each view's pose but the "
                                                         "first, standard deviation per axis, mm")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--pose-noise-deg", opt->pose_noise_deg, "The same for rotation, degrees")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--unknown-is-obstacle", opt->unknown_is_obstacle,
                "Treat the octree's unknown cells as obstacles in the analysis and the plan (the arm's start "
                "volume is unobserved in the simulated views, so the start is then often in collision)");
  cmd->footer(
      "Examples:\n"
      "  wsm demo\n"
      "  wsm demo --out demo --seed 3 --views 5 --sensor stereo && wsm view demo\n"
      "The views start from the arm's camera poses with a kinematic error (--pose-noise-*); registration "
      "corrects it.");
  cmd->callback([opt, &global] {
    CycleRequest rq;
    if (!opt->config.empty()) rq.config = cycle::load_config(opt->config);
    rq.config.pick.access.unknown_is_obstacle = opt->unknown_is_obstacle;
    // The scene and its views, written to a scratch folder as `wsm sim` would, and read back
    // like any dataset.
    sim::SceneParams sp;
    sp.seed = opt->seed;
    const sim::Scene scene = sim::generate_scene(sp);
    const fs::path input = fs::temp_directory_path() / ("wsm-demo-" + std::to_string(::getpid()));
    struct Cleanup {
      fs::path p;
      ~Cleanup() {
        std::error_code ec;
        fs::remove_all(p, ec);
      }
    } cleanup{input};
    {
      render::Renderer renderer;
      sim::SceneRenderer scene_renderer(renderer, scene);
      sim::SensorParams sensor;
      sensor.kind = opt->sensor == "stereo" ? sim::SensorKind::stereo : sim::SensorKind::rgbd;
      const auto frames = sim::target_views(scene_renderer, scene, opt->views, sensor, 0.75, opt->seed);
      sim::write_sim_output(input, scene, frames, sensor);
    }
    if (!opt->db.empty()) {
      rq.database = recognize::load_database(opt->db);
    } else {
      recognize::ObjectDatabase db;
      const auto& catalog = sim::known_catalog();
      const Progress progress("database", catalog.size(), global);
      for (std::size_t i = 0; i < catalog.size(); ++i) {
        db.objects.push_back(recognize::build_object_entry(catalog[i].name, catalog[i].mesh, {}));
        progress.step(i + 1, catalog[i].name);
      }
      rq.database = std::move(db);
    }
    rq.views = list_views({input.string()}, "");
    rq.input = "sim seed " + std::to_string(opt->seed) + " (" + opt->sensor + ", " + std::to_string(opt->views) + " views)";
    rq.target.model = scene.target().model;
    rq.robot = opt->robot;
    rq.pose_noise_m = opt->pose_noise_mm / 1000;
    rq.pose_noise_rad = opt->pose_noise_deg * M_PI / 180;
    rq.seed = opt->seed;
    rq.truth = input.string();
    const cycle::CycleRecord record = run_cycle(rq, global);
    cycle::write_outputs(opt->out, record, viewer_assets_or_warn());
    print_cycle(record, global);
    if (!global.quiet && !global.json) std::printf("wrote %s (open it with: wsm view %s)\n", opt->out.c_str(), opt->out.c_str());
    if (!record.evaluation || !record.evaluation->target_recognized) {
      throw std::runtime_error("the target (" + rq.target.model + ") was not recognized; the report is in " + opt->out);
    }
    if (!record.pick || !record.pick->success()) {
      throw std::runtime_error("no pick plan was found; the report is in " + opt->out);
    }
  });
}

}  // namespace wsm::cli
