# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(scene
  SOURCES cluster_objects.cpp object_fusion.cpp obstacle_geometry.cpp pipeline.cpp self_filter.cpp voxel_points.cpp
          workspace_file.cpp
  PUBLIC_DEPS wsm::grasp wsm::render wsm::recognize wsm::octree wsm::registration wsm::segment wsm::features
  PRIVATE_DEPS wsm::sensing wsm::io nlohmann_json::nlohmann_json)
