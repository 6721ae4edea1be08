# The installed package, end to end (ctest install:consumer): installs the
# build into a fresh prefix, configures and builds consumer/ against it with
# find_package(libquad), and runs the consumer.
#   cmake -DBUILD_DIR=... -DWORK_DIR=... -DGENERATOR=... -DCXX_COMPILER=... -P run.cmake
foreach(var BUILD_DIR WORK_DIR GENERATOR CXX_COMPILER)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run.cmake: -D${var}=... is required")
  endif()
endforeach()

# Runs one step and stops the test with its output when it fails.
function(step name)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "${name} failed (${result}):\n${out}")
  endif()
  message(STATUS "${name}: ok")
  set(step_output "${out}" PARENT_SCOPE)
endfunction()

# docs/API.md shows consumer/main.cpp as its example: they must not drift apart.
file(READ ${CMAKE_CURRENT_LIST_DIR}/consumer/main.cpp example)
file(READ ${CMAKE_CURRENT_LIST_DIR}/../../docs/API.md api)
string(FIND "${api}" "```cpp\n${example}```" at)
if(at EQUAL -1)
  message(FATAL_ERROR "docs/API.md does not show test/install/consumer/main.cpp as it is")
endif()

set(prefix ${WORK_DIR}/prefix)
set(consumer_build ${WORK_DIR}/consumer)
file(REMOVE_RECURSE ${WORK_DIR})
step("install" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
# Every tool of the build is installed (quad-report when node was there to build it).
file(GLOB built_tools ${BUILD_DIR}/bin/quad*)
foreach(tool ${built_tools})
  get_filename_component(name ${tool} NAME)
  if(NOT EXISTS ${prefix}/bin/${name})
    message(FATAL_ERROR "cmake --install did not install the tool ${name}")
  endif()
endforeach()
# As a user would point at it; the prefix path is searched before the system's.
step("configure the consumer" ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_LIST_DIR}/consumer -B ${consumer_build}
     -G ${GENERATOR} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_BUILD_TYPE=Release
     -DCMAKE_PREFIX_PATH=${prefix})
step("build the consumer" ${CMAKE_COMMAND} --build ${consumer_build})
step("run the consumer" ${consumer_build}/consumer)
message("${step_output}")
