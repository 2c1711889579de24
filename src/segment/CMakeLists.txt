# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(segment
  SOURCES euclidean_clusters.cpp search_space.cpp table_region.cpp table_scene.cpp
          view_search_space.cpp
  PUBLIC_DEPS wsm::planes)
