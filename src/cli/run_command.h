// `drnsim run`: a Monte Carlo mission on a scene, with result files.
#pragma once

#include <CLI/CLI.hpp>

namespace drnsim::cli {
void AddRunCommand(CLI::App& app);
}  // namespace drnsim::cli
