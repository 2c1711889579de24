# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(io
  SOURCES file_access.cpp pcd_header.cpp pcd_read.cpp pcd_write.cpp ply_read.cpp ply_write.cpp
  PUBLIC_DEPS wsm::core
  PRIVATE_DEPS liblzf::liblzf)
