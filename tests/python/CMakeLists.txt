# Python tests (pytest) of the package drnsim (docs/python.md), one CTest test per file, run
# with the interpreter the module was built for and PYTHONPATH = the build tree's module and
# docs/examples (the Q-learner example is under test). DRNSIM_CLI: the drnsim executable, for
# the test that compares drnsim.run with `drnsim run`.
#
# Sanitizer builds (DRNSIM_SANITIZE): the extension needs the ASan runtime loaded first, which
# an uninstrumented python3 cannot do without LD_PRELOAD; the tests are then run with
# LD_PRELOAD of GCC's libasan and libubsan and leak detection off (CPython keeps its arenas
# to the end), or skipped when the runtimes are not found.
set(_py_env "PYTHONPATH=${DRNSIM_PYTHON_DIR}:${PROJECT_SOURCE_DIR}/docs/examples"
            "DRNSIM_CLI=${PROJECT_BINARY_DIR}/drnsim" "PYTHONDONTWRITEBYTECODE=1"
            "DRNSIM_BUILD_DIR=${PROJECT_BINARY_DIR}"
            "DRNSIM_PYTHON_INSTALL_DIR=${DRNSIM_PYTHON_INSTALL_DIR}"
            "DRNSIM_INSTALL_DATADIR=${DRNSIM_INSTALL_DATADIR}")
set(_py_run ON)
if(DRNSIM_SANITIZE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE _asan OUTPUT_STRIP_TRAILING_WHITESPACE)
  execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libubsan.so
                  OUTPUT_VARIABLE _ubsan OUTPUT_STRIP_TRAILING_WHITESPACE)
  if(EXISTS "${_asan}" AND EXISTS "${_ubsan}")
    list(APPEND _py_env "LD_PRELOAD=${_asan}:${_ubsan}"
         "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
  else()
    message(STATUS "python tests skipped under DRNSIM_SANITIZE: no libasan/libubsan to preload")
    set(_py_run OFF)
  endif()
endif()

set(_py_tests api errors seeding episodes run threads install q_learning)
if(_py_run)
  foreach(t ${_py_tests})
    add_test(NAME python.${t}
             COMMAND ${DRNSIM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/test_${t}.py
             WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
    set_tests_properties(python.${t} PROPERTIES ENVIRONMENT "${_py_env};${DRNSIM_TEST_CACHE_ENV}" TIMEOUT 300
                         LABELS python)
  endforeach()
  # The Q-learner test trains 2 + 6 runs of 100 episodes in Python and runs the CLI twice.
  set_tests_properties(python.q_learning PROPERTIES TIMEOUT 600)
endif()
