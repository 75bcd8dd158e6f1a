// `drnsim scene info|grid`.
#pragma once

#include <CLI/CLI.hpp>

namespace drnsim::cli {
void AddSceneCommands(CLI::App& app);
}  // namespace drnsim::cli
