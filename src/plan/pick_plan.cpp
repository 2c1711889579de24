// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/plan/pick_plan.h"

#include <chrono>
#include <random>
#include <cmath>
#include <stdexcept>

#include "wsm/core/checks.h"
#include "wsm/core/format.h"

namespace wsm::plan {

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The jaws are symmetric: the grasp turned by π about the approach is the same grasp.
core::Pose flipped(const core::Pose& T, bool flip) {
  if (!flip) return T;
  core::Pose R = core::Pose::Identity();
  R.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T * R;
}

// The pose on the line from the grasp toward `T_far` (the sphere's exit), at most `max_m` from
// the grasp: the line's far part is free space the planner can cross as well.
core::Pose approach_pose(const core::Pose& T_grasp, const core::Pose& T_far, double max_m) {
  const Eigen::Vector3d d = T_far.translation() - T_grasp.translation();
  if (d.norm() <= max_m) return T_far;
  core::Pose T = T_far;
  T.translation() = T_grasp.translation() + d.normalized() * max_m;
  return T;
}

core::Pose lifted(core::Pose T, double lift_m) {
  T.translation().z() += lift_m;
  return T;
}

// Everything one pick attempt needs.
struct Context {
  const ArmChecker& checker;
  robot::Kinematics kin;
  const PickParams& params;
  PickPlan& plan;
  core::Pose T_base_world;
};

// IK of a world TCP pose, nearest `seed`.
std::optional<Eigen::VectorXd> solve_ik(Context& c, const core::Pose& T_world_tcp, const Eigen::VectorXd& seed,
                                        const robot::IkParams& ik) {
  // Out of the arm's reach: no need to ask the solver (a failing solve runs every restart).
  if ((T_world_tcp.translation() - c.checker.reach_centre()).norm() > c.checker.reach_radius_m()) return std::nullopt;
  ++c.plan.ik_calls;
  const robot::IkResult r = c.kin.solve(c.T_base_world * T_world_tcp, seed, ik);
  if (r.status != robot::IkStatus::ok) return std::nullopt;
  return r.q;
}

// IK of a pose the arm must stand at: the solution nearest `seed`, or when that one is in
// collision (a redundant arm reaches most poses in many ways), one from other starts.
std::optional<Eigen::VectorXd> solve_valid_ik(Context& c, const core::Pose& T_world_tcp, const Eigen::VectorXd& seed,
                                              const CheckMode& mode, std::string& why) {
  std::optional<Eigen::VectorXd> q = solve_ik(c, T_world_tcp, seed, c.params.ik);
  if (!q) return q;
  StateCollision collision;
  if (c.checker.valid(*q, mode, &collision)) return q;
  const robot::RobotModel& robot = c.checker.robot();
  std::mt19937_64 engine(c.params.ik.seed ^ 0x9e3779b97f4a7c15ULL);
  for (int k = 0; k < c.params.ik_retries; ++k) {
    Eigen::VectorXd s(robot.dof());
    for (int i = 0; i < robot.dof(); ++i) {
      s[i] = std::uniform_real_distribution<double>(robot.lower()[i], robot.upper()[i])(engine);
    }
    robot::IkParams ik = c.params.ik;
    ik.seed += static_cast<std::uint64_t>(k + 1);
    q = solve_ik(c, T_world_tcp, s, ik);
    if (q && c.checker.valid(*q, mode)) return q;
  }
  why = "every IK solution found is in collision: " + collision.what;
  return std::nullopt;
}

// A straight Cartesian line of the TCP from T_from (where q_from puts it) to T_to: IK at every
// step from the previous solution, each joint moving at most max_joint_step_rad per step, then
// the exact check of the joint path.
struct Line {
  bool ok = false;
  std::vector<Eigen::VectorXd> waypoints;
  std::string why;
};

Line straight_line(Context& c, const CheckMode& mode, const Eigen::VectorXd& q_from, const core::Pose& T_from,
                   const core::Pose& T_to) {
  Line line;
  const double length = (T_to.translation() - T_from.translation()).norm();
  const Eigen::Quaterniond qa(T_from.linear()), qb(T_to.linear());
  const double angle = qa.angularDistance(qb);
  const int n = std::max(1, static_cast<int>(std::ceil(std::max(length / c.params.linear_step_m, angle / 0.05))));
  robot::IkParams ik = c.params.ik;
  ik.restarts = 0;  // follow the line from the previous solution, never jump to another branch
  line.waypoints.push_back(q_from);
  for (int k = 1; k <= n; ++k) {
    const double t = static_cast<double>(k) / n;
    core::Pose T = core::Pose::Identity();
    T.linear() = qa.slerp(t, qb).toRotationMatrix();
    T.translation() = (1 - t) * T_from.translation() + t * T_to.translation();
    std::optional<Eigen::VectorXd> q = solve_ik(c, T, line.waypoints.back(), ik);
    if (!q) {
      // The local solver can stall even a step away; a few starts around, the nearest taken
      // (a jump to another branch is caught below).
      robot::IkParams wide = c.params.ik;
      wide.restarts = 4;
      q = solve_ik(c, T, line.waypoints.back(), wide);
    }
    if (!q) {
      line.why = core::format_message("", "no IK solution along the line at ", t * length, " m");
      return line;
    }
    if ((*q - line.waypoints.back()).cwiseAbs().maxCoeff() > c.params.max_joint_step_rad) {
      line.why = core::format_message("", "the arm cannot follow the line at ", t * length, " m (a joint jumps)");
      return line;
    }
    line.waypoints.push_back(*q);
  }
  const auto tv = Clock::now();
  const MotionVerdict v = verify_path(c.checker, mode, line.waypoints, c.params.planner.motion);
  c.plan.verify_ms += ms_since(tv);
  if (!v.ok) {
    line.why = "the line is not free: " + v.collision.what;
    return line;
  }
  line.ok = true;
  return line;
}

// A free segment by the planner; counts its calls.
std::optional<std::vector<Eigen::VectorXd>> free_motion(Context& c, const CheckMode& mode, const Eigen::VectorXd& from,
                                                        const Eigen::VectorXd& to, std::string& why) {
  JointPlanParams p = c.params.planner;
  p.seed = c.params.planner.seed + static_cast<std::uint64_t>(c.plan.planner_calls) * 7919;
  const JointPath path = plan_joint_path(c.checker, mode, from, to, p);
  c.plan.planner_calls += path.planner_calls;
  c.plan.verify_ms += path.verify_ms;
  if (path.status != JointPlanStatus::ok) {
    why = path.detail;
    return std::nullopt;
  }
  return path.waypoints;
}

// The target (its geometry built once per plan, `shape`) held as the hand holds it at q.
HeldObject held_at(const Context& c, const HeldObject& shape, const scene::ModelObject& target, const Eigen::VectorXd& q) {
  HeldObject h = shape;
  h.T_tcp_object = c.checker.tcp_world(q).inverse() * target.T_world_object;
  return h;
}

}  // namespace

