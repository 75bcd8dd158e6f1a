// `drnsim bench`: the headless benchmark suite — each figure with its unit and its ratio to
// a reference (a target, or a bare library loop measured in the same run).
#pragma once

#include <CLI/CLI.hpp>

namespace drnsim::cli {
void AddBenchCommand(CLI::App& app);
}  // namespace drnsim::cli
