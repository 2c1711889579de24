# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(sensing
  SOURCES stereo.cpp calibration_cv.cpp calibration_pattern.cpp camera_calibration.cpp stereo_calibration.cpp
          depth_color_calibration.cpp hand_eye.cpp transform_file.cpp depth_registration.cpp depth_filter.cpp
          plane_depth_correction.cpp
  PUBLIC_DEPS wsm::core wsm::io
  PRIVATE_DEPS opencv_core opencv_imgproc opencv_calib3d opencv_aruco)
