# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(octree
  SOURCES octree.cpp octree_builder.cpp octomap_file.cpp locality.cpp
  PUBLIC_DEPS wsm::core
  PRIVATE_DEPS wsm::io)
