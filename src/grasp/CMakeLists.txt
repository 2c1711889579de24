# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(grasp
  SOURCES primitives.cpp wrench_space.cpp parallel_jaw.cpp surface_samples.cpp
  PUBLIC_DEPS wsm::core
  PRIVATE_DEPS Qhull::qhull_r)
