# The Python module `subdiv` (pybind11, numpy; docs/API.md): the package python/subdiv/ with its
# compiled part subdiv._subdiv. In the build tree the package is <build>/python/subdiv, so
#   PYTHONPATH=<build>/python /usr/bin/python3 -c "import subdiv"
# imports it; `cmake --install` puts it into the interpreter's site-packages
# (SUBDIV_PYTHON_INSTALL_DIR under the install prefix, default: the interpreter's scheme, on Debian
# lib/python3.X/dist-packages: with the default prefix /usr/local that is on sys.path).
pybind11_add_module(subdiv_python MODULE subdiv_module.cpp)
set_target_properties(subdiv_python PROPERTIES OUTPUT_NAME _subdiv
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python/subdiv)
target_link_libraries(subdiv_python PRIVATE mesh subdiv optimize subdiv_report_json TBB::tbb)
# pybind11 wants the module's symbols hidden; our own code keeps the project's warnings.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/subdiv/__init__.py ${PROJECT_BINARY_DIR}/python/subdiv/__init__.py COPYONLY)
# subdiv.render runs the CLI's `render` command: where to find it (build tree, install prefix).
if(SUBDIV_HAVE_RENDER)
  set(SUBDIV_PY_HAVE_RENDER True)
else()
  set(SUBDIV_PY_HAVE_RENDER False)
endif()
set(SUBDIV_PY_INSTALLED_CLI "${CMAKE_INSTALL_FULL_BINDIR}/subdiv")
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/subdiv/_paths.py.in ${PROJECT_BINARY_DIR}/python/subdiv/_paths.py @ONLY)

if(NOT DEFINED SUBDIV_PYTHON_INSTALL_DIR)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c
                  "import sysconfig; p = sysconfig.get_path('platlib', vars={'platbase': '@', 'base': '@'})[2:]; print(p[6:] if p.startswith('local/') else p)"
                  OUTPUT_VARIABLE _site OUTPUT_STRIP_TRAILING_WHITESPACE)
  set(SUBDIV_PYTHON_INSTALL_DIR "${_site}" CACHE STRING "Where `cmake --install` puts the package subdiv (relative to the prefix)")
endif()
install(TARGETS subdiv_python LIBRARY DESTINATION ${SUBDIV_PYTHON_INSTALL_DIR}/subdiv COMPONENT python)
install(FILES subdiv/__init__.py ${PROJECT_BINARY_DIR}/python/subdiv/_paths.py
        DESTINATION ${SUBDIV_PYTHON_INSTALL_DIR}/subdiv COMPONENT python)

# The pytest suite (tests/python), label `python`: run by `ctest -LE long` (scripts/test.sh).
if(SUBDIV_BUILD_TESTS)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest, numpy" RESULT_VARIABLE _no_pytest OUTPUT_QUIET ERROR_QUIET)
  if(_no_pytest)
    message(STATUS "subdiv: Python tests off (${Python3_EXECUTABLE} has no pytest or numpy: python3-pytest, python3-numpy)")
  else()
    add_test(NAME python_suite
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
    set_tests_properties(python_suite PROPERTIES LABELS python TIMEOUT 600
      ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;SUBDIV_BIN_DIR=${PROJECT_BINARY_DIR}/bin;SUBDIV_SHARED_DIR=${SUBDIV_SHARED_DIR}")
  endif()
endif()
