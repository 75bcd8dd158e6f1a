drnsim_add_test(sweep_test
  SOURCES sweep_spec_test.cc sweep_run_test.cc sweep_resume_test.cc
  DEPS drnsim::sweep nlohmann_json::nlohmann_json)

# The sweep across MPI ranks on localhost (mpirun --oversubscribe -n 2 and -n 3): outputs
# byte-identical to one process, a killed rank resumed, SIGTERM to mpirun, a malformed file
# (docs/scale-out.md).
# The reference runs are fixtures the other modes compare with.
set(_sweep_mpi_script ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep_test.sh)
set(_sweep_mpi_work ${CMAKE_CURRENT_BINARY_DIR}/mpi)
# OpenMPI leaks by design (its own caches, freed by the OS at exit): no leak check under asan.
set(_sweep_mpi_env "ASAN_OPTIONS=detect_leaks=0:abort_on_error=1")
foreach(mode reference threads2 ranks2 ranks3 kill-reference kill-rank1 kill-rank0 term-mpirun bad)
  add_test(NAME sweep_mpi.${mode}
           COMMAND bash ${_sweep_mpi_script} ${mode} $<TARGET_FILE:drnsim> ${MPIEXEC_EXECUTABLE}
                   ${CMAKE_CURRENT_SOURCE_DIR}/data/tiny.yaml ${_sweep_mpi_work}
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(sweep_mpi.${mode} PROPERTIES TIMEOUT 120 ENVIRONMENT "${_sweep_mpi_env};${DRNSIM_TEST_CACHE_ENV}")
  if(mode STREQUAL "reference")
    set_tests_properties(sweep_mpi.${mode} PROPERTIES FIXTURES_SETUP sweep_mpi_reference)
  elseif(mode MATCHES "^(threads2|ranks2|ranks3)$")
    set_tests_properties(sweep_mpi.${mode} PROPERTIES FIXTURES_REQUIRED sweep_mpi_reference)
  elseif(mode STREQUAL "kill-reference")
    set_tests_properties(sweep_mpi.${mode} PROPERTIES FIXTURES_SETUP sweep_mpi_kill_reference)
  elseif(mode MATCHES "^(kill-rank|term-mpirun)")
    set_tests_properties(sweep_mpi.${mode} PROPERTIES FIXTURES_REQUIRED sweep_mpi_kill_reference)
  endif()
endforeach()
