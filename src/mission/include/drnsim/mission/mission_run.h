// The state of one Monte Carlo run and its step (docs/model.md §5–6): the one implementation of a
// mission step, used by RunMission (the UAVs' own Q-learners, the CLI) and by outside learners
// (the Python environment), in grid mode or flight mode (docs/flight.md).
//
// A step, in order (Fig. 2 of the paper, docs/model.md §5):
//   0. several targets: an assignment instant (random, max-RSSI or the UCB bandit, docs/model.md
//   §6; TaskAssignment, task_assignment.h);
//   1. actions: ε-greedy from the Q-tables (a blocked move costs −1 and the UAV selects again
//      among the open moves), or the outside learner's actions (a blocked move: the UAV stays
//      and its reward is the obstacle penalty);
//   2. moves: simultaneous, a move into a cell another UAV holds (or was granted) is refused;
//      with `held_cell: reselect` (default) and own learners the refused UAV selects again
//      among its open moves (grid mode: instantaneous; flight mode: the UAVs fly to the chosen
//      cell centres as rigid bodies, FlightStepper, flight_stepper.h);
//   3. sensing: RSSI of every unfound target, a radar scan and a belief update per UAV (grid
//      mode: cached at the cell centre and axis heading; flight mode: traced at the true pose);
//      rewards eqs. 9–13;
//   4. learning (own learners only): Q updates in UAV index order (terminal for a UAV that
//      starts hovering, or whose target was just found), then cooperation;
//   5. success (eqs. 24–25) and IS (eqs. 27–28) when recorded.
// A run's randomness comes only from streams keyed by (seed, run, uav, purpose), so the result
// depends on nothing but (world, config, run).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "drnsim/mission/mission.h"

namespace drnsim::mission {

class MissionRun {
 public:
  /// `artifacts` (optional) receives the last episode's details and the final tables.
  MissionRun(const MissionWorld& world, const MissionConfig& config, int run,
             RunArtifacts* artifacts = nullptr);
  ~MissionRun();
  MissionRun(const MissionRun&) = delete;
  MissionRun& operator=(const MissionRun&) = delete;

  /// Starts the next episode (1, 2, …, config.episodes): positions and beliefs reset, the
  /// Q-tables are kept (docs/model.md §5).
  void BeginEpisode();
  /// One step with the UAVs' own ε-greedy Q-learners (RunMission).
  void Step();
  /// One step with outside actions, one per UAV (0 right, 1 left, 2 up, 3 down; ignored for a
  /// hovering UAV). No Q update, no cooperation. Throws InputError naming the UAV when an
  /// action is out of range or the count differs from num_uavs().
  void Step(std::span<const int> actions);
  /// Closes the run (the last bandit play) and fills the artifacts. Call once, at the end.
  void Finish();

  int num_uavs() const;
  int num_targets() const;
  int episode() const;  ///< 1-based; 0 before the first BeginEpisode
  int step() const;     ///< steps taken in this episode
  bool episode_done() const;
  /// This episode's success step k̂ so far (−1: not yet).
  int khat() const;
  const RunResult& result() const;
  RunResult TakeResult();
  /// The team's Q-tables, writable: a test sets entries between steps to put the learners in a
  /// known state (a DC scheme's exchange and write tracking do not see such writes).
  learning::TeamQTables& q_tables();

  // What each UAV sees and earns after the last step (the Python environment's observations).
  grid::CellId cell(int uav) const;
  /// The true position (grid mode: the cell centre at the flight altitude).
  Eigen::Vector3d position_m(int uav) const;
  /// The radar heading (grid mode: the axis of the last move).
  double yaw_deg(int uav) const;
  /// The last range–angle matrix (J, num_beams × bins, row-major by beam).
  std::span<const double> range_angle_j(int uav) const;
  const sensing::ScanVector& scan(int uav) const;
  const mapping::OccupancyBelief& belief(int uav) const;
  double reward(int uav) const;
  bool hovering(int uav) const;
  /// The task the UAV worked for in the last step: the assigned target, or num_targets()
  /// when unassigned (several targets only).
  int task(int uav) const;
  /// The last RSSI measurement of `target` by `uav` (dBm) and whether it was decoded (a
  /// found target is no longer measured: its entries keep their last values).
  double rssi_dbm(int uav, int target) const;
  bool decoded(int uav, int target) const;
  /// Whether target t has been found in this episode.
  bool found(int target) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace drnsim::mission
