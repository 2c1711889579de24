// SPDX-License-Identifier: BSD-3-Clause
#include "wsm/robot/self_collision.h"

#include <stdexcept>

#include "wsm/core/format.h"

namespace wsm::robot {

SelfCollisionChecker::SelfCollisionChecker(const RobotModel& model)
    : geometry_(make_link_geometries(model.links())), pairs_(model.self_collision_pairs()) {
  for (const RobotLink& l : model.links()) names_.push_back(l.name);
}

int SelfCollisionChecker::first_pair(const std::vector<core::Pose>& poses,
                                     const char* where) const {
  if (poses.size() != geometry_.size()) {
    throw std::invalid_argument(core::format_message(where, "link_poses has ", poses.size(),
                                                     " poses, the model has ", geometry_.size(),
                                                     " links"));
  }
  for (std::size_t k = 0; k < pairs_.size(); ++k) {
    const auto [i, j] = pairs_[k];
    if (links_collide(geometry_[i], poses[i], geometry_[j], poses[j])) return static_cast<int>(k);
  }
  return -1;
}

bool SelfCollisionChecker::collides(const std::vector<core::Pose>& link_poses) const {
  return first_pair(link_poses, "wsm::robot::SelfCollisionChecker::collides") >= 0;
}

SelfCollision SelfCollisionChecker::first_collision(
    const std::vector<core::Pose>& link_poses) const {
  SelfCollision out;
  const int k = first_pair(link_poses, "wsm::robot::SelfCollisionChecker::first_collision");
  if (k < 0) return out;
  out.collides = true;
  out.link_a = pairs_[k].first;
  out.link_b = pairs_[k].second;
  out.name_a = names_[out.link_a];
  out.name_b = names_[out.link_b];
  return out;
}

}  // namespace wsm::robot
