# The Python package `mrfmesh`: the pybind11 extension _mrfmesh plus the pure-Python files
# of python/mrfmesh/, assembled in ${CMAKE_CURRENT_BINARY_DIR}/mrfmesh so that the build tree
# is importable (PYTHONPATH=<build>/python). Debian: python3-dev, pybind11-dev, python3-numpy.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's python, which has numpy/pybind11/pytest
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.6 REQUIRED CONFIG)
set(MRFMESH_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the Python of the module")

set(MRFMESH_PY_PACKAGE_DIR ${CMAKE_CURRENT_BINARY_DIR}/mrfmesh)
pybind11_add_module(_mrfmesh src/module.cpp)
target_link_libraries(_mrfmesh PRIVATE mrfmesh_lib fmt::fmt)
set_target_properties(_mrfmesh PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${MRFMESH_PY_PACKAGE_DIR})

file(GLOB MRFMESH_PY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mrfmesh/*.py)
set(MRFMESH_PY_COPIES)
foreach(src ${MRFMESH_PY_SOURCES})
  get_filename_component(name ${src} NAME)
  add_custom_command(OUTPUT ${MRFMESH_PY_PACKAGE_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${src} ${MRFMESH_PY_PACKAGE_DIR}/${name}
                     DEPENDS ${src})
  list(APPEND MRFMESH_PY_COPIES ${MRFMESH_PY_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(mrfmesh_python ALL DEPENDS ${MRFMESH_PY_COPIES} _mrfmesh mrfmesh)

# Installed next to the other site packages of the prefix (Debian: lib/python3.X/dist-packages,
# which /usr/local/... is on sys.path); override with -DMRFMESH_PYTHON_INSTALL_DIR=...
if(NOT MRFMESH_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
                  "import sysconfig; print(sysconfig.get_path('platlib', vars={'platbase': '', 'base': ''}).lstrip('/'))"
                  OUTPUT_VARIABLE MRFMESH_PYTHON_INSTALL_DIR OUTPUT_STRIP_TRAILING_WHITESPACE)
  # Debian's posix_local scheme answers local/lib/...: the prefix already says /usr/local.
  string(REGEX REPLACE "^local/" "" MRFMESH_PYTHON_INSTALL_DIR "${MRFMESH_PYTHON_INSTALL_DIR}")
  set(MRFMESH_PYTHON_INSTALL_DIR "${MRFMESH_PYTHON_INSTALL_DIR}" CACHE STRING "Python package dir, relative to the prefix")
endif()
install(TARGETS _mrfmesh LIBRARY DESTINATION ${MRFMESH_PYTHON_INSTALL_DIR}/mrfmesh COMPONENT python)
install(FILES ${MRFMESH_PY_SOURCES} DESTINATION ${MRFMESH_PYTHON_INSTALL_DIR}/mrfmesh COMPONENT python)
