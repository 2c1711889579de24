// SPDX-License-Identifier: BSD-3-Clause
// `wsm sim`: a synthetic tabletop scene with ground truth, seen from K views.
#include <spdlog/spdlog.h>

#include <iostream>
#include <nlohmann/json.hpp>
#include <numbers>

#include "commands.h"
#include "json_out.h"
#include "wsm/core/stage_timer.h"
#include "wsm/render/renderer.h"
#include "wsm/sim/scene.h"
#include "wsm/sim/scene_writer.h"
#include "wsm/sim/sensors.h"

namespace wsm::cli {

void add_sim_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("sim", "Generate a synthetic tabletop scene with ground truth and render its views");
  struct Options {
    std::string out;
    std::uint64_t seed = 1;
    int views = 5;
    std::string sensor = "rgbd";
    int objects = 3, clutter = 3;
    bool noise_free = false;
    bool textureless = false;
    double distance = 0.75;
    std::vector<std::string> models;
    double model_scale = 1.0;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("--out", opt->out, "Output folder (scene.json, view_XX/, models/)")->required();
  cmd->add_option("--seed", opt->seed, "Seed: the same seed gives byte-identical output");
  cmd->add_option("--views", opt->views, "Number of views around the target (seed 000 uses 5)")->check(CLI::Range(1, 100));
  cmd->add_option("--sensor", opt->sensor, "rgbd | stereo | tof")->check(CLI::IsMember({"rgbd", "stereo", "tof"}));
  cmd->add_option("--objects", opt->objects, "Known (database) objects from the catalog on the table")->check(CLI::Range(0, 50));
  cmd->add_option("--clutter", opt->clutter, "Unknown clutter objects on the table")->check(CLI::Range(0, 50));
  cmd->add_option("--distance", opt->distance, "Camera distance from the target, metres")->check(CLI::Range(0.2, 5.0));
  cmd->add_flag("--noise-free", opt->noise_free, "Exact depth and colour (no sensor noise)");
  cmd->add_flag("--textureless", opt->textureless,
                "Known objects without their print: one plain matte colour each, same shapes, names and "
                "placement (for CAD matching; database: wsm db build --sim-catalog --textureless)");
  cmd->add_option("--model", opt->models, "A mesh file to place as a known object (repeatable; the first is the target)");
  cmd->add_option("--model-scale", opt->model_scale, "Scale of --model files (0.001 for millimetres, e.g. BOP)")
      ->check(CLI::PositiveNumber);
  cmd->footer(
      "Examples:\n  wsm sim --out /tmp/scene --seed 7 --views 5 --sensor rgbd\n  wsm info /tmp/scene\n"
      "  wsm sim --out /tmp/plain --seed 7 --textureless   # the same scene, its known objects unprinted");
  cmd->callback([opt, &global] {
    core::StageTimer timer;
    auto generate = timer.scope("generate scene");
    sim::SceneParams params;
    params.seed = opt->seed;
    params.known_objects = opt->objects;
    params.clutter_objects = opt->clutter;
    params.textureless = opt->textureless;
    for (const auto& m : opt->models) params.model_files.push_back({m, opt->model_scale, true});
    const sim::Scene scene = sim::generate_scene(params);
    generate.stop();
    auto upload = timer.scope("renderer + upload");
    render::Renderer renderer;
    sim::SceneRenderer scene_renderer(renderer, scene);
    upload.stop();
    sim::SensorParams sensor;
    sensor.kind = opt->sensor == "stereo" ? sim::SensorKind::stereo
                  : opt->sensor == "tof"  ? sim::SensorKind::tof
                                          : sim::SensorKind::rgbd;
    sensor.noise = !opt->noise_free;
    auto render_stage = timer.scope("render views");
    const std::vector<sim::SensorFrame> frames =
        sim::target_views(scene_renderer, scene, opt->views, sensor, opt->distance, opt->seed);
    render_stage.stop();
    auto write = timer.scope("write files");
    sim::write_sim_output(opt->out, scene, frames, sensor);
    write.stop();
    spdlog::debug("{}\n{}", renderer.description(), timer.table());
    if (global.json) {
      nlohmann::json j{{"out", opt->out}, {"seed", opt->seed}, {"views", frames.size()}, {"objects", scene.objects.size()},
                       {"sensor", opt->sensor}, {"textureless", opt->textureless}, {"renderer", renderer.description()}};
      j["timing_ms"] = timings_json(timer);
      std::cout << j.dump(2) << '\n';
    } else if (!global.quiet) {
      std::cout << "wrote " << opt->out << ": " << scene.objects.size() << " objects (target "
                << (scene.objects.empty() ? std::string("none") : scene.target().model) << "), " << frames.size()
                << " " << opt->sensor << " views" << (opt->textureless ? ", known objects textureless" : "") << "\n"
                << timer.table();
    }
  });
}

}  // namespace wsm::cli
