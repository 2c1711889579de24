# SPDX-License-Identifier: BSD-3-Clause
wsm_add_module(planes
  SOURCES extract_planes.cpp knn_normals.cpp plane_bounds.cpp plane_components.cpp
          plane_grid.cpp plane_statistics.cpp polygon.cpp ransac_kernels.cpp update_planes.cpp
  PUBLIC_DEPS wsm::core
  PRIVATE_DEPS nanoflann::nanoflann)
# The RANSAC kernels' `omp simd` reductions (no OpenMP runtime: vectorization hints only).
set_source_files_properties(ransac_kernels.cpp PROPERTIES COMPILE_OPTIONS -fopenmp-simd)
