# SPDX-License-Identifier: BSD-3-Clause
get_filename_component(WSM_BENCH_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" ABSOLUTE)

add_executable(bench_io io/bench_io.cpp)
target_link_libraries(bench_io PRIVATE wsm::io benchmark::benchmark)
target_compile_definitions(bench_io PRIVATE WSM_BENCH_DATA_DIR="${WSM_BENCH_DATA_DIR}")
wsm_set_warnings(bench_io)

add_executable(bench_render render/bench_render.cpp)
target_link_libraries(bench_render PRIVATE wsm::render benchmark::benchmark)
wsm_set_warnings(bench_render)

add_executable(bench_planes planes/bench_planes.cpp planes/bench_main.cpp)
target_link_libraries(bench_planes PRIVATE wsm::segment wsm::sim wsm::io benchmark::benchmark)
target_compile_definitions(bench_planes PRIVATE WSM_BENCH_DATA_DIR="${WSM_BENCH_DATA_DIR}")
wsm_set_warnings(bench_planes)

add_executable(bench_stereo sensing/bench_stereo.cpp)
target_link_libraries(bench_stereo PRIVATE wsm::sensing wsm::sim wsm::io benchmark::benchmark)
target_compile_definitions(bench_stereo PRIVATE WSM_BENCH_DATA_DIR="${WSM_BENCH_DATA_DIR}")
wsm_set_warnings(bench_stereo)

add_executable(bench_calibration sensing/bench_calibration.cpp)
target_link_libraries(bench_calibration PRIVATE wsm::sensing wsm::sim benchmark::benchmark)
wsm_set_warnings(bench_calibration)
add_executable(eval_calibration sensing/eval_calibration.cpp)
target_link_libraries(eval_calibration PRIVATE wsm::sensing wsm::sim wsm::io)
wsm_set_warnings(eval_calibration)

add_executable(bench_grasp grasp/bench_grasp.cpp)
target_link_libraries(bench_grasp PRIVATE wsm::grasp wsm::recognize wsm::sim wsm::io benchmark::benchmark)
target_compile_definitions(bench_grasp PRIVATE WSM_BENCH_DATA_DIR="${WSM_BENCH_DATA_DIR}")
wsm_set_warnings(bench_grasp)
# Decomposition of the YCB meshes and bounding volumes of the PCL table scenes' clusters (issue
# 13; not a Google Benchmark: prints the tables).
add_executable(eval_grasp_volumes grasp/eval_grasp_volumes.cpp)
target_link_libraries(eval_grasp_volumes PRIVATE wsm::grasp wsm::segment wsm::io wsm::sim)
target_compile_definitions(eval_grasp_volumes PRIVATE WSM_BENCH_DATA_DIR="${WSM_BENCH_DATA_DIR}")
wsm_set_warnings(eval_grasp_volumes)

add_executable(bench_depth_filter sensing/bench_depth_filter.cpp)
target_link_libraries(bench_depth_filter PRIVATE wsm::sensing wsm::sim benchmark::benchmark)
wsm_set_warnings(bench_depth_filter)

# Side-by-side with PCL, built only when scripts/install-peers has installed it. PCL's config
# pulls in VTK, whose MPI part needs the C language enabled.
# WSM_BENCH_PEERS=OFF skips them (the test suite does: PCL's headers are most of a build's time).
if(WSM_BENCH_PEERS)
  find_file(WSM_PCL_CONFIG PCLConfig.cmake PATH_SUFFIXES cmake/pcl lib/x86_64-linux-gnu/cmake/pcl)
endif()
if(WSM_BENCH_PEERS AND WSM_PCL_CONFIG)
  enable_language(C)
  find_package(PCL 1.13 QUIET COMPONENTS common io sample_consensus segmentation filters search kdtree surface)
endif()
if(PCL_FOUND)
  add_executable(bench_io_vs_pcl io/bench_io.cpp io/bench_pcl_io.cpp)
  target_link_libraries(bench_io_vs_pcl PRIVATE wsm::io benchmark::benchmark ${PCL_LIBRARIES})
  target_include_directories(bench_io_vs_pcl SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(bench_io_vs_pcl PRIVATE WSM_BENCH_DATA_DIR="${WSM_BENCH_DATA_DIR}" ${PCL_DEFINITIONS})
  message(STATUS "wsm: PCL ${PCL_VERSION} found: building bench_io_vs_pcl, and PCL in bench_planes_vs_peers")
else()
  message(STATUS "wsm: PCL not installed (scripts/install-peers): no PCL comparison benchmark")
endif()

# Planes and segmentation side by side with whichever peers are installed, in one binary so
# that every ratio comes from one run.
if(WSM_BENCH_PEERS)
  find_package(Open3D QUIET)
endif()
if(PCL_FOUND OR Open3D_FOUND)
  add_executable(bench_planes_vs_peers planes/bench_planes.cpp planes/bench_main.cpp)
  target_link_libraries(bench_planes_vs_peers PRIVATE wsm::segment wsm::sim wsm::io benchmark::benchmark)
  target_compile_definitions(bench_planes_vs_peers PRIVATE WSM_BENCH_DATA_DIR="${WSM_BENCH_DATA_DIR}")
  if(PCL_FOUND)
    target_sources(bench_planes_vs_peers PRIVATE planes/bench_pcl_planes.cpp)
    target_link_libraries(bench_planes_vs_peers PRIVATE ${PCL_LIBRARIES})
    target_include_directories(bench_planes_vs_peers SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
    target_compile_definitions(bench_planes_vs_peers PRIVATE ${PCL_DEFINITIONS})
  endif()
  if(Open3D_FOUND)
    target_sources(bench_planes_vs_peers PRIVATE planes/bench_open3d_planes.cpp)
    target_link_libraries(bench_planes_vs_peers PRIVATE Open3D::Open3D)
    message(STATUS "wsm: Open3D ${Open3D_VERSION} found: Open3D in bench_planes_vs_peers")
  endif()
else()
  message(STATUS "wsm: neither PCL nor Open3D installed (scripts/install-peers): no plane comparison benchmark")
endif()

# Recognition against the simulator's ground truth (not a Google Benchmark: prints the tables).
add_executable(eval_recognition recognize/eval_recognition.cpp)
target_link_libraries(eval_recognition PRIVATE wsm::recognize wsm::segment wsm::sensing wsm::sim)
target_include_directories(eval_recognition PRIVATE ${PROJECT_SOURCE_DIR}/tests)
wsm_set_warnings(eval_recognition)

# CAD matching of textureless objects side by side with OpenCV's LINE / LINEMOD (rgbd) and
# point pair features (surface_matching), against the simulator's ground truth (prints the
# table). Both modules are in Debian's OpenCV contrib (libopencv-contrib-dev, which
# libopencv-dev pulls in); OpenCV's config imports every installed module's target.
if(TARGET opencv_rgbd AND TARGET opencv_surface_matching)
  add_executable(eval_cad_peers recognize/eval_cad_peers.cpp)
  target_link_libraries(eval_cad_peers PRIVATE wsm::recognize wsm::segment wsm::sim wsm::sensing opencv_core
                                               opencv_imgproc opencv_rgbd opencv_surface_matching)
  target_include_directories(eval_cad_peers PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  wsm_set_warnings(eval_cad_peers)
else()
  message(STATUS "wsm: OpenCV's rgbd or surface_matching missing (apt install libopencv-contrib-dev): no eval_cad_peers")
endif()

# Recognition timings (Google Benchmark): keypoints, recognizer, search space, kd-forest against
# OpenCV's FLANN. The private kd-forest header lives in src/recognize.
add_executable(bench_recognize recognize/bench_recognize.cpp)
target_link_libraries(bench_recognize PRIVATE wsm::recognize wsm::segment wsm::sensing wsm::sim benchmark::benchmark
                                              opencv_flann opencv_core)
target_include_directories(bench_recognize PRIVATE ${PROJECT_SOURCE_DIR}/tests ${PROJECT_SOURCE_DIR}/src)
wsm_set_warnings(bench_recognize)

# CAD matching of textureless objects (seed 003): per object and frame in the clusters' RoIs,
# view generation cached and uncached, against the whole image.
add_executable(bench_cad recognize/bench_cad.cpp)
target_link_libraries(bench_cad PRIVATE wsm::recognize wsm::segment wsm::sensing wsm::sim benchmark::benchmark)
target_include_directories(bench_cad PRIVATE ${PROJECT_SOURCE_DIR}/tests)
wsm_set_warnings(bench_cad)
# ... its detection rate with and without the clusters' RoIs on simulated tables (seed 003 Table I),
add_executable(eval_cad recognize/eval_cad.cpp)
target_link_libraries(eval_cad PRIVATE wsm::recognize wsm::segment wsm::sensing wsm::sim)
target_include_directories(eval_cad PRIVATE ${PROJECT_SOURCE_DIR}/tests)
wsm_set_warnings(eval_cad)
# ... and on LINEMOD-Occluded's real images with ground-truth poses (no depth: the whole image).
add_executable(eval_cad_lmo recognize/eval_cad_lmo.cpp)
target_link_libraries(eval_cad_lmo PRIVATE wsm::recognize wsm::io nlohmann_json::nlohmann_json)
target_compile_definitions(eval_cad_lmo PRIVATE WSM_BENCH_DATA_DIR="${WSM_BENCH_DATA_DIR}")
wsm_set_warnings(eval_cad_lmo)

# The self filter (masking) on a simulated VGA view: whole filter, the bodies' depth span alone.
add_executable(bench_self_filter scene/bench_self_filter.cpp)
target_link_libraries(bench_self_filter PRIVATE wsm::scene wsm::sim benchmark::benchmark)
wsm_set_warnings(bench_self_filter)
# Unknown clusters as bounding volumes (issue 13): cluster_objects on a simulated table's points
# (per cluster and before the volumes) and the pipeline's finish with them off and on.
add_executable(bench_cluster_objects scene/bench_cluster_objects.cpp)
target_link_libraries(bench_cluster_objects PRIVATE wsm::scene wsm::sim benchmark::benchmark)
wsm_set_warnings(bench_cluster_objects)

# Obstacle octree (issue 6) against the simulator's ground truth (not a Google Benchmark: prints
# the tables).
add_executable(eval_octree octree/eval_octree.cpp)
target_link_libraries(eval_octree PRIVATE wsm::octree wsm::sim)
target_include_directories(eval_octree PRIVATE ${PROJECT_SOURCE_DIR}/tests)
wsm_set_warnings(eval_octree)

# Octree timings (Google Benchmark): a VGA frame into the tree, fusion, queries; side by side
# with OctoMap's insertPointCloud and queries in the same binary when liboctomap-dev is
# installed (its config gives OCTOMAP_INCLUDE_DIRS / OCTOMAP_LIBRARIES).
add_executable(bench_octree octree/bench_octree.cpp)
target_link_libraries(bench_octree PRIVATE wsm::octree wsm::sim benchmark::benchmark)
target_include_directories(bench_octree PRIVATE ${PROJECT_SOURCE_DIR}/tests)
wsm_set_warnings(bench_octree)
find_package(octomap QUIET)
if(octomap_FOUND)
  target_include_directories(bench_octree SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(bench_octree PRIVATE ${OCTOMAP_LIBRARIES})
  target_compile_definitions(bench_octree PRIVATE WSM_BENCH_OCTOMAP=1)
  message(STATUS "wsm: OctoMap ${OCTOMAP_VERSION} found: OctoMap in bench_octree")
else()
  message(STATUS "wsm: OctoMap not installed (apt install liboctomap-dev): bench_octree without OctoMap")
endif()

# Multi-view fusion (issue 7) against the simulator's ground truth: 5-view sequences registered
# into one model, the fused target pose's depth error, objects, the table plane (prints tables).
add_executable(eval_fusion registration/eval_fusion.cpp)
target_link_libraries(eval_fusion PRIVATE wsm::registration wsm::scene wsm::recognize wsm::segment wsm::sensing wsm::sim)
target_include_directories(eval_fusion PRIVATE ${PROJECT_SOURCE_DIR}/tests)
wsm_set_warnings(eval_fusion)

# View registration (issue 7) against the ground truth of 7-Scenes and the Stanford bunny, and
# bad inputs (not a Google Benchmark: prints the tables).
add_executable(eval_registration registration/eval_registration.cpp)
target_link_libraries(eval_registration PRIVATE wsm::registration wsm::features wsm::planes wsm::io)
target_include_directories(eval_registration PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(eval_registration PRIVATE WSM_BENCH_DATA_DIR="${WSM_BENCH_DATA_DIR}")
wsm_set_warnings(eval_registration)

# Registration timings (Google Benchmark) on one 7-Scenes pair: keypoints, planes, features,
# ICP; side by side with Open3D's and PCL's ICP in the same binary when they are installed, so
# that every ratio comes from one run. PCL is looked up again with the components ICP needs
# (a superset of the ones above, so PCL_LIBRARIES stays valid for anything after this).
add_executable(bench_registration registration/bench_registration.cpp)
target_link_libraries(bench_registration PRIVATE wsm::registration wsm::features wsm::planes wsm::io
                                                 benchmark::benchmark)
target_include_directories(bench_registration PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_registration PRIVATE WSM_BENCH_DATA_DIR="${WSM_BENCH_DATA_DIR}")
wsm_set_warnings(bench_registration)
if(Open3D_FOUND)
  target_sources(bench_registration PRIVATE registration/bench_open3d_registration.cpp)
  target_link_libraries(bench_registration PRIVATE Open3D::Open3D)
  target_compile_definitions(bench_registration PRIVATE WSM_BENCH_OPEN3D=1)
  message(STATUS "wsm: Open3D ${Open3D_VERSION} found: Open3D's ICP in bench_registration")
endif()
if(PCL_FOUND)
  find_package(PCL 1.13 QUIET COMPONENTS common io sample_consensus segmentation filters search kdtree surface
                                         features registration)
endif()
if(PCL_FOUND)
  target_sources(bench_registration PRIVATE registration/bench_pcl_registration.cpp)
  # GCC 12 reports a false -Warray-bounds inside Eigen's SSE loads as PCL's ICP templates
  # instantiate them (umeyama, the SVD estimation).
  set_source_files_properties(registration/bench_pcl_registration.cpp PROPERTIES COMPILE_OPTIONS -Wno-array-bounds)
  target_link_libraries(bench_registration PRIVATE ${PCL_LIBRARIES})
  target_include_directories(bench_registration SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
  target_compile_definitions(bench_registration PRIVATE ${PCL_DEFINITIONS} WSM_BENCH_PCL=1)
  message(STATUS "wsm: PCL ${PCL_VERSION} found: PCL's ICP in bench_registration")
else()
  message(STATUS "wsm: PCL (with registration, features) not installed: bench_registration without PCL")
endif()

# Accessibility analysis timings (Google Benchmark): one target of a sim scene with planes,
# known objects and an obstacle octree of the clutter at three leaf sizes, against the clutter
# as ground-truth meshes. The octree views come from tests/support/octree_eval.h.
add_executable(bench_access access/bench_access.cpp)
target_link_libraries(bench_access PRIVATE wsm::access wsm::sim benchmark::benchmark)
target_include_directories(bench_access PRIVATE ${PROJECT_SOURCE_DIR}/tests)
wsm_set_warnings(bench_access)

add_executable(bench_plan plan/bench_plan.cpp)
target_link_libraries(bench_plan PRIVATE wsm::plan wsm::sim benchmark::benchmark)
target_include_directories(bench_plan PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(bench_plan PRIVATE WSM_BENCH_DATA_DIR="${WSM_BENCH_DATA_DIR}")
wsm_set_warnings(bench_plan)

# Octree leaves as boxes in an AABB tree (what the planner uses) against FCL's OcTree.
find_package(octomap QUIET)
if(octomap_FOUND)
  add_executable(bench_collision_world plan/bench_collision_world.cpp)
  target_link_libraries(bench_collision_world PRIVATE wsm::plan wsm::sim benchmark::benchmark ${OCTOMAP_LIBRARIES})
  target_include_directories(bench_collision_world PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  wsm_set_warnings(bench_collision_world)
endif()

# The whole cycle (wsm demo's scene): stage times of the pipeline, the analysis and the plan.
add_executable(bench_cycle cycle/bench_cycle.cpp)
target_link_libraries(bench_cycle PRIVATE wsm::cycle wsm::sim benchmark::benchmark)
wsm_set_warnings(bench_cycle)
