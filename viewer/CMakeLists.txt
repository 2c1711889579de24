# SPDX-License-Identifier: BSD-3-Clause
# The browser viewer of a workspace export. Assembles the assets folder that `wsm demo --out DIR`
# and `wsm model ... --out DIR` copy into DIR (every file, relative paths kept):
#   report.html
#   viewer/wsm-viewer.js, viewer/wsm-scene.js, viewer/wsm-viewer.css
#   viewer/three/three.module.js (+ three.core.js, LICENSE)
#   viewer/three/addons/...  GLTFLoader, OrbitControls and the files they import
# three.js comes from the npm package in viewer/node_modules (npm ci in viewer/; scripts/install-deps
# runs it): it is copied at build time, never downloaded by the build.
include(GNUInstallDirs)

set(WSM_VIEWER_ASSETS_DIR ${CMAKE_BINARY_DIR}/share/wsm/viewer-assets)
set(viewer_src ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(three_root ${CMAKE_CURRENT_SOURCE_DIR}/node_modules/three)

# (source, destination relative to the assets folder) pairs.
set(viewer_inputs ${viewer_src}/report.html ${viewer_src}/wsm-viewer.js ${viewer_src}/wsm-scene.js
                  ${viewer_src}/wsm-viewer.css)
set(viewer_outputs report.html viewer/wsm-viewer.js viewer/wsm-scene.js viewer/wsm-viewer.css)

# The files a three.js module needs: it and, recursively, what it imports by relative path
# ('./x.js', '../utils/y.js') or as 'three/addons/...'; 'three' itself is the import map's.
function(wsm_three_closure out)
  set(queue ${ARGN})
  set(seen "")
  while(queue)
    list(POP_FRONT queue file)
    if(file IN_LIST seen)
      continue()
    endif()
    if(NOT EXISTS ${file})
      message(WARNING "viewer: ${file}, imported by a three.js file, is missing")
      continue()
    endif()
    list(APPEND seen ${file})
    file(READ ${file} text)
    get_filename_component(dir ${file} DIRECTORY)
    string(REGEX MATCHALL "(from|import)[ \t]*['\"][^'\"]+['\"]" imports "${text}")
    foreach(statement IN LISTS imports)
      string(REGEX REPLACE "^(from|import)[ \t]*['\"]([^'\"]+)['\"]$" "\\2" spec "${statement}")
      if(spec MATCHES "^\\.\\.?/")
        get_filename_component(dep ${dir}/${spec} ABSOLUTE)
        list(APPEND queue ${dep})
      elseif(spec MATCHES "^three/addons/(.+)$")
        list(APPEND queue ${three_root}/examples/jsm/${CMAKE_MATCH_1})
      endif()
    endforeach()
  endwhile()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()

set(WSM_VIEWER_HAS_THREE OFF)
if(EXISTS ${three_root}/build/three.module.js AND EXISTS ${three_root}/examples/jsm/loaders/GLTFLoader.js)
  set(WSM_VIEWER_HAS_THREE ON)
  wsm_three_closure(three_files ${three_root}/build/three.module.js
                    ${three_root}/examples/jsm/loaders/GLTFLoader.js
                    ${three_root}/examples/jsm/controls/OrbitControls.js)
  foreach(file IN LISTS three_files)
    file(RELATIVE_PATH rel ${three_root} ${file})
    if(rel MATCHES "^build/(.+)$")
      set(dest viewer/three/${CMAKE_MATCH_1})
    elseif(rel MATCHES "^examples/jsm/(.+)$")
      set(dest viewer/three/addons/${CMAKE_MATCH_1})
    else()
      message(FATAL_ERROR "viewer: ${file} is outside three's build/ and examples/jsm/")
    endif()
    list(APPEND viewer_inputs ${file})
    list(APPEND viewer_outputs ${dest})
  endforeach()
  list(APPEND viewer_inputs ${three_root}/LICENSE)
  list(APPEND viewer_outputs viewer/three/LICENSE)
  # A new three (npm ci) may import other files: configure again when its package changes.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${three_root}/package.json)
else()
  message(WARNING "viewer: run npm ci in viewer/ (scripts/install-deps does); the reports are "
                  "assembled without three.js and say so in the page")
  # Configure again once npm ci has put three there: creating node_modules/ changes the folder.
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR})
endif()

set(outputs "")
foreach(input dest IN ZIP_LISTS viewer_inputs viewer_outputs)
  set(output ${WSM_VIEWER_ASSETS_DIR}/${dest})
  add_custom_command(OUTPUT ${output}
    COMMAND ${CMAKE_COMMAND} -E copy ${input} ${output}
    DEPENDS ${input}
    COMMENT "viewer: ${dest}" VERBATIM)
  list(APPEND outputs ${output})
endforeach()
add_custom_target(wsm_viewer_assets ALL DEPENDS ${outputs})

if(TARGET wsm)
  add_dependencies(wsm wsm_viewer_assets)
  target_compile_definitions(wsm PRIVATE WSM_VIEWER_ASSETS_BUILD_DIR="${WSM_VIEWER_ASSETS_DIR}")
endif()

if(WSM_INSTALL)
  install(DIRECTORY ${WSM_VIEWER_ASSETS_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/wsm/viewer-assets)
endif()

if(WSM_BUILD_TESTS AND TARGET wsm)
  # The report of a `wsm demo` export in Debian's chromium through playwright-core: skipped (77)
  # when either is missing. Not under the sanitizers: it runs a browser for about a minute.
  add_test(NAME viewer_report
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/run-report-test.sh $<TARGET_FILE:wsm>)
  set_tests_properties(viewer_report PROPERTIES TIMEOUT 300 SKIP_RETURN_CODE 77 LABELS "browser"
    ENVIRONMENT "WSM_VIEWER_ASSETS=${WSM_VIEWER_ASSETS_DIR}")
  # wsm view refuses a folder with no report.html, in one line, with exit status 2 (bad input).
  add_test(NAME cli_view_no_report
    COMMAND sh -c "\"$0\" view \"$1\" 2>&1; echo \"exit $?\"" $<TARGET_FILE:wsm> ${CMAKE_CURRENT_SOURCE_DIR}/tests)
  set_tests_properties(cli_view_no_report PROPERTIES
    PASS_REGULAR_EXPRESSION "^wsm: error: [^\n]*tests has no report.html: write one with wsm demo --out [^\n]*\nexit 2\n$")
endif()
