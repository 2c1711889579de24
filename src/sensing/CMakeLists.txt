# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(sensing
  SOURCES stereo.cpp
  PUBLIC_DEPS wsm::core
  PRIVATE_DEPS opencv_core opencv_calib3d)
