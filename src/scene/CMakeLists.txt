# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(scene
  SOURCES self_filter.cpp
  PUBLIC_DEPS wsm::render)
