# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(planes
  SOURCES extract_planes.cpp normals.cpp
  PUBLIC_DEPS wsm::core)
