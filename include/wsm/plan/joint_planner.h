// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Collision-free motion of the whole arm in joint space, outside the locality sphere (seed 000
// §4.4: "from the initial pose to the access pose" and "from the removal pose to the goal
// pose"), with OMPL's sampling-based planners and the exact check of every returned path.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "wsm/plan/arm_checker.h"
#include "wsm/plan/export.h"
#include "wsm/plan/motion_check.h"

namespace wsm::plan {

struct JointPlanParams {
  /// OMPL planner: rrtconnect (default), rrt, rrtstar, prm, lazyprm, kpiece, bkpiece, lbkpiece,
  /// est, sbl, stride (joint_planner_names()).
  std::string planner = "rrtconnect";
  double max_time_s = 1.0;     ///< per planner call
  int max_calls = 3;           ///< planner calls when the exact check rejects a path
  int shortcut_attempts = 60;  ///< random shortcuts of the found path
  MotionCheckParams motion{};
  std::uint64_t seed = 1;      ///< the planner's samples; same seed, same path
  void validate(const char* where) const;
};

/// The planners plan_joint_path knows.
[[nodiscard]] WSM_PLAN_EXPORT const std::vector<std::string>& joint_planner_names();

enum class JointPlanStatus {
  ok,
  start_invalid,  ///< the start configuration is in collision or outside the limits
  goal_invalid,   ///< likewise the goal
  no_path,        ///< no path found within the time (or none passed the exact check)
};
[[nodiscard]] WSM_PLAN_EXPORT std::string_view to_string(JointPlanStatus status);

struct JointPath {
  JointPlanStatus status = JointPlanStatus::no_path;
  std::string detail;                    ///< why, when not ok
  std::vector<Eigen::VectorXd> waypoints;  ///< start … goal, every segment exactly checked
  int planner_calls = 0;                 ///< 0 when the straight motion was free
  double planning_ms = 0;                ///< planner and shortcuts
  double verify_ms = 0;                  ///< the exact check
};

/// A path from `start` to `goal` for `checker` in `mode`: the straight joint-space motion when
/// it is free, otherwise the named OMPL planner (states valid by ArmChecker::valid, motions by
/// motion_valid), random shortcuts, and the exact check (verify_path); a path the exact check
/// rejects is planned again with the next seed, up to `max_calls` times. Throws
/// std::invalid_argument for an unknown planner, bad parameters or configurations of the wrong
/// size. Deterministic for a given seed unless a planner call runs out of time.
[[nodiscard]] WSM_PLAN_EXPORT JointPath plan_joint_path(const ArmChecker& checker, const CheckMode& mode,
                                                        const Eigen::VectorXd& start, const Eigen::VectorXd& goal,
                                                        const JointPlanParams& params = {});

}  // namespace wsm::plan
