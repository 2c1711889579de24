// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/plan/joint_planner.h"

#include <ompl/base/MotionValidator.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/est/BiEST.h>
#include <ompl/geometric/planners/kpiece/BKPIECE1.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/kpiece/LBKPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRT.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/geometric/planners/rrt/RRTstar.h>
#include <ompl/geometric/planners/sbl/SBL.h>
#include <ompl/geometric/planners/stride/STRIDE.h>
#include <ompl/util/Console.h>

#include <algorithm>
#include <chrono>
#include <functional>
#include <map>
#include <random>
#include <stdexcept>

#include "wsm/core/checks.h"
#include "wsm/core/format.h"

namespace wsm::plan {

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace {

using Clock = std::chrono::steady_clock;
double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

using PlannerMaker = std::function<ob::PlannerPtr(const ob::SpaceInformationPtr&)>;

const std::map<std::string, PlannerMaker, std::less<>>& planners() {
  static const std::map<std::string, PlannerMaker, std::less<>> table = {
      {"rrtconnect", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTConnect>(si); }},
      {"rrt", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRT>(si); }},
      {"rrtstar", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::RRTstar>(si); }},
      {"prm", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::PRM>(si); }},
      {"lazyprm", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::LazyPRM>(si); }},
      {"kpiece", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::KPIECE1>(si); }},
      {"bkpiece", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::BKPIECE1>(si); }},
      {"lbkpiece", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::LBKPIECE1>(si); }},
      {"est", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::BiEST>(si); }},
      {"sbl", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::SBL>(si); }},
      {"stride", [](const ob::SpaceInformationPtr& si) { return std::make_shared<og::STRIDE>(si); }},
  };
  return table;
}

// Samples from our own seeded engine: OMPL's samplers draw from a process-wide seed, which
// would make two plans with the same parameters differ (STYLE: no global RNG).
class SeededSampler final : public ob::StateSampler {
 public:
  SeededSampler(const ob::StateSpace* space, std::uint64_t seed) : ob::StateSampler(space), engine_(seed) {}

  void sampleUniform(ob::State* state) override {
    const auto& b = space_->as<ob::RealVectorStateSpace>()->getBounds();
    auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    for (std::size_t i = 0; i < b.low.size(); ++i) s->values[i] = uniform(b.low[i], b.high[i]);
  }
  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const auto& b = space_->as<ob::RealVectorStateSpace>()->getBounds();
    auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    const auto* n = near->as<ob::RealVectorStateSpace::StateType>();
    for (std::size_t i = 0; i < b.low.size(); ++i) {
      s->values[i] = uniform(std::max(b.low[i], n->values[i] - distance), std::min(b.high[i], n->values[i] + distance));
    }
  }
  void sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) override {
    const auto& b = space_->as<ob::RealVectorStateSpace>()->getBounds();
    auto* s = state->as<ob::RealVectorStateSpace::StateType>();
    const auto* m = mean->as<ob::RealVectorStateSpace::StateType>();
    std::normal_distribution<double> g(0.0, stdDev);
    for (std::size_t i = 0; i < b.low.size(); ++i) s->values[i] = std::clamp(m->values[i] + g(engine_), b.low[i], b.high[i]);
  }

 private:
  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(engine_); }
  std::mt19937_64 engine_;
};

Eigen::VectorXd to_vector(const ob::State* state, int dof) {
  const auto* s = state->as<ob::RealVectorStateSpace::StateType>();
  Eigen::VectorXd q(dof);
  for (int i = 0; i < dof; ++i) q[i] = s->values[i];
  return q;
}

