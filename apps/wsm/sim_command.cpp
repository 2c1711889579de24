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
#include "wsm/sim/calibration_dataset.h"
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
    std::string calibration;
    std::string pattern = "chessboard";
    double noise = 2.0;
    int supersample = 3;
    double pose_noise_mm = 0.2, pose_noise_deg = 0.02;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("--out", opt->out, "Output folder (scene.json, view_XX/, models/)")->required();
  cmd->add_option("--seed", opt->seed, "Seed: the same seed gives byte-identical output");
  auto* views_option = cmd->add_option("--views", opt->views,
                                       "Number of views around the target (seed 000 uses 5); with --calibration, "
                                       "board views (default 20, hand-eye 15)")
                           ->check(CLI::Range(1, 100));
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
  cmd->add_option("--calibration", opt->calibration,
                  "Instead of a scene: a calibration data set of chessboard views with ground truth (truth.json): "
                  "camera | stereo | hand-eye | depth-color")
      ->check(CLI::IsMember({"camera", "stereo", "hand-eye", "depth-color"}));
  cmd->add_option("--pattern", opt->pattern,
                  "With --calibration: chessboard (9x6 inner corners, 30 mm) | charuco (the same with "
                  "22 mm DICT_4X4_50 markers)")
      ->check(CLI::IsMember({"chessboard", "charuco"}));
  cmd->add_option("--noise", opt->noise, "With --calibration: grey-level noise sigma of the images")
      ->check(CLI::Range(0.0, 50.0));
  cmd->add_option("--supersample", opt->supersample,
                  "With --calibration: samples per pixel and axis, averaged (anti-aliasing; 1 = none)")
      ->check(CLI::Range(1, 8));
  cmd->add_option("--pose-noise-mm", opt->pose_noise_mm,
                  "With --calibration hand-eye: noise of the recorded arm poses per axis, millimetres")
      ->check(CLI::Range(0.0, 100.0));
  cmd->add_option("--pose-noise-deg", opt->pose_noise_deg,
                  "With --calibration hand-eye: rotation noise of the recorded arm poses per axis, degrees")
      ->check(CLI::Range(0.0, 10.0));
  cmd->footer(
      "Examples:\n  wsm sim --out /tmp/scene --seed 7 --views 5 --sensor rgbd\n  wsm info /tmp/scene\n"
      "  wsm sim --out /tmp/plain --seed 7 --textureless   # the same scene, its known objects unprinted\n"
      "  wsm sim --calibration stereo --out /tmp/stereo --views 20   # chessboard views + truth.json");
  cmd->callback([opt, views_option, &global] {
    core::StageTimer timer;
    if (!opt->calibration.empty()) {
      sim::CalibrationDatasetParams params;
      params.kind = *sim::parse_calibration_kind(opt->calibration);
      params.views = views_option->count() > 0 ? opt->views : 0;
      params.seed = opt->seed;
      params.pattern = opt->pattern == "charuco" ? sim::CalibrationPattern::charuco : sim::CalibrationPattern::chessboard;
      params.noise = {opt->supersample, opt->noise_free ? 0.0 : opt->noise};
      params.pose_noise_m = opt->noise_free ? 0.0 : opt->pose_noise_mm * 1e-3;
      params.pose_noise_rad = opt->noise_free ? 0.0 : opt->pose_noise_deg * std::numbers::pi / 180;
      params.tof_noise = !opt->noise_free;
      if (opt->noise_free) params.ir_sigma_grey = 0;
      auto render_stage = timer.scope("render + write");
      render::Renderer renderer;
      const sim::CalibrationDatasetInfo info = sim::write_calibration_dataset(renderer, opt->out, params);
      render_stage.stop();
      spdlog::debug("{}\n{}", renderer.description(), timer.table());
      if (global.json) {
        nlohmann::json j{{"out", opt->out}, {"calibration", opt->calibration}, {"pattern", opt->pattern}, {"seed", opt->seed},
                         {"views", info.views}, {"files", info.files}, {"renderer", renderer.description()}};
        j["timing_ms"] = timings_json(timer);
        std::cout << j.dump(2) << '\n';
      } else if (!global.quiet) {
        // The images by their first and last name, the other files by name.
        std::string first, last, others;
        for (const std::string& f : info.files) {
          if (f.ends_with(".png")) {
            (first.empty() ? first : last) = f;
          } else {
            others += ", " + f;
          }
        }
        std::cout << "wrote " << opt->out << ": " << opt->calibration << " calibration data set (" << opt->pattern
                  << "), " << info.views
                  << " views, " << info.files.size() << " files (" << first << " ... " << last << others << ")\n"
                  << timer.table();
      }
      return;
    }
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
