// One Monte Carlo run of a mission (docs/model.md §5): N_ep episodes of K steps with M UAVs on a
// grid world. Beliefs and positions reset every episode; Q-tables persist across episodes. All of a
// run's randomness comes from streams keyed by (seed, run, uav, purpose), so a run's result
// depends on nothing but (world, config, run).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <vector>

#include "drnsim/learning/cooperation.h"
#include "drnsim/mapping/occupancy_belief.h"
#include "drnsim/mission/mission_world.h"

namespace drnsim::mission {

/// What a run reports. Small enough to store per run for resume (runs/run_NNNNN.json).
struct RunResult {
  int run = 0;
  /// Per episode: the success step k̂ (1-based, docs/model.md §7), or −1 when the episode never met
  /// the arrival rule.
  std::vector<int> khat;
  /// Episodes (1-based) whose IS was recorded, and per recorded episode K values each:
  /// the mean over UAVs of the per-UAV IS, and the IS of the fused team map (eq. 28).
  std::vector<int> is_episodes;
  std::vector<double> is_mean_uav;  ///< [recorded episode][step]
  std::vector<double> is_team;      ///< [recorded episode][step]
  /// Several targets: per episode and target, the step at which it was found (−1: never),
  /// [episode][target]; and the assignment instants at which two UAVs shared a target.
  int num_targets = 1;
  std::vector<int> found_step;
  int64_t assign_instants = 0;
  int64_t shared_instants = 0;
  int64_t uav_steps = 0;
  int64_t obstacle_hits = 0;  ///< blocked moves penalised (docs/model.md §5)
  int64_t refused_moves = 0;  ///< moves refused because another UAV held the cell
  /// Per target: the episodes in which some UAV decoded its radio at least once (a found target
  /// counts as decoded); with cells_visited, what a run that fails says about why.
  std::vector<int> target_decoded_episodes;
  int64_t cells_visited = 0;  ///< distinct cells some UAV stood on, over all episodes
  // Flight mode only (docs/flight.md).
  int64_t physics_steps = 0;    ///< Bullet steps over all episodes
  int64_t flight_timeouts = 0;  ///< mission steps in which some UAV did not arrive in time
  int64_t wall_collisions = 0;  ///< contact events UAV–building (onsets, see FlightCollision)
  int64_t uav_collisions = 0;   ///< contact events UAV–UAV
  double max_impulse_ns = 0;    ///< largest contact impulse seen (N·s)
};

/// One collision of flight mode: the onset of a contact between a UAV and the building or
/// another UAV (the first physics step of a run of consecutive steps in which the pair carried
/// an impulse); its position and impulse are those of that first step's strongest point.
struct FlightCollision {
  int episode = 0;
  int step = 0;    ///< mission step (1-based)
  double t_s = 0;  ///< simulated time since the episode began (s)
  int uav = 0;
  int other = -1;  ///< the other UAV, or −1 for the building
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
  double impulse_ns = 0;
};

/// The full picture of a run's last episode and final tables (written for run 0).
struct RunArtifacts {
  std::vector<std::vector<grid::CellId>> trajectories;  ///< [uav][step 0..K] last episode
  std::vector<std::vector<double>> rewards;             ///< [uav][step 1..K] last episode
  /// Several targets: the task each UAV worked for at each step of the last episode (the
  /// assigned target, or num_targets when unassigned), [uav][step 1..K].
  std::vector<std::vector<int>> tasks;
  learning::TeamQTables q;                              ///< final Q-tables
  std::vector<std::vector<double>> belief_probability;  ///< [uav][cell] end of last episode
  std::vector<double> team_probability;                 ///< fused
  /// Every scan of the last episode, per UAV, for the OctoMap: (cell, heading, scan).
  struct Scan {
    grid::CellId cell;
    grid::Action heading;
    std::vector<double> range_m;
  };
  std::vector<std::vector<Scan>> scans;
  /// Flight mode: the last episode's poses at the physics rate (every
  /// config.flight_trajectory_every-th physics step, and every step's end), and when each
  /// mission step ended.
  struct FlightSample {
    double t_s = 0;  ///< since the episode began
    int uav = 0;
    Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
    double yaw_deg = 0;
  };
  std::vector<FlightSample> flight_samples;
  std::vector<double> flight_step_end_s;    ///< [step 1..K] time at which the step ended (s)
  std::vector<FlightCollision> collisions;  ///< every collision of the run, all episodes
};

/// Runs Monte Carlo run `run`. `artifacts` (optional) receives the last episode's details.
/// `on_episode` (optional) is called after every finished episode, for progress reports.
RunResult RunMission(const MissionWorld& world, const MissionConfig& config, int run,
                     RunArtifacts* artifacts = nullptr,
                     const std::function<void()>& on_episode = {});

}  // namespace drnsim::mission
