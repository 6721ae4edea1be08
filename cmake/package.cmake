# The installed CMake package: find_package(libquad) gives libquad::libquad,
# which links every stage library (dependents first, as a static link needs)
# and, through them, OpenMesh, Eigen3, Boost and CHOLMOD. Included by the top
# CMakeLists.txt after the stage libraries; the tools are not exported.
include(CMakePackageConfigHelpers)

add_library(lq_libquad INTERFACE)
set_target_properties(lq_libquad PROPERTIES EXPORT_NAME libquad)
target_link_libraries(lq_libquad INTERFACE lq_pipeline lq_optimize lq_quad lq_remesh lq_points lq_field
                      lq_quality lq_classify lq_io lq_core)
target_compile_features(lq_libquad INTERFACE cxx_std_17)
add_library(libquad::libquad ALIAS lq_libquad)  # the same name inside this build

# The stage libraries install themselves (lq_module); lq_deps carries the
# dependencies' targets.
install(TARGETS lq_deps lq_libquad EXPORT libquadTargets)
set(lq_package_dir ${CMAKE_INSTALL_LIBDIR}/cmake/libquad)
install(EXPORT libquadTargets NAMESPACE libquad:: DESTINATION ${lq_package_dir})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/libquadConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/libquadConfig.cmake INSTALL_DESTINATION ${lq_package_dir})
# 0.x: a new minor version may change the API.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/libquadConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/libquadConfig.cmake ${PROJECT_BINARY_DIR}/libquadConfigVersion.cmake
              ${CMAKE_CURRENT_LIST_DIR}/FindCHOLMOD.cmake
        DESTINATION ${lq_package_dir})
