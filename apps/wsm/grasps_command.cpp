// SPDX-License-Identifier: BSD-3-Clause
// `wsm grasps`: shape primitives of an object (a mesh, a database entry, a cluster's points) or
// the bounding volumes of the clusters on a scene's table, and the parallel-jaw grasps on them
// ranked by their wrench-space epsilon (issue 13, seed 002 §IV-B/C). Grasp frames are the
// gripper's at the fingertips (as the database stores them), in the input's frame.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.h"
#include "grasp_subjects.h"
#include "json_out.h"
#include "wsm/grasp/cluster_volume.h"
#include "wsm/grasp/decomposition.h"
#include "wsm/grasp/hand.h"
#include "wsm/grasp/mesh_grasp.h"
#include "wsm/grasp/parallel_jaw.h"
#include "wsm/grasp/primitive_mesh.h"
#include "wsm/grasp/primitives.h"
#include "wsm/recognize/object_database.h"
#include "wsm/recognize/planned_grasps.h"
#include "wsm/robot/grasp_hand.h"
#include "wsm/robot/robot_model.h"

namespace wsm::cli {
namespace {

struct GraspOptions {
  SubjectOptions subject;
  std::string hand = "parallel";
  std::string hand_urdf;  ///< a robot whose own gripper is the hand
  double max_opening_m = grasp::ParallelJawHand{}.max_opening_m;
  double friction = grasp::ParallelJawHand{}.friction;
  std::size_t top = 10;
  bool replan = false;
};

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// One listed grasp. `frame`: "contacts" (origin midway between the contacts, as the grasp
// module gives it) or "fingertips" (the gripper frame the database stores).
struct ListedGrasp {
  core::Pose T_object_grasp = core::Pose::Identity();
  double epsilon = 0, volume = 0, opening_m = 0;
  bool force_closure = false;
  std::string preshape;
};

// The subject's primitives: an upright bounding volume for a cluster on its table (the fast
// path, seed 002 §IV-B); a decomposition into parts for a mesh (§IV-C: a mug's body and
// handle); the best-fitting primitives of one object's points.
// A cluster's grasps go on the best volume's fitted surface: the volume holds every point, so
// the noise widens it (grasp::ClusterVolume::surfaces).
struct SubjectShapes {
  std::vector<grasp::Primitive> primitives;
  std::optional<grasp::Primitive> surface;
  [[nodiscard]] const grasp::Primitive& grasped() const { return surface ? *surface : primitives.front(); }
};

SubjectShapes subject_primitives(const GraspSubject& s) {
  if (s.table) {
    const grasp::ClusterVolume v = grasp::fit_cluster_volume(s.points, *s.table);
    return {v.volumes, v.best_surface()};
  }
  if (s.mesh) {
    std::vector<grasp::Primitive> parts;
    for (const grasp::DecompositionPart& part : grasp::decompose(s.points).parts) parts.push_back(part.primitive);
    return {parts, std::nullopt};
  }
  return {grasp::fit_primitives(s.points), std::nullopt};
}

// Grasps simulated against the object model (its mesh, or the best primitive's surface), from
// the approaches of the given primitives, GraspIt!-style (seed 002 §IV-C).
std::vector<ListedGrasp> simulated_grasps(const core::Mesh& model, const std::vector<grasp::Primitive>& primitives,
                                          const grasp::Hand& hand) {
  std::vector<ListedGrasp> out;
  for (const grasp::MeshGrasp& g : grasp::plan_mesh_grasps(model, primitives, hand).grasps) {
    double opening = 0;  // the widest gap between two contacts, across the hand
    for (std::size_t a = 0; a < g.contacts.size(); ++a) {
      for (std::size_t b = a + 1; b < g.contacts.size(); ++b) {
        opening = std::max(opening, (g.contacts[a].point - g.contacts[b].point).norm());
      }
    }
    out.push_back({g.T_object_grasp, g.quality.epsilon, g.quality.volume, opening, g.quality.force_closure, g.preshape});
  }
  return out;
}

nlohmann::json plan_subject(const GraspSubject& s, const GraspOptions& o) {
  nlohmann::json j;
  j["subject"] = s.label;
  j["points"] = s.points.size();
  auto t0 = std::chrono::steady_clock::now();
  const SubjectShapes shapes = subject_primitives(s);
  const std::vector<grasp::Primitive>& primitives = shapes.primitives;
  const double primitives_ms = ms_since(t0);
  t0 = std::chrono::steady_clock::now();
  std::vector<ListedGrasp> grasps;
  std::string source = "simulated", frame = "contacts";
  grasp::ParallelJawHand jaw;
  jaw.max_opening_m = o.max_opening_m;
  jaw.friction = o.friction;
  const bool stored_planned = !s.stored.empty() && s.stored.front().preshape != "default";
  const bool analytic_jaws = o.hand == "parallel" && o.hand_urdf.empty();
  if (stored_planned && !o.replan && analytic_jaws) {
    source = "database";
    frame = "fingertips";
    for (const recognize::Grasp& g : s.stored) {
      grasps.push_back({g.T_object_gripper, g.epsilon, g.volume, g.width_m, g.force_closure, g.preshape});
    }
  } else if (analytic_jaws && !s.mesh) {
    // The fast path for measured points: the jaws closed on the best primitive itself.
    source = "primitive";
    const grasp::Primitive& best = shapes.grasped();
    const grasp::GraspGenParams generation = s.table ? recognize::fast_grasp_params().generation : grasp::GraspGenParams{};
    for (const grasp::GraspCandidate& c : grasp::parallel_jaw_grasps(best, jaw, generation)) {
      grasps.push_back({best.T_frame_primitive * c.T_primitive_grasp, c.quality.epsilon, c.quality.volume, c.opening_m,
                        c.quality.force_closure, c.preshape});
    }
  } else {
    grasp::ThreeFingerHandParams three;
    three.friction = o.friction;
    const grasp::Hand hand = !o.hand_urdf.empty()   ? robot::grasp_hand(robot::RobotModel::load_urdf(o.hand_urdf), o.friction)
                             : o.hand == "parallel" ? grasp::parallel_jaw_hand(jaw)
                                                    : grasp::three_finger_hand(three);
    if (s.mesh) {
      grasps = simulated_grasps(*s.mesh, primitives, hand);
    } else {
      source = "simulated on the primitive";
      grasps = simulated_grasps(grasp::primitive_mesh(shapes.grasped()), {shapes.grasped()}, hand);
    }
  }
  const double grasps_ms = ms_since(t0);
  j["grasp_source"] = source;
  j["grasp_frame"] = frame;
  j["primitives"] = nlohmann::json::array();
  for (const grasp::Primitive& p : primitives) {
    j["primitives"].push_back({{"type", std::string(grasp::to_string(p.type))},
                               {"T", pose_row_major(p.T_frame_primitive)},
                               {"size", vec3(p.size)},
                               {"rms_m", p.rms_m}});
  }
  if (shapes.surface) {
    j["surface"] = {{"type", std::string(grasp::to_string(shapes.surface->type))},
                    {"T", pose_row_major(shapes.surface->T_frame_primitive)},
                    {"size", vec3(shapes.surface->size)},
                    {"rms_m", shapes.surface->rms_m}};
  }
  j["grasps"] = nlohmann::json::array();
  std::size_t closures = 0;
  for (std::size_t k = 0; k < grasps.size(); ++k) {
    const ListedGrasp& g = grasps[k];
    closures += g.force_closure ? 1 : 0;
    if (k >= o.top) continue;
    j["grasps"].push_back({{"T_object_grasp", pose_row_major(g.T_object_grasp)},
                           {"epsilon", g.epsilon},
                           {"volume", g.volume},
                           {"force_closure", g.force_closure},
                           {"preshape", g.preshape},
                           {"opening_m", g.opening_m}});
  }
  j["candidates"] = grasps.size();
  j["force_closure_candidates"] = closures;
  j["timing_ms"] = {{"primitives", primitives_ms}, {"grasps", grasps_ms}};
  return j;
}

void print_subject(const nlohmann::json& j, double max_opening_m, std::size_t top) {
  std::printf("%s: %zu points\n", j["subject"].get<std::string>().c_str(), j["points"].get<std::size_t>());
  for (const auto& p : j["primitives"]) {
    const auto size = p["size"].get<std::vector<double>>();
    std::printf("  primitive:  %-8s size %.4f x %.4f x %.4f m, rms %.2f mm\n", p["type"].get<std::string>().c_str(), size[0],
                size[1], size[2], p["rms_m"].get<double>() * 1000);
  }
  if (j.contains("surface")) {
    const auto size = j["surface"]["size"].get<std::vector<double>>();
    std::printf("  surface:    %-8s size %.4f x %.4f x %.4f m, rms %.2f mm (the best volume on the points seen; grasps go here)\n",
                j["surface"]["type"].get<std::string>().c_str(), size[0], size[1], size[2],
                j["surface"]["rms_m"].get<double>() * 1000);
  }
  std::printf("  grasps:     %zu candidates (%s), %zu in force closure (jaws open to %.3f m)\n",
              j["candidates"].get<std::size_t>(), j["grasp_source"].get<std::string>().c_str(),
              j["force_closure_candidates"].get<std::size_t>(), max_opening_m);
  std::size_t k = 0;
  for (const auto& g : j["grasps"]) {
    if (k++ >= top) break;
    const auto T = g["T_object_grasp"].get<std::vector<double>>();  // row-major 4 x 4
    std::printf("    #%-2zu %-20s epsilon %.4f, opening %.3f m, approach (%.2f, %.2f, %.2f) at (%.3f, %.3f, %.3f)%s\n", k,
                g["preshape"].get<std::string>().c_str(), g["epsilon"].get<double>(), g["opening_m"].get<double>(), T[2],
                T[6], T[10], T[3], T[7], T[11], g["force_closure"].get<bool>() ? "" : " (no force closure)");
  }
  std::printf("  timing:     primitives %.2f ms, grasps %.2f ms\n", j["timing_ms"]["primitives"].get<double>(),
              j["timing_ms"]["grasps"].get<double>());
}

}  // namespace

void add_grasps_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand("grasps", "Shape primitives or bounding volumes of an object and its parallel-jaw grasps, "
                                           "ranked by wrench-space quality");
  auto opt = std::make_shared<GraspOptions>();
  cmd->add_option("INPUT", opt->subject.input,
                  "A mesh (.obj .ply .stl ...: sampled over its surface), one object's points (.pcd, .ply), or with "
                  "--cluster a scene cloud or dataset whose table's clusters to grasp; metres");
  cmd->add_option("--db", opt->subject.db, "An object database (wsm db build): grasp its --model");
  cmd->add_option("--model", opt->subject.model, "The database object (with --db); its stored grasps are listed");
  cmd->add_option("--cluster", opt->subject.cluster,
                  "K or all: the cluster(s) on INPUT's table (as `wsm segment` numbers them, largest first), each "
                  "modelled by its upright bounding volume (grasps on its fitted surface)");
  cmd->add_flag("--world", opt->subject.world, "With --cluster: a dataset input in its world frame");
  cmd->add_option("--hand", opt->hand,
                  "The hand: parallel (a two-finger parallel gripper, Franka-like) or three-finger (preshapes basic, "
                  "pinch, tripod)")
      ->capture_default_str()
      ->check(CLI::IsMember({"parallel", "three-finger"}));
  cmd->add_option("--hand-urdf", opt->hand_urdf,
                  "A robot URDF whose own parallel gripper is the hand (its palm and fingers bounded by boxes, fully "
                  "open); instead of --hand")
      ->check(CLI::ExistingFile);
  cmd->add_option("--max-opening", opt->max_opening_m, "Widest gap between the parallel jaws, metres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--friction", opt->friction, "Coulomb friction of the pads")->capture_default_str()->check(CLI::NonNegativeNumber);
  cmd->add_option("--samples", opt->subject.samples, "Points sampled on a mesh's surface")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--top", opt->top, "How many grasps to list")->capture_default_str();
  cmd->add_flag("--replan", opt->replan, "With --db: plan again instead of listing the stored grasps");
  cmd->footer(
      "Meshes are decomposed into primitives and the hand's approach and closing simulated against the\n"
      "mesh; clusters and point sets get the parallel jaws closed on their best primitive (the fast\n"
      "path). Grasp frames (input's frame): z the approach, y the closing axis, origin midway between\n"
      "the contacts (grasp_frame \"contacts\"), or at the fingertips for a database's stored grasps\n"
      "(\"fingertips\"). Examples:\n"
      "  wsm grasps $D/ycb_meshes_untextured/003_cracker_box_textured.obj --json\n"
      "  wsm grasps $D/pcl_table_scenes/table_scene_mug_stereo_textured.pcd --cluster all\n"
      "  wsm grasps $D/ycb_meshes_untextured/005_tomato_soup_can_textured.obj --hand three-finger\n"
      "  wsm grasps can.obj --hand-urdf $D/robot_franka_panda/drake_models/urdf/panda_arm_hand.urdf\n"
      "  wsm grasps --db db --model cereal_box_0");
  cmd->callback([opt, &global] {
    core::StageTimer timer;
    const std::vector<GraspSubject> subjects = load_grasp_subjects(opt->subject, timer);
    nlohmann::json j;
    j["input"] = opt->subject.input.empty() ? opt->subject.db : opt->subject.input;
    j["hand"] = {{"type", opt->hand_urdf.empty() ? opt->hand : "urdf"}, {"max_opening_m", opt->max_opening_m}, {"friction", opt->friction}};
    if (!opt->hand_urdf.empty()) j["hand"]["urdf"] = opt->hand_urdf;
    std::vector<nlohmann::json> planned;
    for (const GraspSubject& s : subjects) {
      auto stage = timer.scope("plan");
      planned.push_back(plan_subject(s, *opt));
    }
    if (opt->subject.cluster == "all") {
      j["clusters"] = planned;
      j["timing_ms"] = timings_json(timer);
    } else {
      j.update(planned.front());
      j["timing_ms"].update(timings_json(timer));
    }
    if (global.json) {
      std::cout << j.dump(2) << '\n';
      return;
    }
    if (global.quiet) return;
    std::printf("input:      %s\n", j["input"].get<std::string>().c_str());
    if (planned.empty()) std::printf("no clusters on the table\n");
    for (const auto& p : planned) print_subject(p, opt->max_opening_m, opt->top);
    std::printf("timing:     %s\n", timing_text(timings_json(timer)).c_str());
  });
}

}  // namespace wsm::cli
