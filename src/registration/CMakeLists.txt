# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(registration
  SOURCES feature_matching.cpp icp.cpp hypothesis_checks.cpp model_registrar.cpp plane_refinement.cpp register_views.cpp
          triangle_ransac.cpp
  PUBLIC_DEPS wsm::core wsm::features wsm::planes
  PRIVATE_DEPS nanoflann::nanoflann)
