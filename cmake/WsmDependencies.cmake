# SPDX-License-Identifier: BSD-3-Clause
# Finds wsm's Debian-packaged dependencies. A missing one stops configure with the apt package
# that provides it (scripts/install-deps installs all of them). Nothing is ever downloaded.

macro(wsm_require found_var package)
  if(NOT ${found_var})
    message(FATAL_ERROR
      "wsm: ${ARGN} not found. Install it with:  sudo apt-get install ${package}"
      "  (or run scripts/install-deps, which installs every package wsm needs)")
  endif()
endmacro()

macro(wsm_find_dependencies)
  find_package(Threads REQUIRED)
  find_package(Eigen3 3.3 QUIET NO_MODULE)
  wsm_require(Eigen3_FOUND libeigen3-dev "Eigen 3")

  # Debian's liblzf-dev ships a CMake config with the imported target liblzf::liblzf.
  find_package(liblzf QUIET)
  wsm_require(liblzf_FOUND liblzf-dev "liblzf")

  find_package(assimp QUIET)
  wsm_require(assimp_FOUND libassimp-dev "Assimp")

  # features2d: SIFT; flann: descriptor kd-trees; calib3d: StereoSGBM and calibration (sensing,
  # features, recognize); aruco (contrib, which libopencv-dev depends on): ChArUco boards.
  find_package(OpenCV 4 QUIET COMPONENTS core imgproc imgcodecs features2d flann calib3d aruco)
  wsm_require(OpenCV_FOUND libopencv-dev "OpenCV 4 (core, imgproc, imgcodecs, features2d, flann, calib3d, aruco)")

  find_package(OpenGL QUIET COMPONENTS OpenGL EGL)
  wsm_require(OpenGL_EGL_FOUND "libegl-dev libgl-dev libopengl-dev libegl-mesa0 libgl1-mesa-dri"
              "OpenGL + EGL (GLVND headers and Mesa's EGL driver)")

  # grasp: the 6D convex hull of contact wrenches (reentrant Qhull).
  find_package(Qhull CONFIG QUIET)
  wsm_require(Qhull_FOUND libqhull-dev "Qhull")

  # Header-only kd-tree (planes: normals of unorganized clouds).
  find_package(nanoflann QUIET)
  wsm_require(nanoflann_FOUND libnanoflann-dev "nanoflann")

  find_package(nlohmann_json 3 QUIET)
  wsm_require(nlohmann_json_FOUND nlohmann-json3-dev "nlohmann-json")

  # robot: URDF parsing, kinematic chains, collision geometry; plan: sampling-based planners.
  find_package(urdfdom QUIET)
  wsm_require(urdfdom_FOUND liburdfdom-dev "urdfdom")
  # orocos-kdl has no imported target: ${orocos_kdl_LIBRARIES}, ${orocos_kdl_INCLUDE_DIRS}.
  find_package(orocos_kdl QUIET)
  wsm_require(orocos_kdl_FOUND liborocos-kdl-dev "orocos-kdl")
  find_package(fcl 0.7 QUIET)
  wsm_require(fcl_FOUND "libfcl-dev libccd-dev" "FCL 0.7")
  # OMPL has no imported target either (${OMPL_INCLUDE_DIRS}, ${OMPL_LIBRARIES}).
  find_package(ompl QUIET)
  wsm_require(OMPL_FOUND libompl-dev "OMPL")

  if(WSM_BUILD_CLI)
    find_package(CLI11 QUIET)
    wsm_require(CLI11_FOUND libcli11-dev "CLI11")
    find_package(spdlog QUIET)
    wsm_require(spdlog_FOUND libspdlog-dev "spdlog")
  endif()
  if(WSM_BUILD_TESTS)
    find_package(GTest QUIET)
    wsm_require(GTest_FOUND "libgtest-dev libgmock-dev" "GoogleTest")
  endif()
  if(WSM_BUILD_BENCHMARKS)
    find_package(benchmark QUIET)
    wsm_require(benchmark_FOUND libbenchmark-dev "Google Benchmark")
  endif()
endmacro()
