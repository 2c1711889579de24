# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(recognize
  SOURCES build_object_entry.cpp descriptor_index.cpp model_samples.cpp object_database.cpp
          recognizer.cpp
  PUBLIC_DEPS wsm::features
  PRIVATE_DEPS wsm::render wsm::io nanoflann::nanoflann nlohmann_json::nlohmann_json)
