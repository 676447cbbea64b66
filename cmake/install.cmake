# cmake --install: the library, its headers, the CMake package mrfmesh (find_package(mrfmesh)
# gives mrfmesh::mrfmesh_lib), the CLI, and (python/CMakeLists.txt) the Python package.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

install(TARGETS mrfmesh_lib EXPORT mrfmeshTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS mrfmesh RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/mrfmesh DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")

set(MRFMESH_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/mrfmesh)
install(EXPORT mrfmeshTargets NAMESPACE mrfmesh:: DESTINATION ${MRFMESH_CMAKE_DIR})
configure_package_config_file(cmake/mrfmeshConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/mrfmeshConfig.cmake
                              INSTALL_DESTINATION ${MRFMESH_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mrfmeshConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mrfmeshConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/mrfmeshConfigVersion.cmake
        DESTINATION ${MRFMESH_CMAKE_DIR})

# A test: install into a scratch prefix, then configure, build and run tests/downstream
# against it with find_package(mrfmesh).
if(MRFMESH_BUILD_TESTS)
  add_test(NAME install_downstream_find_package
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}/tests/downstream
                   -DWORK_DIR=${CMAKE_BINARY_DIR}/downstream-test -DGENERATOR=${CMAKE_GENERATOR}
                   -DPYTHON=$<$<TARGET_EXISTS:_mrfmesh>:${MRFMESH_PYTHON_EXECUTABLE}>
                   -P ${CMAKE_SOURCE_DIR}/tests/downstream/run.cmake)
  set_tests_properties(install_downstream_find_package PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()
