# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(recognize
  SOURCES build_object_entry.cpp cad_matcher.cpp cad_recognizer.cpp descriptor_index.cpp edge_templates.cpp model_samples.cpp
          object_database.cpp pose_refinement.cpp view_templates.cpp
          recognizer.cpp planned_grasps.cpp
  PUBLIC_DEPS wsm::features wsm::segment wsm::grasp
  PRIVATE_DEPS wsm::render wsm::io nanoflann::nanoflann nlohmann_json::nlohmann_json)
