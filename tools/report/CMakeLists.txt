# quad-report: the HTML report, with three.js and our viewer script bundled
# from npm at build time (package.json, package-lock.json) and embedded in the
# tool. Without node and npm the tool is not built; the rest of libquad is.
find_program(LQ_NODE node)
find_program(LQ_NPM npm)
if(NOT LQ_NODE OR NOT LQ_NPM)
  message(WARNING "node or npm not found: quad-report (the HTML report) is not built. "
                  "Install Node.js and npm, then configure again.")
  return()
endif()

# npm ci in the build tree, from the committed lock file: the source tree keeps no node_modules.
set(npm_dir ${CMAKE_CURRENT_BINARY_DIR}/npm)
set(npm_stamp ${npm_dir}/node_modules/.package-lock.json)
add_custom_command(
  OUTPUT ${npm_stamp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${npm_dir}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${npm_dir}
  COMMAND ${LQ_NPM} ci --prefix ${npm_dir} --no-audit --no-fund --loglevel=error
  DEPENDS package.json package-lock.json
  COMMENT "npm ci: three.js, esbuild, playwright-core"
  VERBATIM)

file(GLOB viewer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*)
set(bundle ${CMAKE_CURRENT_BINARY_DIR}/viewer.js)
add_custom_command(
  OUTPUT ${bundle}
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${npm_dir}/node_modules
          ${npm_dir}/node_modules/.bin/esbuild ${CMAKE_CURRENT_SOURCE_DIR}/src/viewer.js
          --bundle --minify --format=iife --target=es2020 --loader:.css=text --log-level=warning
          --outfile=${bundle}
  DEPENDS ${npm_stamp} ${viewer_sources}
  COMMENT "esbuild: the report viewer"
  VERBATIM)

set(embedded ${CMAKE_CURRENT_BINARY_DIR}/viewer_script.cpp)
add_custom_command(
  OUTPUT ${embedded}
  COMMAND ${CMAKE_COMMAND} -DINPUT=${bundle} -DOUTPUT=${embedded} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${bundle} embed.cmake
  COMMENT "Embedding the report viewer"
  VERBATIM)

add_executable(quad-report quad-report.cpp ${embedded})
target_link_libraries(quad-report PRIVATE lq_pipeline)
install(TARGETS quad-report RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

if(LQ_BUILD_TESTS)
  enable_testing()  # the top level enables it after this folder
  add_test(NAME report:bad_input
           COMMAND ${CMAKE_COMMAND} -DTOOL=$<TARGET_FILE:quad-report> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/bad_input
                   -DMODEL=${PROJECT_SOURCE_DIR}/models/two_blocks.msh -P ${CMAKE_CURRENT_SOURCE_DIR}/test/bad_input.cmake)
  set_tests_properties(report:bad_input PROPERTIES LABELS unit)
  # The page in headless Chromium: a bundled model always, a dev model when
  # ../shared/models/dev is there (skipped, exit 77, when it is not).
  # playwright-core, which drives Chromium, needs Node.js 20 (Debian 12's is 18).
  execute_process(COMMAND ${LQ_NODE} --version OUTPUT_VARIABLE node_version OUTPUT_STRIP_TRAILING_WHITESPACE)
  string(REGEX REPLACE "^v([0-9]+).*" "\\1" node_major "${node_version}")
  if(node_major LESS 20)
    message(WARNING "Node.js ${node_version}: the report's Chromium tests need Node.js 20 or newer and are not run")
    return()
  endif()
  foreach(model bundled:${PROJECT_SOURCE_DIR}/models/bracket.msh
                dev:${PROJECT_SOURCE_DIR}/../shared/models/dev/cad_gmsh_part.msh)
    string(REGEX REPLACE ":.*" "" kind ${model})
    string(REGEX REPLACE "^[a-z]+:" "" path ${model})
    add_test(NAME report:chromium_${kind}_model
             COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${npm_dir}/node_modules
                     ${LQ_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/test/check_report.js --bin ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                     --model ${path} --work ${CMAKE_CURRENT_BINARY_DIR}/chromium_${kind})
    set_tests_properties(report:chromium_${kind}_model PROPERTIES LABELS e2e SKIP_RETURN_CODE 77 TIMEOUT 120)
  endforeach()
endif()
