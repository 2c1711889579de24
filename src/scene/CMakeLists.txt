# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(scene
  SOURCES object_fusion.cpp self_filter.cpp
  PUBLIC_DEPS wsm::render wsm::recognize wsm::octree)
