# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(grasp
  SOURCES primitives.cpp
  PUBLIC_DEPS wsm::core)
