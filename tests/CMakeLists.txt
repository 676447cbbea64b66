find_package(GTest REQUIRED)
include(GoogleTest)

# Every tests/test_*.cpp goes into one test binary; each TEST is its own CTest case.
file(GLOB MRFMESH_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(mrfmesh_tests ${MRFMESH_TEST_SOURCES})
target_include_directories(mrfmesh_tests PRIVATE ${CMAKE_SOURCE_DIR}/src ${RANDOM123_INCLUDE_DIR})
target_link_libraries(mrfmesh_tests PRIVATE mrfmesh_lib GTest::gtest_main fmt::fmt nlohmann_json::nlohmann_json)
# Fandisk (the thesis's 13k-face model) from Debian's libcgal-demo, which scripts/setup.sh
# installs; tests that need it skip with a message when it is missing.
set(MRFMESH_FANDISK "${CMAKE_CURRENT_BINARY_DIR}/data/meshes/fandisk.off")
# The default's tests also read a few other meshes of the same data (test_denoise.cpp,
# test_blocked.cpp); the missing ones are extracted at configure time.
set(MRFMESH_CGAL_MESHES fandisk elephant couplingdown turbine blade cube hedra beam corner fandisk-box tetrahedron
    knot2 rotor_small elk mushroom)
set(missing)
foreach(m ${MRFMESH_CGAL_MESHES})
  if(NOT EXISTS "${CMAKE_CURRENT_BINARY_DIR}/data/meshes/${m}.off")
    list(APPEND missing data/meshes/${m}.off)
  endif()
endforeach()
if(missing AND EXISTS /usr/share/doc/libcgal-dev/data.tar.gz)
  execute_process(COMMAND tar xzf /usr/share/doc/libcgal-dev/data.tar.gz ${missing}
                  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}" RESULT_VARIABLE untar)
endif()
target_compile_definitions(mrfmesh_tests PRIVATE
  MRFMESH_FANDISK="${MRFMESH_FANDISK}"
  MRFMESH_CGAL_MESHES_DIR="${CMAKE_CURRENT_BINARY_DIR}/data/meshes"
  MRFMESH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  MRFMESH_EXE="$<TARGET_FILE:mrfmesh>")
add_dependencies(mrfmesh_tests mrfmesh)
gtest_discover_tests(mrfmesh_tests DISCOVERY_TIMEOUT 60)

# The default in blocks and on MPI ranks (issue 16): the same bytes as in core, from the CLI
# (tests/scale/test_scale.sh); without mrfmesh-mpi the MPI half is left out.
if(TARGET mrfmesh-mpi)
  set(MRFMESH_MPI_EXE $<TARGET_FILE:mrfmesh-mpi>)
else()
  set(MRFMESH_MPI_EXE "")
endif()
add_test(NAME scale_blocks_and_mpi
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/scale/test_scale.sh $<TARGET_FILE:mrfmesh> "${MRFMESH_MPI_EXE}"
                 ${MRFMESH_FANDISK} ${CMAKE_CURRENT_BINARY_DIR}/scale-test)
set_tests_properties(scale_blocks_and_mpi PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)
