// The settings of a mission (docs/model.md §5–7): how many runs, episodes, steps and UAVs, the
// cooperation scheme, rewards, arrival rule, radar range and noise. Read from a YAML config
// (docs/config.md) plus `--set key=value` overrides, strictly: unknown keys and bad values are
// InputErrors naming the file or the override, the key and what was expected.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "drnsim/core/params.h"
#include "drnsim/learning/bandit.h"
#include "drnsim/learning/cooperation.h"
#include "drnsim/learning/epsilon.h"
#include "drnsim/learning/q_learning.h"
#include "drnsim/learning/reward.h"
#include "drnsim/mapping/mapping_params.h"
#include "drnsim/sensing/radar_cache.h"
#include "drnsim/sensing/radio.h"

namespace drnsim::mission {

/// Arrival rule for one target (docs/model.md §5).
enum class Arrival {
  kContinue,  ///< literal eq. 25: all UAVs keep moving; success = first step all see SNR ≥ ζ
  kHover,     ///< a UAV at SNR ≥ ζ hovers (terminal); success = step the last one arrives
};

/// What a UAV does when its chosen move is refused because another UAV holds the cell or was
/// granted it (docs/model.md §5.5).
enum class HeldCell {
  kReselect,  ///< selects again, by the same policy, among its open moves (no penalty)
  kStay,      ///< stays (the literal rule: the move is refused, nothing else)
};

/// The Q update of a UAV whose assigned target has just been found (several targets,
/// docs/model.md §6.1).
enum class FoundTargetUpdate {
  kTerminal,   ///< that task's episode ended: Q ← Q + α(r − Q)
  kBootstrap,  ///< eq. 8 as for any step, bootstrapping on max_a Q(s′, a) of the task
};

/// How UAVs move and sense (docs/flight.md): on the grid (cached sensing at cell centres and
/// axis headings) or as Bullet rigid bodies sensing at their true poses.
enum class Mode { kGrid, kFlight };

/// Task assignment with several targets (docs/model.md §6).
enum class Assignment { kMab, kMaxRssi, kRandom };

/// Which episodes record IS per step (IS costs a distance transform per UAV and step).
enum class IsEpisodes { kFirstTwoAndLast, kAll, kNone };

/// The config's names of the enums above (docs/config.md).
inline constexpr params::Name<Arrival> kArrivalNames[] = {
    {Arrival::kContinue, "continue"},
    {Arrival::kHover, "hover"},
};
inline constexpr params::Name<HeldCell> kHeldCellNames[] = {
    {HeldCell::kReselect, "reselect"},
    {HeldCell::kStay, "stay"},
};
inline constexpr params::Name<FoundTargetUpdate> kFoundTargetUpdateNames[] = {
    {FoundTargetUpdate::kTerminal, "terminal"},
    {FoundTargetUpdate::kBootstrap, "bootstrap"},
};
inline constexpr params::Name<Mode> kModeNames[] = {
    {Mode::kGrid, "grid"},
    {Mode::kFlight, "flight"},
};
inline constexpr params::Name<Assignment> kAssignmentNames[] = {
    {Assignment::kMab, "mab"},
    {Assignment::kMaxRssi, "max_rssi"},
    {Assignment::kRandom, "random"},
};
inline constexpr params::Name<IsEpisodes> kIsEpisodesNames[] = {
    {IsEpisodes::kFirstTwoAndLast, "first_two_and_last"},
    {IsEpisodes::kAll, "all"},
    {IsEpisodes::kNone, "none"},
};

/// Largest radar range a config may ask for (m): 667 range bins at W = 1 GHz (the cached scans
/// of grid mode hold 8 bytes per bin, beam, heading and free cell).
inline constexpr double kMaxRadarRange_m = 100.0;

/// The most worker threads a command accepts (config key `threads`, option --threads): far
/// above any host's cores, far below what the thread pool (TBB) cannot create.
inline constexpr int kMaxThreads = 1024;

/// When the world's radar cache is traced (docs/performance.md, "World build"): each entry on
/// its first use, or all of them before the runs. Results never depend on it.
inline constexpr params::Name<sensing::RadarCacheFill> kRadarCacheFillNames[] = {
    {sensing::RadarCacheFill::kLazy, "lazy"},
    {sensing::RadarCacheFill::kEager, "eager"},
};

/// Default bound of the on-disk cache folder (GiB; config key disk_cache_max_gib).
inline constexpr double kDefaultDiskCacheMaxGib = 2.0;

struct MissionConfig {
  std::string scene;   ///< the scene a config names (optional; the CLI argument wins)
  int mc_runs = 50;    ///< N_MC (docs/model.md §7)
  int episodes = 100;  ///< N_ep (Table II)
  int steps = 150;     ///< K (Table II)
  int uavs = 2;        ///< M: the first M starts of the scene
  uint64_t seed = 1;   ///< run r draws only from streams keyed by (seed, r, ...)
  int threads = 0;     ///< 0 = all cores, at most kMaxThreads (results do not depend on it)
  /// How the world's radar cache fills, and whether `drnsim run` keeps it on disk across runs
  /// (bounded by disk_cache_max_gib, least recently used files evicted). None of the three
  /// changes a result, so config.yaml holds none of them (docs/performance.md, "World build").
  sensing::RadarCacheFill radar_cache = sensing::RadarCacheFill::kLazy;
  bool disk_cache = true;
  double disk_cache_max_gib = kDefaultDiskCacheMaxGib;
  Mode mode = Mode::kGrid;
  /// Flight mode: write every n-th physics step of the last episode's trajectory (1 = the
  /// physics rate).
  int flight_trajectory_every = 1;

