// SPDX-License-Identifier: BSD-3-Clause
// `wsm grasps`: shape primitives fitted to an object (a mesh, or a cluster's points) and the
// parallel-jaw grasps on the best one, ranked by their wrench-space epsilon (issue 13, seed 002
// §IV-C). The grasp frames are in the input's frame.
#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_out.h"
#include "load_input.h"
#include "wsm/core/stage_timer.h"
#include "wsm/grasp/parallel_jaw.h"
#include "wsm/grasp/primitives.h"
#include "wsm/grasp/surface_samples.h"

namespace wsm::cli {

void add_grasps_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("grasps", "Shape primitives of an object and its parallel-jaw grasps, ranked by "
                                           "wrench-space quality");
  struct Options {
    std::string input;
    std::string hand = "parallel";
    double max_opening_m = grasp::ParallelJawHand{}.max_opening_m;
    double friction = grasp::ParallelJawHand{}.friction;
    std::size_t samples = 3000;
    std::size_t top = 10;
  };
  auto opt = std::make_shared<Options>();
  cmd->add_option("INPUT", opt->input, "A mesh (.obj .ply .stl ...: sampled over its surface) or a cluster's points "
                                       "(.pcd, .ply), metres")
      ->required();
  cmd->add_option("--hand", opt->hand, "The hand: parallel (a two-finger parallel gripper)")
      ->capture_default_str()
      ->check(CLI::IsMember({"parallel"}));
  cmd->add_option("--max-opening", opt->max_opening_m, "Widest gap between the jaws, metres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--friction", opt->friction, "Coulomb friction of the pads")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--samples", opt->samples, "Points sampled on a mesh's surface")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--top", opt->top, "How many grasps to list")->capture_default_str();
  cmd->footer(
      "Examples:\n"
      "  wsm grasps $D/ycb_meshes_untextured/003_cracker_box_textured.obj --json\n"
      "  wsm grasps cluster.pcd --max-opening 0.085");
  cmd->callback([opt, &global] {
    core::StageTimer timer;
    auto load = timer.scope("load");
    const LoadedInput in = load_input(opt->input, {});
    std::vector<Eigen::Vector3d> points;
    if (in.kind == InputKind::mesh) {
      points = grasp::surface_samples(in.mesh, opt->samples);
    } else if (in.kind == InputKind::cloud) {
      for (const auto& p : in.cloud.positions) {
        if (p.allFinite()) points.push_back(p.cast<double>());
      }
    } else {
      throw std::invalid_argument(opt->input + " is not a mesh or a point cloud (give one object's mesh or cluster)");
    }
    load.stop();
    auto fit = timer.scope("primitives");
    const std::vector<grasp::Primitive> primitives = grasp::fit_primitives(points);
    fit.stop();
    auto gen = timer.scope("grasps");
    grasp::ParallelJawHand hand;
    hand.max_opening_m = opt->max_opening_m;
    hand.friction = opt->friction;
    const grasp::Primitive& best = primitives.front();
    const auto grasps = grasp::parallel_jaw_grasps(best, hand);
    gen.stop();

    nlohmann::json j;
    j["input"] = opt->input;
    j["points"] = points.size();
    j["hand"] = {{"type", opt->hand}, {"max_opening_m", hand.max_opening_m}, {"friction", hand.friction}};
    j["primitives"] = nlohmann::json::array();
    for (const auto& p : primitives) {
      j["primitives"].push_back({{"type", std::string(grasp::to_string(p.type))},
                                 {"T", pose_row_major(p.T_frame_primitive)},
                                 {"size", vec3(p.size)},
                                 {"rms_m", p.rms_m}});
    }
    j["grasps"] = nlohmann::json::array();
    std::size_t closures = 0;
    for (std::size_t k = 0; k < grasps.size(); ++k) {
      const auto& g = grasps[k];
      closures += g.quality.force_closure ? 1 : 0;
      if (k >= opt->top) continue;
      j["grasps"].push_back({{"T_object_grasp", pose_row_major(best.T_frame_primitive * g.T_primitive_grasp)},
                             {"epsilon", g.quality.epsilon},
                             {"volume", g.quality.volume},
                             {"force_closure", g.quality.force_closure},
                             {"preshape", g.preshape},
                             {"opening_m", g.opening_m}});
    }
    j["candidates"] = grasps.size();
    j["force_closure_candidates"] = closures;
    j["timing_ms"] = timings_json(timer);
    if (global.json) {
      std::cout << j.dump(2) << '\n';
      return;
    }
    if (global.quiet) return;
    std::printf("input:      %s (%zu points)\n", opt->input.c_str(), points.size());
    for (const auto& p : primitives) {
      std::printf("primitive:  %-8s size %.4f x %.4f x %.4f m, rms %.2f mm\n", grasp::to_string(p.type).data(),
                  p.size.x(), p.size.y(), p.size.z(), p.rms_m * 1000);
    }
    std::printf("grasps:     %zu candidates on the %s, %zu in force closure (jaws open to %.3f m)\n", grasps.size(),
                grasp::to_string(best.type).data(), closures, hand.max_opening_m);
    for (std::size_t k = 0; k < grasps.size() && k < opt->top; ++k) {
      const auto& g = grasps[k];
      const core::Pose T = best.T_frame_primitive * g.T_primitive_grasp;
      const Eigen::Vector3d a = T.linear().col(2);
      std::printf("  #%-2zu %-20s epsilon %.4f, opening %.3f m, approach (%.2f, %.2f, %.2f) at (%.3f, %.3f, %.3f)\n", k + 1,
                  g.preshape.c_str(), g.quality.epsilon, g.opening_m, a.x(), a.y(), a.z(), T.translation().x(),
                  T.translation().y(), T.translation().z());
    }
    std::printf("timing:     %s\n", timing_text(j["timing_ms"]).c_str());
  });
}

}  // namespace wsm::cli
