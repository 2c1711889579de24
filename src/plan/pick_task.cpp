// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/plan/pick_task.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::plan {

namespace {

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Eigen::Vector3d object_centre(const scene::ModelObject& o) {
  const core::Bounds3 b = o.mesh.bounds();
  return o.T_world_object * (b.valid ? Eigen::Vector3d(0.5 * (b.min + b.max)) : Eigen::Vector3d::Zero());
}

}  // namespace

PickTaskResult run_pick_task(render::Renderer& renderer, const scene::WorkspaceModel& model, std::size_t target,
                             const robot::RobotModel& robot, const core::Pose& T_world_base, const Eigen::VectorXd& start,
                             const PickTaskParams& params) {
  PickTaskResult out;
  access::AccessParams ap = params.access;
  const robot::GripperInfo& hand = robot.gripper();
  if (!ap.gripper_mesh && hand.present) {
    // The analysis renders the robot's own hand, so the lines it finds free are free for it.
    ap.gripper_mesh = robot.gripper_mesh_tcp();
    ap.gripper.max_opening_m = hand.max_opening_m;
    ap.gripper.finger_length_m = std::max(hand.finger_length_m, 1e-3);
  }
  ap.robot_base = T_world_base.translation();
  ap.plane_thickness_m = params.plane_thickness_m;
  ap.database_grasps = !params.pick.use_access;
  const auto ta = std::chrono::steady_clock::now();
  out.access = access::analyze_access(renderer, model, target, ap);
  out.access_ms = ms_since(ta);

  WorldParams wp;
  wp.unknown_is_obstacle = ap.unknown_is_obstacle;
  wp.plane_thickness_m = params.plane_thickness_m;
  wp.target_margin_m = ap.target_margin_m;
  wp.target_unknown_margin_m = ap.target_unknown_margin_m;
  const auto tw = std::chrono::steady_clock::now();
  const CollisionWorld world(model, static_cast<int>(target), out.access.locality, wp);
  const ArmChecker checker(robot, world, T_world_base, params.arm);
  out.world = world.size();
  out.world_ms = ms_since(tw);
  out.plan = plan_pick(checker, model, target, out.access.grasps, start, params.pick);
  if (out.plan.status == PickStatus::no_grasp && !out.access.status.detail.empty()) {
    out.plan.detail += ": the accessibility analysis found none: " + out.access.status.detail;
  }
  return out;
}

core::Pose base_beside_table(const scene::WorkspaceModel& model, std::size_t target, double setback_m,
                             double reach_distance_m) {
  if (target >= model.objects.size()) {
    throw std::invalid_argument(core::format_message("wsm::plan::base_beside_table", "target=", target,
                                                     " is not an object of the model"));
  }
  const Eigen::Vector3d c = object_centre(model.objects[target]);
  // The support: the plane named "table", else the bounded horizontal plane nearest below the
  // target's centre (a model's planes are named plane_0, ...; the floor is farther below).
  const scene::ModelPlane* table = nullptr;
  double best_height = std::numeric_limits<double>::infinity();
  for (const scene::ModelPlane& p : model.planes) {
    if (!p.plane.has_bounds || p.plane.bounds.hull.size() < 3 || p.plane.normal.z() < 0.9) continue;
    if (p.name == "table") {
      table = &p;
      break;
    }
    const double h = p.plane.signed_distance(c);
    if (h > -0.05 && h < best_height) {
      best_height = h;
      table = &p;
    }
  }
  Eigen::Vector3d base;
  if (table) {
    // The nearest point of the hull's outline to the target, then outward.
    const std::vector<Eigen::Vector3d>& hull = table->plane.bounds.hull;
    const Eigen::Vector3d cp = table->plane.project(c);
    double best = std::numeric_limits<double>::infinity();
    Eigen::Vector3d edge = hull[0];
    for (std::size_t i = 0; i < hull.size(); ++i) {
      const Eigen::Vector3d a = hull[i], b = hull[(i + 1) % hull.size()];
      const double t = std::clamp((cp - a).dot(b - a) / std::max((b - a).squaredNorm(), 1e-12), 0.0, 1.0);
      const Eigen::Vector3d p = a + t * (b - a);
      if ((p - cp).norm() < best) {
        best = (p - cp).norm();
        edge = p;
      }
    }
    Eigen::Vector3d out = edge - cp;
    out.z() = 0;
    out = out.norm() > 1e-6 ? out.normalized() : Eigen::Vector3d(0, -1, 0);
    // Outside the edge, and far enough from the target for the arm to reach down to it
    // comfortably: a base right next to the target would have to fold the arm onto itself.
    base = cp + out * std::max((edge - cp).norm() + setback_m, reach_distance_m);
  } else {
    const core::Bounds3 b = model.objects[target].mesh.bounds();
    base = c + Eigen::Vector3d(0, -reach_distance_m, 0);
    base.z() = (model.objects[target].T_world_object * b.min).z();
  }
  core::Pose T = core::Pose::Identity();
  T.translation() = base;
  T.linear() = Eigen::AngleAxisd(std::atan2(c.y() - base.y(), c.x() - base.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

}  // namespace wsm::plan
