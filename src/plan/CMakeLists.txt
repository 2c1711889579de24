# SPDX-License-Identifier: BSD-3-Clause
# KDL before OMPL: both shared libraries export Eigen's JacobiSVD<MatrixXd> members (weak
# symbols, built with different flags), and the first one loaded serves both; KDL's IK must
# get its own (with OMPL's first, a Debug build's KDL asserts inside its LMA solver).
wsm_add_module(plan
  SOURCES collision_world.cpp fcl_mesh.cpp arm_checker.cpp motion_check.cpp joint_planner.cpp pick_plan.cpp
          pick_task.cpp
  PUBLIC_DEPS wsm::access wsm::scene wsm::robot fcl
  PRIVATE_DEPS ${orocos_kdl_LIBRARIES} ${OMPL_LIBRARIES})
target_include_directories(wsm_plan SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
