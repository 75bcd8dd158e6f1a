// What a Monte Carlo run says about itself beyond its SR table (docs/config.md, "What the run
// tells you"): per target how often it was found and decoded, how much of the reachable building
// the UAVs visited, warnings when a setting cannot succeed or failed for a reason the numbers
// show, and a final line a person can read. Used by `drnsim run` (stdout, stderr) and in
// summary.json.
#pragma once

#include <string>
#include <vector>

#include "drnsim/experiment/monte_carlo.h"
#include "drnsim/mission/mission_world.h"

namespace drnsim::experiment {

/// Per target, over every (run, episode): the fraction of episodes in which it was found (several
/// targets: found_step; one target: the episode met the arrival rule) and in which some UAV
/// decoded its radio at least once.
struct TargetOutcome {
  std::string name;
  double found_fraction = 0;
  double decoded_fraction = 0;
};

struct RunReport {
  std::vector<TargetOutcome> targets;
  int reachable_free_cells = 0;   ///< free cells in the regions of the flying UAVs' starts
  double mean_cells_visited = 0;  ///< per run, over all its episodes
  /// mean_cells_visited / reachable_free_cells.
  double visited_reachable_fraction = 0;
  double refused_fraction = 0;        ///< refused moves that stayed, per UAV-step
  int successful_episodes = 0;        ///< (run, episode) pairs that met the success rule
  int episodes = 0;                   ///< runs × episodes
  std::vector<std::string> warnings;  ///< one sentence each, no "warning:" prefix
};

/// Before the runs: warnings about a setting that cannot succeed — a target farther (in moves,
/// along open moves) from every flying UAV's start than K steps.
std::vector<std::string> PreRunWarnings(const mission::MissionWorld& world,
                                        const mission::MissionConfig& config);

/// After the runs: the report, with warnings when a target was never decoded in any episode,
/// when several targets were each found but never all in one episode, or when refused moves
/// took most UAV-steps.
RunReport MakeRunReport(const MonteCarloResult& mc, const mission::MissionWorld& world,
                        const mission::MissionConfig& config);

/// The lines printed after the SR table: one per target, coverage, and the k̂ line
/// ("mean k_hat 23.40 over 120 of 500 episodes", or "no episode ... k_hat undefined").
std::string RunReportText(const RunReport& report, const MonteCarloResult& mc);

}  // namespace drnsim::experiment
