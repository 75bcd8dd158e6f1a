// The files `drnsim run` writes (docs/config.md, "outputs"): config.yaml, sr.csv, is.csv,
// summary.json, and for run 0 the last episode's trajectories and radar scans (NPY), the final
// Q-tables (NPY) and the beliefs (ROS map PGM + YAML, PNG, OctoMap .bt). Every file is written
// atomically. sr.csv, is.csv and summary.json are rewritten from the records at the end of
// every run or resume; run 0's artifacts are listed with their checksums in its record, so that
// a resume can tell a damaged one and recompute run 0.
#pragma once

#include <string>

#include "drnsim/experiment/monte_carlo.h"
#include "drnsim/mission/mission.h"

namespace drnsim::experiment {

/// Writes run 0's artifacts (trajectories, scans, flight files, Q-tables, beliefs, OctoMaps)
/// and returns their checksums, for run 0's record.
ArtifactSums WriteRunArtifacts(const std::string& dir, const mission::MissionWorld& world,
                               const mission::MissionConfig& config,
                               const mission::RunArtifacts& a);

/// Whether every file of `sums` is in `dir` with that checksum (a resume recomputes run 0
/// otherwise).
bool ArtifactsIntact(const std::string& dir, const ArtifactSums& sums);

void WriteMonteCarloOutputs(const std::string& dir, const mission::MissionWorld& world,
                            const mission::MissionConfig& config, const MonteCarloResult& mc,
                            const std::string& scene_name);

/// The world's build for the final line of `drnsim run`: "world built in 2.1 s (3.9 s CPU);
/// radar cache 1,234 of 5,678 entries traced (1,200 during the runs), 4,444 from disk".
std::string WorldBuildLine(const mission::MissionWorld& world);

/// The SR table printed by `drnsim run` (selected episodes, both readings with 95 % CI).
std::string SrTable(const MonteCarloResult& mc, const mission::MissionConfig& config);

}  // namespace drnsim::experiment
