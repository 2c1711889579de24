# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(robot
  SOURCES urdf_load.cpp model_build.cpp robot_model.cpp builtin_arm.cpp kinematics.cpp
          fcl_geometry.cpp self_collision.cpp grasp_hand.cpp
  PUBLIC_DEPS wsm::core wsm::grasp fcl
  PRIVATE_DEPS wsm::io urdfdom::urdfdom_model ${orocos_kdl_LIBRARIES})
target_include_directories(wsm_robot SYSTEM PRIVATE ${orocos_kdl_INCLUDE_DIRS})