void PickParams::validate(const char* where) const {
  planner.validate(where);
  core::require_finite_positive(where, "linear_step_m", linear_step_m);
  core::require_finite_positive(where, "max_joint_step_rad", max_joint_step_rad);
  core::require_finite_nonnegative(where, "lift_m", lift_m);
  core::require_finite_positive(where, "max_approach_m", max_approach_m);
  if (ik_retries < 0) throw std::invalid_argument(core::format_message(where, "ik_retries=", ik_retries, " must be >= 0"));
  if (max_grasps < 1) throw std::invalid_argument(core::format_message(where, "max_grasps=", max_grasps, " must be >= 1"));
}

std::string_view to_string(PickStatus status) {
  switch (status) {
    case PickStatus::ok: return "ok";
    case PickStatus::start_invalid: return "start_invalid";
    case PickStatus::goal_invalid: return "goal_invalid";
    case PickStatus::target_in_obstacle: return "target_in_obstacle";
    case PickStatus::no_grasp: return "no_grasp";
    case PickStatus::unreachable: return "unreachable";
    case PickStatus::no_path: return "no_path";
  }
  return "unknown";
}

PickPlan plan_pick(const ArmChecker& checker, const scene::WorkspaceModel& model, std::size_t target,
                   const std::vector<access::GraspCandidate>& grasps, const Eigen::VectorXd& start,
                   const PickParams& params) {
  constexpr const char* kWhere = "wsm::plan::plan_pick";
  params.validate(kWhere);
  const auto t0 = Clock::now();
  const robot::RobotModel& robot = checker.robot();
  if (target >= model.objects.size()) {
    throw std::invalid_argument(core::format_message(kWhere, "target=", target, " is not an object of the model (",
                                                     model.objects.size(), " objects)"));
  }
  if (start.size() != robot.dof() || !start.allFinite()) {
    throw std::invalid_argument(core::format_message(kWhere, "the start must have ", robot.dof(), " finite joint values (got ",
                                                     start.size(), ")"));
  }
  const Eigen::VectorXd goal = params.goal ? *params.goal : start;
  if (goal.size() != robot.dof() || !goal.allFinite()) {
    throw std::invalid_argument(core::format_message(kWhere, "the goal must have ", robot.dof(), " finite joint values (got ",
                                                     goal.size(), ")"));
  }
  PickPlan plan;
  auto finish = [&](PickStatus s, std::string detail) {
    plan.status = s;
    plan.detail = std::move(detail);
    plan.planning_ms = ms_since(t0);
    return plan;
  };
  const scene::ModelObject& object = model.objects[target];
  const CheckMode approach{true, nullptr, false};
  StateCollision why;
  if (!robot.within_limits(start)) return finish(PickStatus::start_invalid, "the start is outside the joint limits");
  if (!checker.valid(start, approach, &why)) return finish(PickStatus::start_invalid, "the start is in collision: " + why.what);
  if (!robot.within_limits(goal)) return finish(PickStatus::goal_invalid, "the goal is outside the joint limits");
  if (!checker.valid(goal, approach, &why)) return finish(PickStatus::goal_invalid, "the goal is in collision: " + why.what);
  // The target's geometry, for the overlap test here and in the hand from the grasp on.
  const HeldObject target_shape = HeldObject::from_mesh(object.mesh, core::Pose::Identity());
  {
    // The target standing inside another object or occupied space cannot be picked.
    fcl::CollisionObjectd o(target_shape.geometry, object.T_world_object.linear(), object.T_world_object.translation());
    o.computeAABB();
    WorldContact contact;
    if (checker.world().collides(o, {false, false}, &contact)) {
      return finish(PickStatus::target_in_obstacle, "the target overlaps " + contact.name);
    }
  }
  if (grasps.empty()) return finish(PickStatus::no_grasp, "there are no grasps to try");

  Context c{checker, robot::Kinematics(robot), params, plan, checker.T_world_base().inverse()};
  bool any_ik = false;
  std::string last_why;
  const int n = std::min(static_cast<int>(grasps.size()), params.max_grasps);
  // A collision-free IK solution at the pose the plan must stand at; records why not.
  auto stand_at = [&](const core::Pose& T, const char* what) {
    std::string why_not;
    std::optional<Eigen::VectorXd> q = solve_valid_ik(c, T, start, approach, why_not);
    if (q || !why_not.empty()) any_ik = true;  // reached (if only in collision)
    if (!q && !why_not.empty()) last_why = what + why_not;
    return q;
  };
  for (int gi = 0; gi < n; ++gi) {
    const access::GraspCandidate& g = grasps[static_cast<std::size_t>(gi)];
    ++plan.grasps_tried;
    for (int flip = 0; flip < 2; ++flip) {
      const auto ts = Clock::now();
      std::vector<PlanSegment> segments;
      const core::Pose T_grasp = flipped(g.T_world_grasp, flip != 0);
      if (params.use_access) {
        // Seed 000 Fig. 10: the planner to the access pose, straight lines inside the sphere.
        const core::Pose T_access = flipped(approach_pose(g.T_world_grasp, g.T_world_access, params.max_approach_m), flip != 0);
        const std::optional<Eigen::VectorXd> q_access = stand_at(T_access, "the access pose: ");
        if (!q_access) continue;
        const Line in = straight_line(c, {false, nullptr, false}, *q_access, T_access, T_grasp);
        if (!in.ok) {
          last_why = "access to grasp: " + in.why;
          continue;
        }
        const double in_ms = ms_since(ts);
        const auto to = Clock::now();
        const HeldObject held = held_at(c, target_shape, object, in.waypoints.back());
        const core::Pose T_removal =
            lifted(flipped(approach_pose(g.T_world_grasp, g.T_world_removal, params.max_approach_m), flip != 0), params.lift_m);
        const Line out = straight_line(c, {false, &held, true}, in.waypoints.back(), T_grasp, T_removal);
        if (!out.ok) {
          last_why = "grasp to removal: " + out.why;
          continue;
        }
        const double out_ms = ms_since(to);
        const auto tf = Clock::now();
        const auto to_access = free_motion(c, approach, start, *q_access, last_why);
        if (!to_access) continue;
        const double to_access_ms = ms_since(tf);
        const auto tg = Clock::now();
        const auto to_goal = free_motion(c, {false, &held, false}, out.waypoints.back(), goal, last_why);
        if (!to_goal) continue;
        segments.push_back({PlanSegment::Kind::free, "start-access", *to_access, false, to_access_ms});
        segments.push_back({PlanSegment::Kind::linear, "access-grasp", in.waypoints, false, in_ms});
        segments.push_back({PlanSegment::Kind::linear, "grasp-removal", out.waypoints, true, out_ms});
        segments.push_back({PlanSegment::Kind::free, "removal-goal", *to_goal, true, ms_since(tg)});
      } else {
        // The baseline: the planner straight to the grasp, a lift, the planner to the goal.
        const std::optional<Eigen::VectorXd> q_grasp = stand_at(T_grasp, "the grasp pose: ");
        if (!q_grasp) continue;
        const auto tf = Clock::now();
        const auto to_grasp = free_motion(c, approach, start, *q_grasp, last_why);
        if (!to_grasp) continue;
        const double to_grasp_ms = ms_since(tf);
        const auto tl = Clock::now();
        const HeldObject held = held_at(c, target_shape, object, *q_grasp);
        const Line up = straight_line(c, {false, &held, true}, *q_grasp, T_grasp, lifted(T_grasp, std::max(params.lift_m, 0.01)));
        if (!up.ok) {
          last_why = "the lift: " + up.why;
          continue;
        }
        const double lift_ms = ms_since(tl);
        const auto tg = Clock::now();
        const auto to_goal = free_motion(c, {false, &held, false}, up.waypoints.back(), goal, last_why);
        if (!to_goal) continue;
        segments.push_back({PlanSegment::Kind::free, "start-grasp", *to_grasp, false, to_grasp_ms});
        segments.push_back({PlanSegment::Kind::linear, "grasp-lift", up.waypoints, true, lift_ms});
        segments.push_back({PlanSegment::Kind::free, "lift-goal", *to_goal, true, ms_since(tg)});
      }
      plan.segments = std::move(segments);
      plan.grasp = gi;
      plan.candidate = g;
      return finish(PickStatus::ok, "");
    }
  }
  if (!any_ik) {
    return finish(PickStatus::unreachable, core::format_message("", "none of the ", plan.grasps_tried, " grasps tried has an IK solution ",
                                                                params.use_access ? "at its access pose" : "at its grasp pose",
                                                                ": the target is out of the arm's reach from its base"));
  }
  return finish(PickStatus::no_path, core::format_message("", "none of the ", plan.grasps_tried, " grasps tried led to a plan; the last: ",
                                                          last_why));
}

}  // namespace wsm::plan
