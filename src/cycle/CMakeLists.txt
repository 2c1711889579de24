# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(cycle
  SOURCES config.cpp cycle.cpp outputs.cpp
  PUBLIC_DEPS wsm::plan wsm::scene
  PRIVATE_DEPS wsm::io nlohmann_json::nlohmann_json)
