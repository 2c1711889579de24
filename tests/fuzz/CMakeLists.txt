# SPDX-License-Identifier: BSD-3-Clause
# libFuzzer targets for the readers of untrusted files. Needs clang (CMAKE_CXX_COMPILER=clang++)
# and libclang-rt-14-dev. Run: fuzz_pcd -max_total_time=60 <corpus-copy> tests/fuzz/corpus/pcd
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "wsm: WSM_FUZZ=ON needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
foreach(target pcd ply intrinsics)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE wsm::io)
  target_compile_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
