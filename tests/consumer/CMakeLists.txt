# SPDX-License-Identifier: BSD-3-Clause
# Builds against an installed wsm through find_package, as a user's project would.
cmake_minimum_required(VERSION 3.25)
project(wsm_consumer LANGUAGES CXX)
find_package(wsm 0.1 REQUIRED)
add_executable(wsm_consumer main.cpp)
target_link_libraries(wsm_consumer PRIVATE wsm::io wsm::sensing wsm::recognize wsm::octree wsm::registration)