// Motions checked at states a fixed displacement of the arm apart (motion_valid), not at
// OMPL's fraction of the space's extent, which means nothing in metres.
class ArmMotionValidator final : public ob::MotionValidator {
 public:
  ArmMotionValidator(const ob::SpaceInformationPtr& si, const ArmChecker& checker, const CheckMode& mode,
                     const MotionCheckParams& params, int dof)
      : ob::MotionValidator(si), checker_(checker), mode_(mode), params_(params), dof_(dof) {}
  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool ok = motion_valid(checker_, mode_, to_vector(s1, dof_), to_vector(s2, dof_), params_);
    (ok ? valid_ : invalid_)++;
    return ok;
  }
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    // Walk from s1 in steps and report the last valid state (used by some planners).
    const Eigen::VectorXd a = to_vector(s1, dof_), b = to_vector(s2, dof_);
    const double L = checker_.displacement_bound(a, b, mode_);
    const int n = std::max(1, static_cast<int>(std::ceil(L / params_.step_m)));
    for (int i = 1; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      if (!checker_.valid(a + t * (b - a), mode_)) {
        last_valid.second = static_cast<double>(i - 1) / n;
        if (last_valid.first) si_->getStateSpace()->interpolate(s1, s2, last_valid.second, last_valid.first);
        invalid_++;
        return false;
      }
    }
    valid_++;
    return true;
  }

 private:
  const ArmChecker& checker_;
  CheckMode mode_;
  MotionCheckParams params_;
  int dof_;
};

// Random shortcuts: join two waypoints directly when the motion between them is free.
void shortcut(std::vector<Eigen::VectorXd>& path, const ArmChecker& checker, const CheckMode& mode,
              const MotionCheckParams& motion, int attempts, std::mt19937_64& engine) {
  for (int k = 0; k < attempts && path.size() > 2; ++k) {
    std::uniform_int_distribution<std::size_t> pick(0, path.size() - 1);
    std::size_t i = pick(engine), j = pick(engine);
    if (i > j) std::swap(i, j);
    if (j < i + 2) continue;
    if (motion_valid(checker, mode, path[i], path[j], motion)) {
      path.erase(path.begin() + static_cast<std::ptrdiff_t>(i) + 1, path.begin() + static_cast<std::ptrdiff_t>(j));
    }
  }
  // Then every waypoint that its neighbours can do without, in order.
  for (std::size_t i = 1; i + 1 < path.size();) {
    if (motion_valid(checker, mode, path[i - 1], path[i + 1], motion)) {
      path.erase(path.begin() + static_cast<std::ptrdiff_t>(i));
    } else {
      ++i;
    }
  }
}

}  // namespace

void JointPlanParams::validate(const char* where) const {
  if (!planners().contains(planner)) {
    std::string names;
    for (const auto& [name, make] : planners()) names += (names.empty() ? "" : ", ") + name;
    throw std::invalid_argument(core::format_message(where, "planner '", planner, "' is not one of ", names));
  }
  core::require_finite_positive(where, "max_time_s", max_time_s);
  if (max_calls < 1) throw std::invalid_argument(core::format_message(where, "max_calls=", max_calls, " must be >= 1"));
  if (shortcut_attempts < 0) {
    throw std::invalid_argument(core::format_message(where, "shortcut_attempts=", shortcut_attempts, " must be >= 0"));
  }
  motion.validate(where);
}

const std::vector<std::string>& joint_planner_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& [name, make] : planners()) n.push_back(name);
    return n;
  }();
  return names;
}

std::string_view to_string(JointPlanStatus status) {
  switch (status) {
    case JointPlanStatus::ok: return "ok";
    case JointPlanStatus::start_invalid: return "start_invalid";
    case JointPlanStatus::goal_invalid: return "goal_invalid";
    case JointPlanStatus::no_path: return "no_path";
  }
  return "unknown";
}

