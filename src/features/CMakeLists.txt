# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(features
  SOURCES descriptor_forest.cpp keypoint_pipelines.cpp keypoint_set.cpp lift_with_depth.cpp sift.cpp stereo_match.cpp
          triangle_verification.cpp
  PUBLIC_DEPS wsm::core
  PRIVATE_DEPS opencv_core opencv_features2d)
