# SPDX-License-Identifier: BSD-3-Clause
# One library target per module: wsm_<name>, alias wsm::<name>, hidden visibility with a generated
# export header <wsm/<name>/export.h>, per-target warnings, and the sanitizer switch.
include(GenerateExportHeader)

function(wsm_set_warnings target)
  if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
                                             -Wno-sign-conversion)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
      # GCC 12 reports false positives inside the standard library at -O2/-O3: -Wrestrict in
      # std::string (GCC bug 105329) and -Wstringop-overflow in std::vector growth (106199).
      target_compile_options(${target} PRIVATE -Wno-restrict -Wno-stringop-overflow)
    endif()
    if(WSM_WERROR)
      target_compile_options(${target} PRIVATE -Werror)
    endif()
  endif()
endfunction()

function(wsm_set_sanitizers target)
  if(WSM_FUZZ)
    # Coverage instrumentation for libFuzzer plus ASan/UBSan in the library code itself, so
    # the fuzzers see (and check) the readers, not only their own entry points.
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                                             -fno-omit-frame-pointer)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  elseif(WSM_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=all)
    target_link_options(${target} PUBLIC -fsanitize=address,undefined)
  endif()
endfunction()

# wsm_add_module(<name> SOURCES <files...> PUBLIC_DEPS <targets...> PRIVATE_DEPS <targets...>)
function(wsm_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  set(target wsm_${name})
  add_library(${target} ${ARG_SOURCES})
  add_library(wsm::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME wsm_${name})
  target_compile_features(${target} PUBLIC cxx_std_20)
  string(TOUPPER ${name} upper)
  generate_export_header(${target}
    BASE_NAME WSM_${upper}
    EXPORT_FILE_NAME ${PROJECT_BINARY_DIR}/include/wsm/${name}/export.h)
  if(NOT BUILD_SHARED_LIBS)
    target_compile_definitions(${target} PUBLIC WSM_${upper}_STATIC_DEFINE)
  endif()
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
    $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
    $<INSTALL_INTERFACE:include>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_link_libraries(${target} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  wsm_set_warnings(${target})
  wsm_set_sanitizers(${target})
  set_property(GLOBAL APPEND PROPERTY WSM_MODULE_TARGETS ${target})
endfunction()
