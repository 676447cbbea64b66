# A program outside the mrfmesh tree that uses the installed package (install_downstream_find_package).
cmake_minimum_required(VERSION 3.20)
project(mrfmesh_downstream LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(mrfmesh 0.1 REQUIRED)
add_executable(downstream main.cpp)
target_link_libraries(downstream PRIVATE mrfmesh::mrfmesh)
if(NOT TARGET mrfmesh::mrfmesh_lib)  # the old name stays an alias
  message(FATAL_ERROR "mrfmesh::mrfmesh_lib is missing")
endif()
