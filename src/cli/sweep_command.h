// `drnsim sweep SWEEP.yaml --out DIR`: a parameter sweep — every point of a grid or zipped lists
// a Monte Carlo mission — on threads, or under `mpirun -n P` spread over the ranks
// (docs/scale-out.md).
#pragma once

#include <CLI/CLI.hpp>

namespace drnsim::cli {
void AddSweepCommand(CLI::App& app);
}  // namespace drnsim::cli
