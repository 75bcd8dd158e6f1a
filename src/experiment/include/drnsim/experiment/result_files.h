// The files `drnsim run` writes (docs/config.md, "outputs"): config.yaml, sr.csv, is.csv,
// summary.json, and for run 0 the last episode's trajectories and radar scans (NPY), the final
// Q-tables (NPY) and the beliefs (ROS map PGM + YAML, PNG, OctoMap .bt). Every file is written
// atomically.
#pragma once

#include <string>

#include "drnsim/experiment/monte_carlo.h"
#include "drnsim/mission/mission.h"

namespace drnsim::experiment {

void WriteRunArtifacts(const std::string& dir, const mission::MissionWorld& world,
                       const mission::MissionConfig& config, const mission::RunArtifacts& a);

void WriteMonteCarloOutputs(const std::string& dir, const mission::MissionWorld& world,
                            const mission::MissionConfig& config, const MonteCarloResult& mc,
                            const std::string& scene_name);

/// The SR table printed by `drnsim run` (selected episodes, both readings with 95 % CI).
std::string SrTable(const MonteCarloResult& mc, const mission::MissionConfig& config);

}  // namespace drnsim::experiment
