# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(core
  SOURCES cloud.cpp convex_hull_2d.cpp depth_to_cloud.cpp mesh.cpp mesh_primitives.cpp organized_normals.cpp parallel.cpp pinhole_camera.cpp plane.cpp pose.cpp pose_fit.cpp
          memory_policy.cpp stage_timer.cpp status.cpp
  PUBLIC_DEPS Eigen3::Eigen Threads::Threads)
