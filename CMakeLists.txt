cmake_minimum_required(VERSION 3.16)
project(libquad VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(LQ_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(LQ_BUILD_TESTS "Build the Catch2 tests" ON)
option(LQ_FUZZ "Also build the libFuzzer harnesses of test/fuzz (clang; implies LQ_SANITIZE)" OFF)

find_package(OpenMesh REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
# CHOLMOD (SuiteSparse), the sparse Cholesky of the cross-field: found by
# cmake/FindCHOLMOD.cmake, which the installed package uses too.
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
find_package(CHOLMOD REQUIRED)
# Gmsh's library (Debian's libgmsh-dev) reads CAD files (io/cad.hpp); without
# it, CAD input is refused with a message that says how to enable it.
find_path(GMSH_INCLUDE_DIR gmshc.h)
find_library(GMSH_LIBRARY gmsh)
if(GMSH_INCLUDE_DIR AND GMSH_LIBRARY)
  set(gmsh_found ON)
else()
  set(gmsh_found OFF)
endif()
option(LQ_WITH_GMSH "Read CAD files (.step .iges .brep .geo) through Gmsh's library" ${gmsh_found})
if(LQ_WITH_GMSH AND NOT gmsh_found)
  message(FATAL_ERROR "LQ_WITH_GMSH needs Gmsh's library: install libgmsh-dev (scripts/setup does)")
endif()

add_compile_options(-Wall -Wextra)
# OpenMesh's headers are not ours: include them as system headers so their
# warnings do not drown ours.
add_library(lq_deps INTERFACE)
target_include_directories(lq_deps SYSTEM INTERFACE ${OPENMESH_INCLUDE_DIRS})
target_link_libraries(lq_deps INTERFACE OpenMeshCore Eigen3::Eigen Boost::boost)
target_compile_definitions(lq_deps INTERFACE _USE_MATH_DEFINES)
# GCC 12 flags OpenMesh's inlined PropertyT<Vec3d>::push_back in every file
# that builds a mesh: a false positive in a header we do not own.
# Build-only: not handed to the installed package's consumers.
target_compile_options(lq_deps INTERFACE $<BUILD_INTERFACE:$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>>)
if(LQ_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "LQ_FUZZ needs clang: configure with -DCMAKE_CXX_COMPILER=clang++ (scripts/fuzz does)")
  endif()
  set(LQ_SANITIZE ON)
  # Coverage instrumentation for libFuzzer everywhere; harmless in the tests,
  # which then share this one sanitizer build.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()
if(LQ_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

# One static library per stage folder of libquad/, with its dependencies,
# installed with its headers in include/libquad/<stage>/: the include root is
# include/libquad as it is libquad/ here (#include <pipeline/pipeline.hpp>).
include(GNUInstallDirs)
function(lq_module name)
  file(GLOB sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/libquad/${name}/*.cpp)
  if(sources)
    add_library(lq_${name} STATIC ${sources})
    set(scope PUBLIC)
  else()
    add_library(lq_${name} INTERFACE)  # a stage still being written: headers only
    set(scope INTERFACE)
  endif()
  target_include_directories(lq_${name} ${scope} $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/libquad>
                             $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/libquad>)
  target_link_libraries(lq_${name} ${scope} lq_deps ${ARGN})
  file(GLOB headers CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/libquad/${name}/*.hpp)
  install(FILES ${headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/libquad/${name})
  install(TARGETS lq_${name} EXPORT libquadTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

lq_module(core)
lq_module(io lq_core)
if(LQ_WITH_GMSH)
  # Loaded with dlopen when a CAD file is read (io/cad.cpp), not linked: the
  # tools do not load Gmsh and its dependencies otherwise. The library found
  # here first, else its soname (libgmsh.so.4.8 from libgmsh.so.4.8.4).
  get_filename_component(gmsh_file ${GMSH_LIBRARY} REALPATH)
  get_filename_component(gmsh_name ${gmsh_file} NAME)
  string(REGEX REPLACE "\\.[0-9]+$" "" gmsh_soname ${gmsh_name})
  target_include_directories(lq_io SYSTEM PRIVATE ${GMSH_INCLUDE_DIR})
  target_link_libraries(lq_io PUBLIC ${CMAKE_DL_LIBS})
  target_compile_definitions(lq_io PRIVATE LQ_WITH_GMSH LQ_GMSH_LIBRARY="${gmsh_file}" LQ_GMSH_SONAME="${gmsh_soname}")
endif()
lq_module(classify lq_core)
lq_module(quality lq_core)
lq_module(field lq_core lq_quality CHOLMOD::CHOLMOD)
lq_module(points lq_core lq_field)
lq_module(remesh lq_core lq_points)
lq_module(quad lq_core)
lq_module(optimize lq_core lq_quality)
lq_module(pipeline lq_io lq_classify lq_field lq_points lq_remesh lq_quad lq_optimize lq_quality)
# find_package(libquad): the umbrella target libquad::libquad (cmake/package.cmake).
include(cmake/package.cmake)

# Every tools/<name>.cpp is an executable <name>.
file(GLOB tool_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/tools/*.cpp)
foreach(source ${tool_sources})
  get_filename_component(tool ${source} NAME_WE)
  add_executable(${tool} ${source})
  target_link_libraries(${tool} PRIVATE lq_pipeline)
  install(TARGETS ${tool} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endforeach()
# quad-report, the HTML report: its viewer is bundled from npm (needs node and npm).
add_subdirectory(tools/report)

# The driver of the stress suite (bench/stress).
add_executable(lq-stress bench/stress.cpp)
target_link_libraries(lq-stress PRIVATE lq_pipeline)

if(LQ_FUZZ)
  add_subdirectory(test/fuzz)
endif()
if(LQ_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
