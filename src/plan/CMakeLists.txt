# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(plan
  SOURCES collision_world.cpp fcl_mesh.cpp arm_checker.cpp motion_check.cpp joint_planner.cpp pick_plan.cpp pick_task.cpp
  PUBLIC_DEPS wsm::access wsm::scene wsm::robot fcl
  PRIVATE_DEPS ${OMPL_LIBRARIES})
target_include_directories(wsm_plan SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
