// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/scene/object_fusion.h"

#include <Eigen/Geometry>
#include <limits>

namespace wsm::scene {

namespace {

Eigen::Vector4d coefficients(const Eigen::Quaterniond& q) { return {q.w(), q.x(), q.y(), q.z()}; }

void add(FusedObject& o, const core::Pose& T, double w, bool with_rotation) {
  o.sum_translation += w * T.translation();
  o.weight += w;
  o.T_world_object.translation() = o.sum_translation / o.weight;
  if (!with_rotation) return;
  Eigen::Vector4d q = coefficients(Eigen::Quaterniond(T.linear()));
  if (o.sum_quaternion.squaredNorm() > 0 && q.dot(o.sum_quaternion) < 0) q = -q;  // q and −q are one rotation
  o.sum_quaternion += w * q;
  const Eigen::Vector4d m = o.sum_quaternion.normalized();
  o.T_world_object.linear() = Eigen::Quaterniond(m[0], m[1], m[2], m[3]).toRotationMatrix();
}

}  // namespace

void merge_detections(std::vector<FusedObject>& objects, std::span<const recognize::Detection> detections,
                      const core::Pose& T_world_camera, const ObjectFusionParams& params) {
  const std::size_t existing = objects.size();  // a view's own detections never merge with each other
  for (const recognize::Detection& d : detections) {
    const core::Pose T = T_world_camera * d.T_scene_object;
    const double w = std::max(1, d.matches);
    FusedObject* best = nullptr;
    double best_distance = params.merge_distance_m;
    for (std::size_t i = 0; i < existing; ++i) {
      FusedObject& o = objects[i];
      if (o.model != d.model) continue;
      const double dist = (o.T_world_object.translation() - T.translation()).norm();
      if (dist <= best_distance) {
        best_distance = dist;
        best = &o;
      }
    }
    if (best == nullptr) {
      FusedObject o;
      o.model = d.model;
      o.model_index = d.model_index;
      o.T_world_object = T;
      o.views = 1;
      o.best_score = d.score;
      add(o, T, w, true);
      objects.push_back(std::move(o));
      continue;
    }
    const double angle = Eigen::AngleAxisd(best->T_world_object.linear().transpose() * T.linear()).angle();
    add(*best, T, w, angle <= params.merge_angle_rad);
    ++best->views;
    best->best_score = std::max(best->best_score, d.score);
  }
}

}  // namespace wsm::scene
