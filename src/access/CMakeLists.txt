# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(access
  SOURCES gripper.cpp environment.cpp access_views.cpp sampled_grasps.cpp planned_grasps.cpp accessibility.cpp
  PUBLIC_DEPS wsm::scene wsm::recognize wsm::grasp wsm::render wsm::octree)
