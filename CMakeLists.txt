cmake_minimum_required(VERSION 3.20)
project(mrfmesh VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(MRFMESH_BUILD_TESTS "Build the GoogleTest suite" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(CGAL REQUIRED)
find_package(OpenMP REQUIRED)
find_path(RANDOM123_INCLUDE_DIR Random123/philox.h REQUIRED)

# The library: everything but the command line.
add_library(mrfmesh_lib
  src/mesh/topology.cpp
  src/mesh/geometry.cpp
  src/mesh/noise_estimate.cpp
  src/mesh/local_fit.cpp
  src/mesh/outliers.cpp
  src/mesh/reorder.cpp
  src/model/discrepancy.cpp
  src/model/ridge_curves.cpp
  src/io/atomic_file.cpp
  src/io/polygon_soup.cpp
  src/io/attributes.cpp
  src/io/read_obj.cpp
  src/io/read_off.cpp
  src/io/read_ply.cpp
  src/io/ply_stream.cpp
  src/io/read_stl.cpp
  src/io/write_mesh.cpp
  src/io/validate.cpp
  src/io/mesh_io.cpp
  src/io/memory_limit.cpp
  src/io/edge_labels.cpp
  src/io/trace_csv.cpp
  src/model/energy.cpp
  src/sample/local_energy.cpp
  src/sample/proposal.cpp
  src/sample/coloring.cpp
  src/sample/vertex_sweep.cpp
  src/sample/vertex_batch.cpp
  src/solve/smooth.cpp
  src/solve/coupled.cpp
  src/solve/normal_mrf.cpp
  src/solve/normal_rounds.cpp
  src/block/blocks.cpp
  src/block/partition.cpp
  src/block/file_blocks.cpp
  src/block/rank_share.cpp
  src/block/write_parts.cpp
  src/block/block_store.cpp
  src/block/blocked_denoise.cpp
  src/block/measure_blocks.cpp
  src/block/blocked_low_pass.cpp
  src/solve/normal_field.cpp
  src/solve/normal_labels.cpp
  src/solve/vertex_fit.cpp
  src/solve/low_pass.cpp
  src/solve/low_pass_chain.cpp
  src/util/threads.cpp
  src/util/heap.cpp
  src/solve/denoise.cpp
  src/solve/request.cpp
  src/solve/request_options.cpp
  src/sample/edge_coloring.cpp
  src/sample/edge_sweep.cpp
  src/solve/ridges.cpp
  src/io/ridge_output.cpp
  src/eval/ridge_metrics.cpp
  src/eval/noise.cpp
  src/eval/point_triangle.cpp
  src/eval/distance.cpp
  src/eval/normal_error.cpp
  src/eval/shapes.cpp
)
set_target_properties(mrfmesh_lib PROPERTIES OUTPUT_NAME mrfmesh POSITION_INDEPENDENT_CODE ON)
target_include_directories(mrfmesh_lib
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${RANDOM123_INCLUDE_DIR})
target_link_libraries(mrfmesh_lib PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX PRIVATE fmt::fmt)
# CGAL is used only by src/eval/distance.cpp (AABB tree); keep it private.
target_link_libraries(mrfmesh_lib PRIVATE CGAL::CGAL)
target_compile_options(mrfmesh_lib PRIVATE -Wall -Wextra)
# The AVX-512 lanes must round exactly like the scalar code (vertex_batch.h): no FMA contraction.
set_source_files_properties(src/sample/vertex_batch.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off")

add_executable(mrfmesh
  src/cli/main.cpp
  src/cli/common.cpp
  src/cli/report.cpp
  src/cli/cmd_noise.cpp
  src/cli/cmd_compare.cpp
  src/cli/cmd_generate.cpp
  src/cli/cmd_convert.cpp
  src/cli/cmd_demo.cpp
  src/cli/cmd_smooth.cpp
  src/cli/cmd_ridges.cpp
  src/cli/cmd_view.cpp
  src/cli/view_page.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_assets.cpp
)
# The viewer's WebGL library, embedded (src/cli/viewer_assets.h; `npm ci` in viewer/ installs it).
set(MRFMESH_THREE_JS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/node_modules/three/build/three.min.js)
set(MRFMESH_ORBIT_JS ${CMAKE_CURRENT_SOURCE_DIR}/viewer/node_modules/three/examples/js/controls/OrbitControls.js)
if(NOT EXISTS ${MRFMESH_THREE_JS})
  message(WARNING "viewer/node_modules is missing (run `npm ci` in viewer/): `mrfmesh view` will refuse to write pages")
endif()
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_assets.cpp
                   COMMAND ${CMAKE_COMMAND} -DTHREE=${MRFMESH_THREE_JS} -DORBIT=${MRFMESH_ORBIT_JS}
                           -DOUT=${CMAKE_CURRENT_BINARY_DIR}/generated/viewer_assets.cpp -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_viewer.cmake
                   DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_viewer.cmake ${CMAKE_CURRENT_SOURCE_DIR}/viewer/package-lock.json
                   COMMENT "Embedding the viewer's three.js")
target_include_directories(mrfmesh PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(mrfmesh PRIVATE mrfmesh_lib CLI11::CLI11 fmt::fmt nlohmann_json::nlohmann_json)
target_compile_definitions(mrfmesh PRIVATE MRFMESH_VERSION="${PROJECT_VERSION}")
target_compile_options(mrfmesh PRIVATE -Wall -Wextra)

# mrfmesh-mpi: the default's blocks on MPI ranks (issue 16, docs/scale.md), built when an MPI
# is installed (Debian's libopenmpi-dev); the library and `mrfmesh` never need one.
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  add_executable(mrfmesh-mpi src/mpi/main_mpi.cpp src/mpi/mpi_communicator.cpp src/cli/common.cpp)
  target_include_directories(mrfmesh-mpi PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(mrfmesh-mpi PRIVATE mrfmesh_lib MPI::MPI_CXX CLI11::CLI11 fmt::fmt)
  target_compile_options(mrfmesh-mpi PRIVATE -Wall -Wextra)
else()
  message(STATUS "MPI not found: mrfmesh-mpi is not built (install libopenmpi-dev)")
endif()

if(MRFMESH_BUILD_TESTS)
  enable_testing()
  # `mrfmesh view` in headless Chromium (Debian's chromium; skipped when it is missing).
  add_test(NAME viewer_chromium COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/tests/viewer/test_view.py
                                        $<TARGET_FILE:mrfmesh> ${CMAKE_CURRENT_BINARY_DIR}/viewer-test)
  set_tests_properties(viewer_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 600 RUN_SERIAL TRUE)
  add_subdirectory(tests)
endif()

# Benchmarks and experiment tables (not tests): bench/README.md says how to run them.
add_executable(vertex_experiments bench/vertex_experiments.cpp)
target_link_libraries(vertex_experiments PRIVATE mrfmesh_lib)

add_executable(edge_experiments bench/edge_experiments.cpp)
target_link_libraries(edge_experiments PRIVATE mrfmesh_lib)
add_executable(default_quality bench/default_quality.cpp)
target_link_libraries(default_quality PRIVATE mrfmesh_lib)

# Speed of the sweeps (issue 6; bench/README.md "Speed of the sweeps", bench/perf.sh). Reads private headers.
add_executable(perf_sweeps bench/perf_sweeps.cpp)
target_include_directories(perf_sweeps PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${RANDOM123_INCLUDE_DIR})
target_link_libraries(perf_sweeps PRIVATE mrfmesh_lib)

# The Morton curve against METIS for halo sizes (issue 16; bench/README.md), when Debian's
# libmetis-dev is installed. Reads private headers.
find_path(METIS_INCLUDE_DIR metis.h)
find_library(METIS_LIBRARY metis)
if(METIS_INCLUDE_DIR AND METIS_LIBRARY)
  add_executable(partition_halo bench/partition_halo.cpp)
  target_include_directories(partition_halo PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${METIS_INCLUDE_DIR})
  target_link_libraries(partition_halo PRIVATE mrfmesh_lib ${METIS_LIBRARY})
endif()

# Python module, install rules and the CMake package (issue 8; python/, cmake/install.cmake).
target_sources(mrfmesh_lib PRIVATE src/solve/presets.cpp)
option(MRFMESH_BUILD_PYTHON "Build the Python module mrfmesh (python3-dev, pybind11-dev, python3-numpy)" ON)
if(MRFMESH_BUILD_PYTHON)
  add_subdirectory(python)
endif()
include(cmake/install.cmake)