  learning::CooperationParams cooperation{learning::CooperationScheme::kCentralized};
  learning::QLearningParams q;    ///< α = 0.99, γ = 0.9 (docs/model.md §5)
  learning::RewardParams reward;  ///< η = 1, ξ1 = ξ2 = 0.3
  Arrival arrival = Arrival::kContinue;
  HeldCell held_cell = HeldCell::kReselect;  ///< a move refused by another UAV (§5.5)
  sensing::DetectionRewardMode detection_reward = sensing::DetectionRewardMode::kDb;

  double radar_range_m = 7.5;  ///< RR = c·T_f/2: 7.5 m (T_f = 50 ns) or 3.75 m (25 ns)
  bool radar_noise = true;     ///< false: noiseless radar (deterministic scans, cached maps)
  /// free_range_m is derived from the radar unless set. The occupied band sits half a cell
  /// behind the return [choice, docs/mapping.md]: the return's range is a bin centre just in
  /// front of the wall face; 0 is the literal reading, which marks the free cell in front.
  mapping::MappingParams mapping{.hit_offset_cells = 0.5};
  bool free_range_from_radar = true;

  IsEpisodes is_episodes = IsEpisodes::kFirstTwoAndLast;

  // Several targets (docs/model.md §6); ignored with one target.
  Assignment assignment = Assignment::kMab;
  int assign_every = 20;    ///< steps between assignment instants (k = 1, 21, 41, …)
  int assign_until = 0;     ///< last step that may be an instant; 0 = K/2
  learning::UcbParams mab;  ///< mab.play, mab.persist, mab.tau, mab.exploration
  /// The update of a UAV whose target was found in the step (§6.1).
  FoundTargetUpdate found_target_update = FoundTargetUpdate::kTerminal;

  /// The last step that may be an assignment instant.
  int AssignUntil() const { return assign_until > 0 ? assign_until : steps / 2; }

  /// The ε schedule of Table II for this N_ep and K.
  learning::EpsilonSchedule Epsilon() const {
    learning::EpsilonSchedule s;
    s.num_episodes = episodes;
    s.steps_per_episode = steps;
    return s;
  }
};

/// Every key of a mission config (docs/config.md), pointing into `c`: the one list the reader,
/// the writer (MissionConfigYaml), the Python dict and the docs' key table are made from.
std::vector<params::Field> Fields(MissionConfig& c);

/// Reads a config file (empty path = defaults) and applies `overrides` ("key=value", dotted
/// keys for nested settings, e.g. "radar.range_m=3.75"), then validates. An error names the
/// file and line of the key, or the override that set it ("--set radar.range_m=abc: key
/// 'radar.range_m': got 'abc', expected a finite number").
MissionConfig LoadMissionConfig(const std::string& path, const std::vector<std::string>& overrides);

/// The fully resolved config as YAML (every key, with the version and seed), for config.yaml.
std::string MissionConfigYaml(const MissionConfig& c, const std::string& scene);

const char* ToString(Arrival a);
const char* ToString(Mode m);
const char* ToString(HeldCell h);
const char* ToString(FoundTargetUpdate u);
const char* ToString(IsEpisodes e);
const char* ToString(Assignment a);

}  // namespace drnsim::mission
