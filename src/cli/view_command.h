// `drnsim view`: a run directory → a static replay site to open in a browser (docs/viewer.md).
#pragma once

#include <CLI/CLI.hpp>

namespace drnsim::cli {
void AddViewCommand(CLI::App& app);
}  // namespace drnsim::cli
