drnsim_add_test(experiment_test
  SOURCES experiments_test.cc result_dirs_test.cc run_report_test.cc
  DEPS drnsim::experiment nlohmann_json::nlohmann_json)
