# cmake -DBUILD_DIR=... -DSOURCE_DIR=... -DWORK_DIR=... [-DGENERATOR=...] [-DPYTHON=python3] -P run.cmake
# Installs the mrfmesh build into WORK_DIR/prefix, builds SOURCE_DIR against it, runs it.
file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
include(${CMAKE_CURRENT_LIST_DIR}/../script_helpers.cmake)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
foreach(f include/mrfmesh/mesh.h bin/mrfmesh)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "not installed: ${prefix}/${f}")
  endif()
endforeach()
set(gen)
if(GENERATOR)
  set(gen -G ${GENERATOR})
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build ${gen} -DCMAKE_BUILD_TYPE=Release
    -DCMAKE_PREFIX_PATH=${prefix})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
run(${WORK_DIR}/build/downstream)
run(${prefix}/bin/mrfmesh --version)
# pkg-config: the same program built with nothing but `pkg-config --cflags --libs mrfmesh`.
find_program(PKG_CONFIG NAMES pkg-config pkgconf REQUIRED)
execute_process(COMMAND ${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${prefix}/lib/pkgconfig ${PKG_CONFIG} --cflags --libs mrfmesh
                OUTPUT_VARIABLE flags OUTPUT_STRIP_TRAILING_WHITESPACE RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "pkg-config --cflags --libs mrfmesh failed (${rc})")
endif()
separate_arguments(flags UNIX_COMMAND "${flags}")
run(c++ -std=c++20 -O1 ${SOURCE_DIR}/main.cpp ${flags} -o ${WORK_DIR}/downstream_pkgconfig)
run(${WORK_DIR}/downstream_pkgconfig)
# The Python package, when it was built: importable from the prefix.
if(PYTHON)
  find_python_site(${prefix} site)
  run(${CMAKE_COMMAND} -E env PYTHONPATH=${site} ${PYTHON} -c
      "import mrfmesh; V, F = mrfmesh.generate('cube', n=3); print('python', mrfmesh.__file__, V.shape)")
endif()
