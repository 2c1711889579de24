# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(sim
  SOURCES calibration_dataset.cpp calibration_target.cpp charuco_target.cpp objects.cpp scene.cpp scene_writer.cpp sensors.cpp textures.cpp
  PUBLIC_DEPS wsm::render wsm::io
  PRIVATE_DEPS nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs opencv_aruco)
