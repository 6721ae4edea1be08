find_package(Catch2 2 REQUIRED)
include(Catch)

add_library(lq_catch_main OBJECT catch_main.cpp)
target_link_libraries(lq_catch_main PUBLIC Catch2::Catch2)

# Every test/<module>/ folder is one test executable test_<module> that links
# the module of the same name (test/e2e links the pipeline and runs the tools).
file(GLOB test_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${test_dirs})
  if(NOT IS_DIRECTORY ${dir})
    continue()
  endif()
  get_filename_component(module ${dir} NAME)
  file(GLOB sources CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  if(TARGET lq_${module})
    set(library lq_${module})
  else()
    set(library lq_pipeline)
  endif()
  add_executable(test_${module} ${sources} $<TARGET_OBJECTS:lq_catch_main>)
  target_link_libraries(test_${module} PRIVATE ${library} lq_io Catch2::Catch2)
  target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_${module} PRIVATE
    LQ_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    LQ_DEV_MODELS="${PROJECT_SOURCE_DIR}/../shared/models/dev"
    LQ_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  # Unit tests run everywhere, also under the sanitizers; e2e runs the tools on whole models.
  if(module STREQUAL "e2e")
    set(label e2e)
  else()
    set(label unit)
  endif()
  catch_discover_tests(test_${module} TEST_PREFIX "${module}: " PROPERTIES LABELS ${label})
endforeach()
