// SPDX-License-Identifier: BSD-3-Clause
#pragma once
// An independent check of a pick plan against a simulated scene's ground truth (issue 9:
// "every returned path re-checked by an independent dense check against the ground-truth
// meshes"). It shares nothing with the planner's checks but the robot model: its own FCL
// objects from the true meshes (room, table, every object), and its own sampling — each
// segment subdivided until no corner of any link shape's bounding box moves more than
// `step_m` between two checked states.
#include <fcl/fcl.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "wsm/plan/pick_plan.h"
#include "wsm/robot/fcl_geometry.h"
#include "wsm/robot/robot_model.h"
#include "wsm/sim/scene.h"

namespace wsm::test {

struct PlanCheck {
  int states = 0;      ///< states checked
  int collisions = 0;  ///< states in collision
  std::string first;   ///< the first collision
};

namespace plan_eval_detail {

inline std::shared_ptr<fcl::CollisionGeometryd> bvh(const core::Mesh& mesh) {
  auto m = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  m->beginModel();
  for (const auto& t : mesh.triangles) {
    m->addTriangle(mesh.vertices[t[0]].cast<double>(), mesh.vertices[t[1]].cast<double>(), mesh.vertices[t[2]].cast<double>());
  }
  m->endModel();
  return m;
}

inline bool collide(fcl::CollisionObjectd& a, fcl::CollisionObjectd& b) {
  fcl::CollisionRequestd request;
  fcl::CollisionResultd result;
  fcl::collide(&a, &b, request, result);
  return result.isCollision();
}

}  // namespace plan_eval_detail

/// Checks every segment of `plan` (robot at `T_world_base` in `scene`): the arm's moving links
/// against the room, the table and every object (the target left out on the final straight
/// approach "access-grasp" and held in the hand on the segments marked holding), the held
/// target against everything but itself (and but the table on the straight lines, where it
/// leaves its support).
inline PlanCheck check_plan_against_truth(const sim::Scene& scene, const robot::RobotModel& robot,
                                          const core::Pose& T_world_base, const plan::PickPlan& plan,
                                          double step_m = 0.002) {
  using namespace plan_eval_detail;
  PlanCheck out;
  struct Thing {
    std::unique_ptr<fcl::CollisionObjectd> object;
    std::string name;
    bool table = false;
    int object_index = -1;
  };
  std::vector<Thing> world;
  auto add = [&](const core::Mesh& mesh, const core::Pose& T, std::string name, bool table, int index) {
    auto o = std::make_unique<fcl::CollisionObjectd>(bvh(mesh), T.linear(), T.translation());
    o->computeAABB();
    world.push_back({std::move(o), std::move(name), table, index});
  };
  add(scene.table, core::Pose::Identity(), "table", true, -1);
  add(scene.wall, core::Pose::Identity(), "wall", false, -1);
  add(scene.floor, core::Pose::Identity(), "floor", true, -1);
  int target = -1;
  for (std::size_t i = 0; i < scene.objects.size(); ++i) {
    add(scene.models[i].mesh, scene.objects[i].T_world_object, scene.objects[i].model, false, static_cast<int>(i));
    if (scene.objects[i].target) target = static_cast<int>(i);
  }
  // The arm's moving links: those with a movable joint between them and the base.
  const std::vector<robot::RobotLink>& links = robot.links();
  std::vector<bool> moving(links.size(), false);
  for (std::size_t i = 0; i < links.size(); ++i) {
    moving[i] = links[i].joint >= 0 || (links[i].parent >= 0 && moving[static_cast<std::size_t>(links[i].parent)]);
  }
  struct Shape {
    int link;
    core::Pose T_link_shape;
    std::unique_ptr<fcl::CollisionObjectd> object;
    std::vector<Eigen::Vector3d> corners;  // link frame
  };
  std::vector<Shape> shapes;
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (!moving[i]) continue;
    for (const robot::CollisionShape& s : links[i].shapes) {
      Shape sh{static_cast<int>(i), s.T_link_shape, std::make_unique<fcl::CollisionObjectd>(robot::make_fcl_geometry(s)), {}};
      sh.object->computeAABB();
      const fcl::AABBd box = sh.object->collisionGeometry()->aabb_local;
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d p((k & 1) ? box.max_.x() : box.min_.x(), (k & 2) ? box.max_.y() : box.min_.y(),
                                (k & 4) ? box.max_.z() : box.min_.z());
        sh.corners.push_back(s.T_link_shape * p);
      }
      shapes.push_back(std::move(sh));
    }
  }
  std::vector<core::Pose> poses;
  auto corners_at = [&](const Eigen::VectorXd& q) {
    robot.link_poses(q, poses);
    std::vector<Eigen::Vector3d> c;
    for (const Shape& s : shapes) {
      for (const Eigen::Vector3d& p : s.corners) c.push_back(T_world_base * poses[static_cast<std::size_t>(s.link)] * p);
    }
    return c;
  };
  std::unique_ptr<fcl::CollisionObjectd> held;
  core::Pose T_tcp_held = core::Pose::Identity();
  for (const plan::PlanSegment& seg : plan.segments) {
    if (seg.holding && !held && target >= 0) {
      const auto t = static_cast<std::size_t>(target);
      held = std::make_unique<fcl::CollisionObjectd>(bvh(scene.models[t].mesh));
      T_tcp_held = (T_world_base * robot.tcp_pose(seg.waypoints.front())).inverse() * scene.objects[t].T_world_object;
    }
    const bool approach = seg.name == "access-grasp";
    const bool leaving_support = seg.kind == plan::PlanSegment::Kind::linear && seg.holding;
    auto check = [&](const Eigen::VectorXd& q) {
      ++out.states;
      robot.link_poses(q, poses);
      auto hit = [&](const std::string& what) {
        if (out.collisions++ == 0) out.first = seg.name + ": " + what;
      };
      for (Shape& s : shapes) {
        const core::Pose T = T_world_base * poses[static_cast<std::size_t>(s.link)] * s.T_link_shape;
        s.object->setTransform(T.linear(), T.translation());
        s.object->computeAABB();
        for (Thing& w : world) {
          if (w.object_index == target && (approach || seg.holding)) continue;
          if (collide(*s.object, *w.object)) return hit("link " + links[static_cast<std::size_t>(s.link)].name + " touches " + w.name);
        }
      }
      if (seg.holding && held) {
        const core::Pose T = T_world_base * robot.tcp_pose(q) * T_tcp_held;
        held->setTransform(T.linear(), T.translation());
        held->computeAABB();
        for (Thing& w : world) {
          if (w.object_index == target || (leaving_support && w.table)) continue;
          if (collide(*held, *w.object)) return hit("the held target touches " + w.name);
        }
      }
    };
    for (std::size_t i = 0; i + 1 < seg.waypoints.size(); ++i) {
      const Eigen::VectorXd& a = seg.waypoints[i];
      const Eigen::VectorXd& b = seg.waypoints[i + 1];
      // Subdivide until no corner moves more than step_m between consecutive states.
      int n = 1;
      for (int tries = 0; tries < 20; ++tries) {
        double worst = 0;
        std::vector<Eigen::Vector3d> prev = corners_at(a);
        for (int k = 1; k <= n; ++k) {
          const std::vector<Eigen::Vector3d> cur = corners_at(a + (static_cast<double>(k) / n) * (b - a));
          for (std::size_t j = 0; j < cur.size(); ++j) worst = std::max(worst, (cur[j] - prev[j]).norm());
          prev = cur;
        }
        if (worst <= step_m) break;
        n = static_cast<int>(std::ceil(n * std::max(2.0, 1.2 * worst / step_m)));
      }
      for (int k = 0; k <= n; ++k) check(a + (static_cast<double>(k) / n) * (b - a));
    }
    if (seg.waypoints.size() == 1) check(seg.waypoints.front());
  }
  return out;
}

}  // namespace wsm::test
