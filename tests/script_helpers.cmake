# Shared by the cmake -P test scripts (tests/downstream/run.cmake, tests/package/*.cmake).

# Runs a command; a non-zero exit fails the test with the command line.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}")
  endif()
endfunction()

# The site-packages directory under `root` that holds the installed package mrfmesh, in `var`.
function(find_python_site root var)
  file(GLOB_RECURSE init ${root}/__init__.py)
  list(FILTER init INCLUDE REGEX "/mrfmesh/__init__.py$")
  if(NOT init)
    message(FATAL_ERROR "the Python package was not installed under ${root}")
  endif()
  list(GET init 0 init)
  get_filename_component(pkg ${init} DIRECTORY)
  get_filename_component(site ${pkg} DIRECTORY)
  set(${var} ${site} PARENT_SCOPE)
endfunction()
