# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(access
  SOURCES gripper.cpp environment.cpp accessibility.cpp
  PUBLIC_DEPS wsm::scene wsm::render wsm::octree)
