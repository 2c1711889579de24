// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/robot/kinematics.h"

#include <kdl/chain.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/frames.hpp>
#include <kdl/jntarray.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::robot {

namespace {

constexpr const char* kSolve = "wsm::robot::Kinematics::solve";

KDL::Frame to_kdl(const core::Pose& T) {
  const Eigen::Matrix3d& R = T.linear();
  return KDL::Frame(KDL::Rotation(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0),
                                  R(2, 1), R(2, 2)),
                    KDL::Vector(T.translation().x(), T.translation().y(), T.translation().z()));
}

// The chain base → TCP: a fixed segment to the first joint, then one segment per joint whose
// tip is the next joint (the last one's tip is the TCP). Each joint turns about its axis
// through the segment's origin, as RobotLink's M(q).
KDL::Chain make_chain(const RobotModel& model) {
  const std::vector<RobotLink>& links = model.links();
  std::vector<int> path;
  for (int l = model.tip_link(); l >= 0; l = links[l].parent) path.push_back(l);
  std::reverse(path.begin(), path.end());
  KDL::Chain chain;
  core::Pose accumulated = core::Pose::Identity();
  std::optional<KDL::Joint> pending(KDL::Joint(KDL::Joint::Fixed));
  for (std::size_t k = 1; k < path.size(); ++k) {
    const RobotLink& link = links[path[k]];
    accumulated = accumulated * link.T_parent_link_fixed;
    if (link.joint < 0) continue;
    chain.addSegment(KDL::Segment(*pending, to_kdl(accumulated)));
    const KDL::Vector axis(link.axis.x(), link.axis.y(), link.axis.z());
    pending = KDL::Joint(
        link.name, KDL::Vector::Zero(), axis,
        link.joint_type == JointType::prismatic ? KDL::Joint::TransAxis : KDL::Joint::RotAxis);
    accumulated = core::Pose::Identity();
  }
  chain.addSegment(KDL::Segment(*pending, to_kdl(accumulated * model.T_tip_tcp())));
  return chain;
}

}  // namespace

std::string_view to_string(IkStatus status) {
  switch (status) {
    case IkStatus::ok:
      return "ok";
    case IkStatus::unreachable:
      return "unreachable";
    case IkStatus::invalid:
      return "invalid";
  }
  return "unknown";
}

struct Kinematics::Impl {
  explicit Impl(const RobotModel& m)
      : model(m), chain(make_chain(m)), q_in(m.dof()), q_out(m.dof()) {}

  KDL::ChainIkSolverPos_LMA& solver(int max_iterations, double eps) {
    if (!lma || max_iterations != lma_iterations || eps != lma_eps) {
      Eigen::Matrix<double, 6, 1> weights;
      weights << 1, 1, 1, 0.1, 0.1, 0.1;  // 1 rad of rotation weighs as 0.1 m
      lma = std::make_unique<KDL::ChainIkSolverPos_LMA>(chain, weights, eps, max_iterations);
      lma_iterations = max_iterations;
      lma_eps = eps;
    }
    return *lma;
  }

  // Brings revolute joints into their limits by whole turns where possible.
  void wrap(Eigen::VectorXd& q) const {
    constexpr double kTurn = 2 * std::numbers::pi;
    for (Eigen::Index i = 0; i < q.size(); ++i) {
      if (model.joint_types()[i] == JointType::prismatic) continue;
      const double lo = model.lower()[i], hi = model.upper()[i];
      if (q[i] < lo) q[i] += kTurn * std::ceil((lo - q[i]) / kTurn);
      if (q[i] > hi) q[i] -= kTurn * std::ceil((q[i] - hi) / kTurn);
    }
  }

  RobotModel model;
  KDL::Chain chain;  // the solver keeps a reference: it lives here, at a stable address
  std::unique_ptr<KDL::ChainIkSolverPos_LMA> lma;
  int lma_iterations = 0;
  double lma_eps = 0;
  KDL::JntArray q_in, q_out;
};

Kinematics::Kinematics(const RobotModel& model) : impl_(std::make_unique<Impl>(model)) {}
Kinematics::~Kinematics() = default;
Kinematics::Kinematics(Kinematics&&) noexcept = default;
Kinematics& Kinematics::operator=(Kinematics&&) noexcept = default;

