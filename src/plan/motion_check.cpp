// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/plan/motion_check.h"

#include <algorithm>
#include <cmath>

#include "wsm/core/checks.h"

namespace wsm::plan {

void MotionCheckParams::validate(const char* where) const {
  core::require_finite_positive(where, "step_m", step_m);
  core::require_finite_positive(where, "min_clearance_m", min_clearance_m);
  core::require_finite_positive(where, "self_step_m", self_step_m);
}

bool motion_valid(const ArmChecker& checker, const CheckMode& mode, const Eigen::VectorXd& qa,
                  const Eigen::VectorXd& qb, const MotionCheckParams& params) {
  params.validate("wsm::plan::motion_valid");
  const double L = checker.displacement_bound(qa, qb, mode);
  const int n = std::max(1, static_cast<int>(std::ceil(L / params.step_m)));
  // Ends first, then bisection order: a collision in the middle shows sooner.
  if (!checker.valid(qb, mode)) return false;
  for (int stride = 1 << static_cast<int>(std::ceil(std::log2(n))); stride >= 1; stride /= 2) {
    for (int i = stride; i < n; i += 2 * stride) {
      const double t = static_cast<double>(i) / n;
      if (!checker.valid(qa + t * (qb - qa), mode)) return false;
    }
    if (stride == 1) break;
  }
  return true;
}

MotionVerdict verify_motion(const ArmChecker& checker, const CheckMode& mode, const Eigen::VectorXd& qa,
                            const Eigen::VectorXd& qb, const MotionCheckParams& params) {
  params.validate("wsm::plan::verify_motion");
  MotionVerdict v;
  v.min_clearance_m = std::numeric_limits<double>::infinity();
  const double L = checker.displacement_bound(qa, qb, mode);
  double t = 0, next_clearance = 0;
  while (true) {
    const Eigen::VectorXd q = qa + t * (qb - qa);
    ++v.states;
    if (!checker.valid(q, mode, &v.collision)) {
      v.t = t;
      return v;
    }
    if (t >= next_clearance) {
      const double d = checker.clearance(q, mode);
      v.min_clearance_m = std::min(v.min_clearance_m, d);
      if (d < params.min_clearance_m) {
        v.t = t;
        v.collision = {StateCollision::Kind::world, "closer to an obstacle than the least clearance"};
        return v;
      }
      // No point moves farther than L·Δt: up to t + d/L the arm cannot reach what is d away.
      next_clearance = L > 0 ? t + d / L : 2.0;
    }
    if (t >= 1) break;
    // In between, states every self_step_m for self-collision (the world check rides along).
    const double self_step = L > 0 ? params.self_step_m / L : 1.0;
    t = std::min({1.0, next_clearance, t + self_step});
  }
  v.ok = true;
  v.t = 1;
  return v;
}

MotionVerdict verify_path(const ArmChecker& checker, const CheckMode& mode, const std::vector<Eigen::VectorXd>& path,
                          const MotionCheckParams& params) {
  MotionVerdict total;
  total.ok = true;
  total.min_clearance_m = std::numeric_limits<double>::infinity();
  if (path.size() == 1) {
    total = verify_motion(checker, mode, path[0], path[0], params);
    return total;
  }
  for (std::size_t i = 0; i + 1 < path.size(); ++i) {
    const MotionVerdict v = verify_motion(checker, mode, path[i], path[i + 1], params);
    total.states += v.states;
    total.min_clearance_m = std::min(total.min_clearance_m, v.min_clearance_m);
    if (!v.ok) {
      total.ok = false;
      total.t = static_cast<double>(i) + v.t;
      total.collision = v.collision;
      return total;
    }
  }
  total.t = path.empty() ? 0 : static_cast<double>(path.size() - 1);
  return total;
}

}  // namespace wsm::plan
