# cmake --install: the library, its headers, the CMake package mrfmesh (find_package(mrfmesh)
# gives mrfmesh::mrfmesh; the old name mrfmesh::mrfmesh_lib is an alias), mrfmesh.pc for
# pkg-config, the CLI, and (python/CMakeLists.txt) the Python package. `cpack -G DEB` in the
# build directory packages all of it (cmake/package.cmake).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set_target_properties(mrfmesh_lib PROPERTIES EXPORT_NAME mrfmesh)
add_library(mrfmesh::mrfmesh ALIAS mrfmesh_lib)  # the same name for add_subdirectory users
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

file(RELATIVE_PATH MRFMESH_PC_TO_PREFIX /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
string(REGEX REPLACE "/$" "" MRFMESH_PC_TO_PREFIX "${MRFMESH_PC_TO_PREFIX}")
configure_file(cmake/mrfmesh.pc.in ${CMAKE_CURRENT_BINARY_DIR}/mrfmesh.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mrfmesh.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

include(cmake/package.cmake)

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
if(MRFMESH_BUILD_TESTS)
  add_test(NAME package_deb
           COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${CMAKE_BINARY_DIR} -DWORK_DIR=${CMAKE_BINARY_DIR}/deb-test
                   -DPYTHON=$<$<TARGET_EXISTS:_mrfmesh>:${MRFMESH_PYTHON_EXECUTABLE}>
                   -P ${CMAKE_SOURCE_DIR}/tests/package/deb.cmake)
  set_tests_properties(package_deb PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()
if(MRFMESH_BUILD_TESTS AND TARGET _mrfmesh)
  add_test(NAME package_pip_venv
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DBUILD_DIR=${CMAKE_BINARY_DIR}
                   -DWORK_DIR=${CMAKE_BINARY_DIR}/pip-test -DPYTHON=${MRFMESH_PYTHON_EXECUTABLE}
                   -P ${CMAKE_SOURCE_DIR}/tests/package/pip.cmake)
  set_tests_properties(package_pip_venv PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
endif()
