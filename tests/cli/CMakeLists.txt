drnsim_add_test(cli_test
  SOURCES cli_test.cc resume_test.cc
  DEPS nlohmann_json::nlohmann_json fmt::fmt)
target_compile_definitions(cli_test PRIVATE DRNSIM_EXE="$<TARGET_FILE:drnsim>")
add_dependencies(cli_test drnsim)
# Bad input and environment failures through the executable (exit codes 2 and 3).
drnsim_add_test(cli_strict_test
  SOURCES strict_input_test.cc
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(cli_strict_test PRIVATE DRNSIM_EXE="$<TARGET_FILE:drnsim>")
add_dependencies(cli_strict_test drnsim)
# The mutation test (tests/cli/mutation_test.cc): one CTest test (not one per gtest case) with
# its own label and time limit; it runs two mutants at a time (PROCESSORS 2).
add_executable(cli_mutation_test mutation_test.cc)
target_link_libraries(cli_mutation_test PRIVATE drnsim::core fmt::fmt drnsim_test_support
                      GTest::gtest_main drnsim_warnings)
target_compile_definitions(cli_mutation_test PRIVATE DRNSIM_EXE="$<TARGET_FILE:drnsim>")
add_dependencies(cli_mutation_test drnsim)
add_test(NAME cli_mutation_test COMMAND cli_mutation_test WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_property(TEST cli_mutation_test APPEND PROPERTY ENVIRONMENT "${DRNSIM_TEST_CACHE_ENV}")
set_tests_properties(cli_mutation_test PROPERTIES LABELS "mutation" TIMEOUT 900 PROCESSORS 2)
# The shipped SDF scene end to end (scene info, a short run) and a bad SDF world (exit 2).
drnsim_add_test(cli_sdf_test
  SOURCES sdf_cli_test.cc
  DEPS nlohmann_json::nlohmann_json)
target_compile_definitions(cli_sdf_test PRIVATE DRNSIM_EXE="$<TARGET_FILE:drnsim>")
add_dependencies(cli_sdf_test drnsim)
