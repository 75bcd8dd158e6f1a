// The C++ side of drnsim.ParallelEnv (docs/python.md): one mission world built once, the
// mission::MissionRun whose Step(actions) is THE step (the one RunMission and the CLI use),
// and the copies of what the UAVs see into caller-owned buffers. Nothing here knows Python:
// the extension (module.cc) allocates the NumPy arrays and releases the GIL around Step and
// the copies; bench/bench_python_ref.cc times the same MissionRun without it.
//
// Runs and episodes (docs/python.md, "Seeding"): Reset(seed, run) with a seed or a run starts
// episode 1 of a fresh MissionRun keyed by (seed, run); Reset() without either starts the next
// episode of the current MissionRun, or episode 1 of run + 1 when the current one has had its
// config.episodes episodes.
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "drnsim/grid/grid_model.h"
#include "drnsim/mission/mission_config.h"
#include "drnsim/mission/mission_run.h"
#include "drnsim/mission/mission_world.h"

namespace drnsim::python {

class EnvCore {
 public:
  /// Builds the world (seconds in grid mode: the radar cache). `terminate_on_success`: the
  /// whole team is terminated at the episode's success step k̂ (otherwise episodes run K
  /// steps, as the CLI's do; a hovering UAV is terminated either way).
  EnvCore(std::shared_ptr<const grid::GridModel> model, mission::MissionConfig config,
          bool terminate_on_success);

  const mission::MissionConfig& config() const { return config_; }
  const mission::MissionWorld& world() const { return *world_; }
  std::shared_ptr<const mission::MissionWorld> shared_world() const { return world_; }
  const grid::NavigationGrid& grid() const { return world_->grid(); }
  bool terminate_on_success() const { return terminate_on_success_; }

  int num_uavs() const { return config_.uavs; }
  int num_targets() const { return static_cast<int>(world_->model->targets().size()); }
  int num_beams() const { return world_->radar.num_beams; }
  int num_bins() const;
  /// The seed of the current run (config.seed unless Reset named another), its index, the
  /// 1-based episode and the steps taken in it (0 before the first Reset).
  uint64_t seed() const { return seed_; }
  int run_index() const { return run_index_; }
  int episode() const { return run_ ? run_->episode() : 0; }
  int step() const { return run_ ? run_->step() : 0; }
  bool started() const { return run_ != nullptr; }
  const mission::MissionRun& mission() const;

  /// Starts an episode (see the file comment). `run` must be ≥ 0.
  void Reset(std::optional<uint64_t> seed, std::optional<int> run);
  /// One step with one action per UAV (0 right, 1 left, 2 up, 3 down; ignored for a hovering
  /// UAV): MissionRun::Step(actions). InputError (naming the UAV) for a bad action, before the
  /// first Reset, or after the episode's K steps.
  void Step(std::span<const int> actions);

  // What the UAVs see after the last Reset or Step, copied into caller-owned buffers.
  /// (x, y) of every UAV's cell: M × 2.
  void CopyCells(int64_t* out) const;
  /// M × 3 true positions (m).
  void CopyPositions(double* out) const;
  /// M radar headings (deg, counter-clockwise from +x).
  void CopyHeadings(double* out) const;
  /// M × beams × bins, the last range–angle matrix (J); zeros before the first scan of an
  /// episode (the UAVs do not scan at their starts).
  void CopyRangeAngle(double* out) const;
  /// M × height × width occupancy probabilities b_j, [uav][y][x] with row 0 at y = 0.
  /// Kept up to date incrementally (only the cells each scan updated are recomputed).
  void CopyBeliefs(double* out) const;
  /// The same, recomputed from every cell's log-odds (the reference for the incremental copy).
  void CopyBeliefsFull(double* out) const;
  /// M × T last RSSI (dBm) and decoded flags; before a UAV's first measurement of an episode
  /// the RSSI is the radio noise floor (scene radio.noise_dbm) and the flag is false.
  void CopyRssi(double* out) const;
  void CopyDecoded(bool* out) const;
  /// M × 4: 1 where the move from the UAV's cell is open (not blocked by geometry or the
  /// grid's edge, grid/traversability.h).
  void CopyActionMasks(int8_t* out) const;
  /// Per UAV after a Step: reward (eqs. 9–13; the obstacle penalty for a blocked move),
  /// whether the UAV changed cell, hovering, its task, and the PettingZoo flags.
  void CopyRewards(double* out) const;
  void CopyMoved(bool* out) const;
  void CopyHovering(bool* out) const;
  void CopyTasks(int64_t* out) const;
  /// T flags: target found in this episode.
  void CopyFound(bool* out) const;
  /// terminated: hovering, or (terminate_on_success) the episode's success; truncated: not
  /// terminated and the episode's K steps are done.
  void CopyTerminated(bool* out) const;
  void CopyTruncated(bool* out) const;
  int khat() const { return run_ ? run_->khat() : -1; }

 private:
  void NewRun(uint64_t seed, int run);
  void RefreshBeliefs(bool full);

  std::shared_ptr<const mission::MissionWorld> world_;
  mission::MissionConfig config_;      // the run's config; seed_ replaces config.seed
  mission::MissionConfig run_config_;  // what run_ references (seed = seed_)
  bool terminate_on_success_ = true;
  uint64_t seed_ = 0;
  int run_index_ = -1;
  std::unique_ptr<mission::MissionRun> run_;
  bool scanned_ = false;                   // a step has been taken in this episode
  std::vector<std::vector<double>> prob_;  // [uav][cell] incremental belief probabilities
  std::vector<grid::CellId> before_;       // cells before the last step
  std::vector<uint8_t> moved_;
};

}  // namespace drnsim::python
