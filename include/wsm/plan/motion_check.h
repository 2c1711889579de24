// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// Checks of a straight joint-space motion: the planner's fast one, at states a fixed
// displacement apart, and the exact one every returned path passes (issue 9: OMPL's discrete
// motion check alone can let a path clip an obstacle).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "wsm/plan/arm_checker.h"
#include "wsm/plan/export.h"

namespace wsm::plan {

struct MotionCheckParams {
  /// The planner's check: states along the motion at most this far apart in the displacement
  /// of any point of the arm (ArmChecker::displacement_bound).
  double step_m = 0.01;
  /// The exact check: the arm must stay at least this clear of the world along the motion.
  double min_clearance_m = 0.0005;
  /// The exact check tests self-collision at states at most this far apart in displacement.
  double self_step_m = 0.01;
  void validate(const char* where) const;
};

/// The planner's check: every state at most `step_m` of displacement apart along qa → qb
/// (qb included) is valid; qa is taken to be valid, as OMPL's MotionValidator takes a
/// motion's first state (it is not tested). Fast, not exact: an obstacle thinner than the
/// step can be clipped.
[[nodiscard]] WSM_PLAN_EXPORT bool motion_valid(const ArmChecker& checker, const CheckMode& mode,
                                                const Eigen::VectorXd& qa, const Eigen::VectorXd& qb,
                                                const MotionCheckParams& params = {});

/// What the exact check found.
struct MotionVerdict {
  bool ok = false;
  double t = 0;             ///< where along the motion (0..1) it failed
  int states = 0;           ///< states checked
  double min_clearance_m = 0;  ///< the least clearance met
  StateCollision collision; ///< why it failed
};

/// The exact check of qa → qb, by conservative advancement (the arm cannot move farther than
/// its clearance from one checked state to the next, so it cannot reach an obstacle between
/// them): at each state the world clearance d is measured and the next state is the one at
/// which no point can have moved more than d (ArmChecker::displacement_bound); in between,
/// states every `self_step_m` of displacement are tested for self-collision (the world test
/// at those is exact anyway). Fails where a state is invalid or nearer than
/// `min_clearance_m` to the world.
[[nodiscard]] WSM_PLAN_EXPORT MotionVerdict verify_motion(const ArmChecker& checker, const CheckMode& mode,
                                                          const Eigen::VectorXd& qa, const Eigen::VectorXd& qb,
                                                          const MotionCheckParams& params = {});

/// verify_motion along every segment of a path of waypoints; stops at the first failure (its
/// `t` is then the segment's index plus the fraction along it).
[[nodiscard]] WSM_PLAN_EXPORT MotionVerdict verify_path(const ArmChecker& checker, const CheckMode& mode,
                                                        const std::vector<Eigen::VectorXd>& path,
                                                        const MotionCheckParams& params = {});

}  // namespace wsm::plan
