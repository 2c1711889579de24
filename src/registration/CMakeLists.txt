# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(registration
  SOURCES icp.cpp
  PUBLIC_DEPS wsm::core
  PRIVATE_DEPS wsm::planes nanoflann::nanoflann)
