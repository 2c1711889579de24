// SPDX-License-Identifier: BSD-3-Clause
// `wsm plan`: the arm's motion to pick the target out of a workspace model (seed 000 §4.4,
// Fig. 10): start → access pose → straight to the grasp → straight out to the removal pose →
// goal; with --no-access, the seed's baseline without accessibility analysis.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "json_out.h"
#include "workspace_target.h"
#include "wsm/plan/pick_task.h"
#include "wsm/render/renderer.h"
#include "wsm/robot/robot_model.h"
#include "wsm/scene/workspace_file.h"

namespace wsm::cli {

namespace {

struct PlanOptions {
  std::string scene;
  int target = -1;
  std::string db;
  std::string robot;  ///< URDF; empty: the built-in arm
  std::string tip;
  std::vector<double> base;  ///< x, y, z, yaw
  std::vector<double> start, goal;
  bool no_access = false;
  bool allow_unknown = false;
  plan::PickTaskParams params{};
};

Eigen::VectorXd joints(const std::vector<double>& v, const robot::RobotModel& r, const char* option) {
  if (static_cast<int>(v.size()) != r.dof()) {
    throw std::invalid_argument(std::string(option) + " needs " + std::to_string(r.dof()) + " joint values for " + r.name() +
                                " (got " + std::to_string(v.size()) + ")");
  }
  Eigen::VectorXd q(r.dof());
  for (int i = 0; i < r.dof(); ++i) q[i] = v[static_cast<std::size_t>(i)];
  if (!r.within_limits(q, 1e-9)) {
    std::string limits;
    for (int i = 0; i < r.dof(); ++i) {
      if (q[i] < r.lower()[i] || q[i] > r.upper()[i]) {
        limits += " " + r.joint_names()[static_cast<std::size_t>(i)] + "=" + std::to_string(q[i]) + " not in [" +
                  std::to_string(r.lower()[i]) + ", " + std::to_string(r.upper()[i]) + "]";
      }
    }
    throw std::invalid_argument(std::string(option) + " violates the joint limits:" + limits);
  }
  return q;
}

nlohmann::json q_json(const Eigen::VectorXd& q) {
  nlohmann::json j = nlohmann::json::array();
  for (Eigen::Index i = 0; i < q.size(); ++i) j.push_back(q[i]);
  return j;
}

nlohmann::json result_json(const plan::PickTaskResult& r, const robot::RobotModel& robot, const core::Pose& T_world_base,
                           const scene::ModelObject& target, bool use_access) {
  const plan::PickPlan& p = r.plan;
  nlohmann::json j;
  j["success"] = p.status == plan::PickStatus::ok;
  j["status"] = std::string(plan::to_string(p.status));
  if (!p.detail.empty()) j["status_detail"] = p.detail;
  j["mode"] = use_access ? "access" : "no-access";
  j["target"] = {{"id", target.id}, {"name", target.name}};
  j["robot"] = {{"name", robot.name()}, {"dof", robot.dof()}, {"joints", robot.joint_names()}};
  const double yaw = std::atan2(T_world_base.linear()(1, 0), T_world_base.linear()(0, 0));
  j["base"] = {T_world_base.translation().x(), T_world_base.translation().y(), T_world_base.translation().z(), yaw};
  j["segments"] = nlohmann::json::array();
  for (const plan::PlanSegment& s : p.segments) {
    nlohmann::json w = nlohmann::json::array();
    for (const Eigen::VectorXd& q : s.waypoints) w.push_back(q_json(q));
    j["segments"].push_back({{"kind", s.kind == plan::PlanSegment::Kind::free ? "free" : "linear"}, {"name", s.name},
                             {"holding", s.holding}, {"planning_ms", s.planning_ms}, {"waypoints", std::move(w)}});
  }
  j["planning_ms"] = p.planning_ms;
  j["verify_ms"] = p.verify_ms;
  j["access_ms"] = r.access_ms;
  j["world_ms"] = r.world_ms;
  j["planner_calls"] = p.planner_calls;
  j["ik_calls"] = p.ik_calls;
  j["grasps_available"] = r.access.grasps.size();
  j["grasp_source"] = std::string(access::to_string(r.access.grasp_source));
  j["grasps_tried"] = p.grasps_tried;
  if (p.grasp >= 0) {
    const access::GraspCandidate& g = p.candidate;
    j["grasp"] = {{"index", p.grasp}, {"score", g.score}, {"direction", g.direction}, {"opening_m", g.opening_m},
                  {"T_grasp", pose_row_major(g.T_world_grasp)}, {"planned", g.planned}};
    if (g.planned) {
      j["grasp"]["epsilon"] = g.epsilon;
      j["grasp"]["preshape"] = g.preshape;
    }
  }
  j["world"] = {{"planes", r.world.planes}, {"objects", r.world.objects}, {"octree_cells", r.world.cells},
                {"cell_boxes", r.world.cell_boxes}};
  j["locality_radius_m"] = r.access.locality.radius_m;
  return j;
}

void print_text(const nlohmann::json& j) {
  std::printf("robot:    %s (%d joints) at (%.3f, %.3f, %.3f), yaw %.3f rad\n", j["robot"]["name"].get<std::string>().c_str(),
              j["robot"]["dof"].get<int>(), j["base"][0].get<double>(), j["base"][1].get<double>(), j["base"][2].get<double>(),
              j["base"][3].get<double>());
  std::printf("target:   %d (%s), %s\n", j["target"]["id"].get<int>(), j["target"]["name"].get<std::string>().c_str(),
              j["mode"].get<std::string>().c_str());
  std::printf("result:   %s%s\n", j["status"].get<std::string>().c_str(),
              j.contains("status_detail") ? (": " + j["status_detail"].get<std::string>()).c_str() : "");
  for (const auto& s : j["segments"]) {
    std::printf("  %-14s %-6s %3zu waypoints%s, %.1f ms\n", s["name"].get<std::string>().c_str(),
                s["kind"].get<std::string>().c_str(), s["waypoints"].size(), s["holding"].get<bool>() ? ", holding" : "",
                s["planning_ms"].get<double>());
  }
  if (j.contains("grasp")) {
    std::printf("grasp:    #%d of %zu, score %.3f (tried %d)\n", j["grasp"]["index"].get<int>() + 1,
                j["grasps_available"].get<std::size_t>(), j["grasp"]["score"].get<double>(), j["grasps_tried"].get<int>());
  }
  std::printf("planning: %.1f ms (exact checks %.1f ms), %d planner calls, %d IK calls; access analysis %.1f ms\n",
              j["planning_ms"].get<double>(), j["verify_ms"].get<double>(), j["planner_calls"].get<int>(),
              j["ik_calls"].get<int>(), j["access_ms"].get<double>());
}

void run(PlanOptions o, const GlobalOptions& global) {
  scene::WorkspaceModel model = scene::load_workspace(o.scene);
  const std::size_t ti = target_index(model, o.target, o.scene);
  if (!o.db.empty()) use_database_entry(model, ti, o.db);
  robot::RobotLoadParams lp;
  lp.tip_link = o.tip;
  const robot::RobotModel robot = o.robot.empty() ? robot::RobotModel::builtin(lp) : robot::RobotModel::load_urdf(o.robot, lp);
  core::Pose T_world_base = plan::base_beside_table(model, ti);
  if (!o.base.empty()) {
    for (double v : o.base) {
      if (!std::isfinite(v)) throw std::invalid_argument("--base values must be finite");
    }
    T_world_base = core::Pose::Identity();
    T_world_base.translation() = Eigen::Vector3d(o.base[0], o.base[1], o.base[2]);
    T_world_base.linear() = Eigen::AngleAxisd(o.base[3], Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  const Eigen::VectorXd start = o.start.empty() ? robot.reference_configuration() : joints(o.start, robot, "--start");
  if (!o.goal.empty()) o.params.pick.goal = joints(o.goal, robot, "--goal");
  o.params.pick.use_access = !o.no_access;
  o.params.access.unknown_is_obstacle = !o.allow_unknown;

  render::Renderer renderer;
  const plan::PickTaskResult r = plan::run_pick_task(renderer, model, ti, robot, T_world_base, start, o.params);
  nlohmann::json j = result_json(r, robot, T_world_base, model.objects[ti], !o.no_access);
  j["scene"] = o.scene;
  if (global.json) {
    std::printf("%s\n", j.dump(2).c_str());
  } else if (!global.quiet) {
    print_text(j);
  }
  if (r.plan.status != plan::PickStatus::ok) {
    throw std::runtime_error("no plan: " + std::string(plan::to_string(r.plan.status)) + ": " + r.plan.detail);
  }
}

}  // namespace

void add_plan_command(CLI::App& app, const GlobalOptions& global) {
  auto* cmd = app.add_subcommand(
      "plan", "Plan the arm's motion to pick the target: start, access pose, straight grasp and removal, goal");
  auto opt = std::make_shared<PlanOptions>();
  cmd->add_option("scene", opt->scene, "A workspace model folder (workspace.json) or a wsm sim scene (its ground truth)")
      ->required();
  cmd->add_option("--target", opt->target, "Object id of the target (default: the one the scene marks as target)");
  cmd->add_option("--db", opt->db, "Object database (wsm db build): take the target's accessible directions and planned grasps from it");
  cmd->add_option("--robot", opt->robot, "Robot URDF (default: the built-in 7-DOF arm wsm_arm)");
  cmd->add_option("--tip", opt->tip, "URDF link the gripper hangs from (default: found from the finger joints)");
  cmd->add_option("--base", opt->base, "Robot base x,y,z,yaw in the world (default: beside the table, facing the target)")
      ->expected(4)->delimiter(',');
  cmd->add_option("--start", opt->start, "Start configuration q1,...,qn (default: the robot's zero pose within its limits)")
      ->delimiter(',');
  cmd->add_option("--goal", opt->goal, "Goal configuration q1,...,qn (default: back to the start)")->delimiter(',');
  cmd->add_flag("--no-access", opt->no_access,
                "Baseline without accessibility analysis: plan straight to the database's grasps, in order");
  cmd->add_flag("--allow-unknown", opt->allow_unknown, "Unknown octree cells do not block (default: they do near the target)");
  auto& pp = opt->params.pick;
  cmd->add_option("--planner", pp.planner.planner, "OMPL planner: rrtconnect, rrt, rrtstar, prm, lazyprm, kpiece, bkpiece, "
                                                   "lbkpiece, est, sbl, stride")->capture_default_str();
  cmd->add_option("--time", pp.planner.max_time_s, "Time limit per planner call, seconds")->capture_default_str();
  cmd->add_option("--seed", pp.planner.seed, "Seed of the planner's samples")->capture_default_str();
  cmd->add_option("--max-grasps", pp.max_grasps, "Grasps to try, best first")->capture_default_str();
  cmd->add_option("--approach", pp.max_approach_m, "Longest straight approach and removal line, metres")
      ->capture_default_str();
  cmd->callback([opt, &global] { run(*opt, global); });
}

}  // namespace wsm::cli
