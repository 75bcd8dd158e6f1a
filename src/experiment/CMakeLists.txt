# experiment: Monte Carlo runs in parallel, result files, resume, stop signals.
drnsim_add_module(experiment
  SOURCES monte_carlo.cc result_files.cc run_directory.cc stop.cc experiments.cc run_report.cc
  DEPS drnsim::mission
  PRIVATE_DEPS fmt::fmt TBB::tbb nlohmann_json::nlohmann_json)
