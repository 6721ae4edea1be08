find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(lq_catch_main OBJECT catch_main.cpp)
target_link_libraries(lq_catch_main PUBLIC Catch2::Catch2)
# Catch2's std::regex use trips GCC 12's false maybe-uninitialized under the sanitizers.
target_compile_options(lq_catch_main PRIVATE $<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>)

# The public dev models, beside the project; tests on them skip when they are absent.
set(dev_models "${PROJECT_SOURCE_DIR}/../shared/models/dev")

# Every test/<module>/ folder is one test executable test_<module> (test/e2e
# runs the whole pipeline and the tools).
file(GLOB test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(module ${dir} NAME)
  if(module STREQUAL "fuzz")
    continue()  # libFuzzer harnesses: built with -DLQ_FUZZ=ON only
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  add_executable(test_${module} ${sources} $<TARGET_OBJECTS:lq_catch_main>)
  # Tests build their inputs with the earlier stages (read, classify), so every
  # test links the whole library; the module's own library comes first.
  if(TARGET lq_${module})
    target_link_libraries(test_${module} PRIVATE lq_${module})
  endif()
  target_link_libraries(test_${module} PRIVATE lq_pipeline Catch2::Catch2)
  target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${module} PRIVATE
    LQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LQ_DEV_MODELS="${dev_models}"
    LQ_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  # Unit tests run everywhere, also under the sanitizers; e2e runs the tools on whole models.
  if(module STREQUAL "e2e")
    set(label e2e)
  else()
    set(label unit)
  endif()
  catch_discover_tests(test_${module} TEST_PREFIX "${module}: " PROPERTIES LABELS ${label})
endforeach()

# The reduced stress run (bench/stress runs the full one): the bundled models
# under every move and scaling, each run all-quad and valid.
add_test(NAME stress:bundled_models
         COMMAND lq-stress --check ${PROJECT_SOURCE_DIR}/models/bracket.msh ${PROJECT_SOURCE_DIR}/models/two_blocks.msh
                 --sizes 0.05,0.02)
set_tests_properties(stress:bundled_models PROPERTIES LABELS stress)
# Stress runs that failed once, on dev models (when they are there): part.msh
# at 1e6 scale kept a quad with three sides on one straight curve, flat.
if(EXISTS "${dev_models}/cad_gmsh_part.msh")
  add_test(NAME stress:dev_regressions
           COMMAND lq-stress --check "${dev_models}/cad_gmsh_part.msh" --variants huge --sizes 0.02)
  set_tests_properties(stress:dev_regressions PROPERTIES LABELS stress)
endif()

# The installed package (test/install): install into a fresh prefix, build
# test/install/consumer/ with find_package(libquad), run it. Not under the
# sanitizers, whose runtime the consumer would have to link too.
if(NOT LQ_SANITIZE)
  add_test(NAME install:consumer
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/install
                   -DGENERATOR=${CMAKE_GENERATOR} -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/install/run.cmake)
  set_tests_properties(install:consumer PROPERTIES LABELS e2e)
endif()
