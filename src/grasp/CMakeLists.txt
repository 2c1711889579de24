# SPDX-License-Identifier: BSD-3-Clause
# grasp sits just above core (it needs only geometry), so that recognize (grasp databases), scene
# (bounding volumes of unknown clusters) and access (ranking planned grasps) can all use it.
wsm_add_module(grasp
  SOURCES
    primitives.cpp
    wrench_space.cpp
    approaches.cpp
    parallel_jaw.cpp
    hand.cpp
    box_sweep.cpp
    mesh_grasp.cpp
    mesh_grasp_plan.cpp
    surface_samples.cpp
    primitive_mesh.cpp
    decomposition.cpp
    point_groups.cpp
    cluster_volume.cpp
    footprint.cpp
    volume_split.cpp
  PUBLIC_DEPS wsm::core
  PRIVATE_DEPS Qhull::qhull_r)
