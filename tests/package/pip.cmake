# cmake -DSOURCE_DIR=... -DBUILD_DIR=... -DWORK_DIR=... -DPYTHON=python3 -P pip.cmake
# `pip install --no-build-isolation .` into a fresh virtual environment (Debian's python3-venv,
# with the system's numpy), then `import mrfmesh; mrfmesh.smooth(...)` from it (issue 15
# item 3). The configured build directory is reused, so nothing is compiled twice.
file(REMOVE_RECURSE ${WORK_DIR})
include(${CMAKE_CURRENT_LIST_DIR}/../script_helpers.cmake)
run(${PYTHON} -m venv --system-site-packages ${WORK_DIR}/venv)
run(${CMAKE_COMMAND} -E env MRFMESH_CMAKE_BUILD_DIR=${BUILD_DIR} PIP_NO_INDEX=1
    ${WORK_DIR}/venv/bin/python -m pip install --no-build-isolation ${SOURCE_DIR})
run(${WORK_DIR}/venv/bin/python -c
    "import mrfmesh, sys; assert mrfmesh.__file__.startswith(sys.prefix), mrfmesh.__file__; V, F = mrfmesh.generate('cube'); W = mrfmesh.smooth(mrfmesh.noise(V, F, 0.2), F); print('venv', mrfmesh.__file__, W.shape)")