JointPath plan_joint_path(const ArmChecker& checker, const CheckMode& mode, const Eigen::VectorXd& start,
                          const Eigen::VectorXd& goal, const JointPlanParams& params) {
  constexpr const char* kWhere = "wsm::plan::plan_joint_path";
  params.validate(kWhere);
  const robot::RobotModel& robot = checker.robot();
  const int dof = robot.dof();
  if (start.size() != dof || goal.size() != dof || !start.allFinite() || !goal.allFinite()) {
    throw std::invalid_argument(core::format_message(kWhere, "start and goal must have ", dof, " finite joint values (got ",
                                                     start.size(), " and ", goal.size(), ")"));
  }
  JointPath out;
  StateCollision why;
  if (!checker.valid(start, mode, &why)) {
    out.status = JointPlanStatus::start_invalid;
    out.detail = "the start is not valid: " + why.what;
    return out;
  }
  if (!checker.valid(goal, mode, &why)) {
    out.status = JointPlanStatus::goal_invalid;
    out.detail = "the goal is not valid: " + why.what;
    return out;
  }
  const auto t0 = Clock::now();
  std::mt19937_64 engine(params.seed);
  // The straight motion first: free more often than not outside the clutter.
  if (motion_valid(checker, mode, start, goal, params.motion)) {
    out.planning_ms = ms_since(t0);
    const auto tv = Clock::now();
    const MotionVerdict v = verify_motion(checker, mode, start, goal, params.motion);
    out.verify_ms = ms_since(tv);
    if (v.ok) {
      out.status = JointPlanStatus::ok;
      out.waypoints = {start, goal};
      return out;
    }
  }

  ompl::msg::setLogLevel(ompl::msg::LOG_NONE);  // the library never prints
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned>(dof));
  ob::RealVectorBounds bounds(static_cast<unsigned>(dof));
  for (int i = 0; i < dof; ++i) {
    bounds.setLow(static_cast<unsigned>(i), robot.lower()[i]);
    bounds.setHigh(static_cast<unsigned>(i), robot.upper()[i]);
  }
  space->setBounds(bounds);
  for (int call = 0; call < params.max_calls; ++call) {
    const std::uint64_t seed = engine();
    space->setStateSamplerAllocator(
        [seed](const ob::StateSpace* s) { return std::make_shared<SeededSampler>(s, seed); });
    auto si = std::make_shared<ob::SpaceInformation>(space);
    si->setStateValidityChecker([&](const ob::State* s) { return checker.valid(to_vector(s, dof), mode); });
    si->setMotionValidator(std::make_shared<ArmMotionValidator>(si, checker, mode, params.motion, dof));
    si->setup();
    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::ScopedState<> s(space), g(space);
    for (int i = 0; i < dof; ++i) {
      s[static_cast<unsigned>(i)] = start[i];
      g[static_cast<unsigned>(i)] = goal[i];
    }
    pdef->setStartAndGoalStates(s, g);
    ob::PlannerPtr planner = planners().find(params.planner)->second(si);
    planner->setProblemDefinition(pdef);
    planner->setup();
    ++out.planner_calls;
    const ob::PlannerStatus status = planner->solve(params.max_time_s);
    if (status != ob::PlannerStatus::EXACT_SOLUTION) continue;
    auto* path = pdef->getSolutionPath()->as<og::PathGeometric>();
    std::vector<Eigen::VectorXd> waypoints;
    for (unsigned i = 0; i < path->getStateCount(); ++i) waypoints.push_back(to_vector(path->getState(i), dof));
    waypoints.front() = start;
    waypoints.back() = goal;
    shortcut(waypoints, checker, mode, params.motion, params.shortcut_attempts, engine);
    out.planning_ms = ms_since(t0) - out.verify_ms;
    const auto tv = Clock::now();
    const MotionVerdict v = verify_path(checker, mode, waypoints, params.motion);
    out.verify_ms += ms_since(tv);
    if (v.ok) {
      out.status = JointPlanStatus::ok;
      out.waypoints = std::move(waypoints);
      return out;
    }
    out.detail = "a path failed the exact check: " + v.collision.what;
  }
  out.planning_ms = ms_since(t0) - out.verify_ms;
  out.status = JointPlanStatus::no_path;
  if (out.detail.empty()) {
    out.detail = core::format_message("", "no path found by ", params.planner, " in ", out.planner_calls, " call(s) of ",
                                      params.max_time_s, " s");
  }
  return out;
}

}  // namespace wsm::plan