const RobotModel& Kinematics::model() const { return impl_->model; }

core::Pose Kinematics::tcp_pose(const Eigen::VectorXd& q) const { return impl_->model.tcp_pose(q); }

IkResult Kinematics::solve(const core::Pose& T_base_tcp, const Eigen::VectorXd& q_seed,
                           const IkParams& p) {
  const RobotModel& model = impl_->model;
  const int n = model.dof();
  if (!core::is_rigid(T_base_tcp, 1e-6)) {
    throw std::invalid_argument(
        core::format_message(kSolve, "T_base_tcp is not a finite rigid transform"));
  }
  if (q_seed.size() != n || !q_seed.allFinite()) {
    throw std::invalid_argument(core::format_message(kSolve, "q_seed must have ", n,
                                                     " finite entries (has ", q_seed.size(), ")"));
  }
  if (p.restarts < 0 || p.max_iterations < 1 || p.max_solutions < 1) {
    throw std::invalid_argument(
        core::format_message(kSolve, "restarts=", p.restarts, " max_iterations=", p.max_iterations,
                             " max_solutions=", p.max_solutions, " (need >= 0, >= 1, >= 1)"));
  }
  if (!(std::isfinite(p.position_tolerance_m) && p.position_tolerance_m > 0 &&
        std::isfinite(p.rotation_tolerance_rad) && p.rotation_tolerance_rad > 0)) {
    throw std::invalid_argument(core::format_message(
        kSolve, "position_tolerance_m=", p.position_tolerance_m,
        " rotation_tolerance_rad=", p.rotation_tolerance_rad, " must be finite and > 0"));
  }
  // Converge well inside the tolerances (the weighted error: 0.1 m per rad).
  const double eps = 0.01 * std::min(p.position_tolerance_m, 0.1 * p.rotation_tolerance_rad);
  KDL::ChainIkSolverPos_LMA& lma = impl_->solver(p.max_iterations, eps);
  const KDL::Frame goal = to_kdl(T_base_tcp);
  std::mt19937_64 rng(p.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);

  IkResult out;
  out.q = q_seed.cwiseMax(model.lower()).cwiseMin(model.upper());
  double best_error = std::numeric_limits<double>::infinity(), best_distance = best_error;
  bool reached_outside = false;
  Eigen::VectorXd start = out.q, q(n);
  for (int attempt = 0; attempt <= p.restarts; ++attempt) {
    if (attempt > 0) {
      for (int i = 0; i < n; ++i)
        start[i] = model.lower()[i] + unit(rng) * (model.upper()[i] - model.lower()[i]);
    }
    impl_->q_in.data = start;
    lma.CartToJnt(impl_->q_in, goal, impl_->q_out);
    ++out.attempts;
    q = impl_->q_out.data;
    if (!q.allFinite()) continue;
    impl_->wrap(q);
    const bool inside = model.within_limits(q, 1e-9);
    if (inside) q = q.cwiseMax(model.lower()).cwiseMin(model.upper());
    const core::Pose T = model.tcp_pose(q);
    const double dp = core::translation_error_m(T, T_base_tcp),
                 dr = core::rotation_error_rad(T, T_base_tcp);
    const bool close = dp <= p.position_tolerance_m && dr <= p.rotation_tolerance_rad;
    if (close && inside) {
      const double distance = (q - q_seed).norm();
      if (out.solutions == 0 || distance < best_distance) {
        out.status = IkStatus::ok;
        out.q = q;
        out.position_error_m = dp;
        out.rotation_error_rad = dr;
        best_distance = distance;
      }
      ++out.solutions;
      if (attempt == 0 || out.solutions >= p.max_solutions) break;
      continue;
    }
    if (out.solutions > 0) continue;
    // Keep the most telling failure: a pose reached out of limits, else the closest approach.
    const double error = dp + 0.1 * dr;
    if ((close && !reached_outside) || (close == reached_outside && error < best_error)) {
      reached_outside = reached_outside || close;
      best_error = error;
      out.status = close ? IkStatus::invalid : IkStatus::unreachable;
      out.q = q;
      out.position_error_m = dp;
      out.rotation_error_rad = dr;
    }
  }
  return out;
}

}  // namespace wsm::robot
