# The Python module `sinew` (python/README.md): the extension sinew._sinew, built with Debian's
# pybind11 for the interpreter cmake/SinewDependencies.cmake found (Debian's /usr/bin/python3
# when it exists), laid out in <build>/python/sinew/ beside the package's Python files so that
# PYTHONPATH=<build>/python imports it straight from the build tree.

file(GLOB SINEW_PYTHON_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp")
pybind11_add_module(_sinew MODULE ${SINEW_PYTHON_SOURCES})
target_link_libraries(_sinew PRIVATE sinew::sinew sinew_warnings)
set(SINEW_PYTHON_PACKAGE_DIR "${PROJECT_BINARY_DIR}/python/sinew")
set_target_properties(_sinew PROPERTIES LIBRARY_OUTPUT_DIRECTORY "${SINEW_PYTHON_PACKAGE_DIR}")

# The package's pure-Python files, copied beside the extension whenever they change.
set(package_outputs)
foreach(file IN ITEMS __init__.py _sinew.pyi py.typed)
  add_custom_command(
    OUTPUT "${SINEW_PYTHON_PACKAGE_DIR}/${file}"
    COMMAND "${CMAKE_COMMAND}" -E copy_if_different "${CMAKE_CURRENT_SOURCE_DIR}/sinew/${file}"
            "${SINEW_PYTHON_PACKAGE_DIR}/${file}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/sinew/${file}"
    COMMENT "Copying python/sinew/${file} into the build tree")
  list(APPEND package_outputs "${SINEW_PYTHON_PACKAGE_DIR}/${file}")
endforeach()
add_custom_target(sinew_python_package ALL DEPENDS ${package_outputs})
add_dependencies(_sinew sinew_python_package)

# `import sinew` for the interpreter after a plain build: a .pth file in its site-packages
# (python/tools/link_build_tree.py says which) points at <build>/python. Checked on every build,
# rewritten only when it points elsewhere, so the last build tree built wins.
option(SINEW_PYTHON_LINK_BUILD_TREE
       "Make ${Python3_EXECUTABLE} import sinew from this build tree (a .pth file)" ${SINEW_TOP_LEVEL})
if(SINEW_PYTHON_LINK_BUILD_TREE)
  add_custom_target(sinew_python_link ALL
    COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/tools/link_build_tree.py"
            "${PROJECT_BINARY_DIR}/python"
    VERBATIM)
  add_dependencies(sinew_python_link _sinew)
endif()

# The pytest suite, one ctest entry per file (label "python"), against the build tree.
if(SINEW_BUILD_TESTS)
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import pytest, numpy"
                  RESULT_VARIABLE pytest_missing OUTPUT_QUIET ERROR_QUIET)
  if(pytest_missing)
    message(WARNING "Sinew: ${Python3_EXECUTABLE} cannot import pytest and numpy, which the python "
                    "tests need (Debian packages python3-pytest python3-numpy python3-scipy; "
                    "scripts/install-dependencies.sh installs them)")
  endif()
  file(GLOB python_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py")
  foreach(test_file IN LISTS python_tests)
    get_filename_component(test_name "${test_file}" NAME_WE)
    add_test(NAME python.${test_name}
             COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${test_file}"
             WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
    set_tests_properties(python.${test_name} PROPERTIES
      LABELS python
      TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;SINEW_CLI=$<$<TARGET_EXISTS:sinew_cli>:$<TARGET_FILE:sinew_cli>>")
  endforeach()
endif()
