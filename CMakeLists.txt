# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.25)
project(wsm VERSION 0.1.0 DESCRIPTION "Real-time workspace modelling and reach planning for robot arms"
        LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  message(STATUS "wsm: no CMAKE_BUILD_TYPE given; figures and speed need -DCMAKE_BUILD_TYPE=Release")
endif()

option(WSM_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(WSM_BUILD_BENCHMARKS "Build the Google Benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(WSM_BUILD_CLI "Build the wsm command-line tool" ${PROJECT_IS_TOP_LEVEL})
option(WSM_WERROR "Treat compiler warnings as errors" OFF)
option(WSM_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(WSM_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
option(WSM_INSTALL "Generate install and export rules" ${PROJECT_IS_TOP_LEVEL})

list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(WsmDependencies)
include(WsmModule)

set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)  # for clang-tidy and clangd

wsm_find_dependencies()

add_subdirectory(src/core)
add_subdirectory(src/io)
add_subdirectory(src/render)
add_subdirectory(src/sim)
add_subdirectory(src/sensing)
add_subdirectory(src/features)
add_subdirectory(src/planes)
add_subdirectory(src/segment)
add_subdirectory(src/recognize)

if(WSM_BUILD_CLI)
  add_subdirectory(apps/wsm)
endif()
if(WSM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(WSM_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(WSM_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(WSM_INSTALL)
  include(WsmInstall)
endif()
