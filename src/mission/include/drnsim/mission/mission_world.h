// Everything a mission reads and never writes, built once per (scene, config) and shared by
// all Monte Carlo runs and threads (docs/architecture.md, "model vs state"): the grid model, the
// traversability cache (Bullet sweeps), the radar with its noiseless cache per (cell,
// heading), the LOS cache per (cell, target), the beam footprints per (cell, heading), the
// radio constants per target, and in flight mode the building's Bullet BVH that every run's
// FlightWorld flies in.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "drnsim/grid/grid_model.h"
#include "drnsim/grid/reachability.h"
#include "drnsim/grid/traversability.h"
#include "drnsim/mapping/beam_footprint.h"
#include "drnsim/mapping/mapping_params.h"
#include "drnsim/mission/mission_config.h"
#include "drnsim/physics/collision_world.h"
#include "drnsim/physics/flight.h"
#include "drnsim/sensing/los_cache.h"
#include "drnsim/sensing/radar_cache.h"
#include "drnsim/sensing/radio.h"
#include "drnsim/sensing/scan_sensor.h"

namespace drnsim::mission {

/// Everything a MissionWorld is built from besides the scene's grid model: the parts of a
/// MissionConfig that BuildMissionWorld reads. Two configs with equal world parameters share a
/// world; every world cache keys on all of it (the thread count only changes how fast a world
/// is built, never what it holds, so it is not part of it).
struct MissionWorldParams {
  Mode mode = Mode::kGrid;         ///< flight mode has no radar cache (scans at true poses)
  double radar_range_m = 7.5;      ///< sets T_f, hence the range bins and every cached scan
  bool radar_noise = true;         ///< false: the noiseless scans and belief marks are cached
  mapping::MappingParams mapping;  ///< footprints and cached marks depend on it
  bool free_range_from_radar = true;

  bool operator==(const MissionWorldParams&) const = default;
};

/// The world parameters of a config.
MissionWorldParams WorldParamsOf(const MissionConfig& config);

/// Whether a world built from `built` holds everything a run of `config` reads: the same mode,
/// radar range and mapping, and — for a noiseless run in grid mode — the cached noiseless scans
/// and marks (a noiseless world also serves a noisy run: it holds the same radar cache).
bool WorldServes(const MissionWorldParams& built, const MissionConfig& config);

/// How a world is built: none of it changes what the world holds, only how fast it is there
/// (docs/performance.md, "World build").
struct WorldBuildOptions {
  int threads = 0;  ///< 0 = all cores
  /// Lazy: each radar cache entry is traced on its first use (by a run's step); eager: all
  /// before BuildMissionWorld returns.
  sensing::RadarCacheFill radar_cache = sensing::RadarCacheFill::kLazy;
  /// Empty: no disk cache. Else the folder of the radar cache files (sensing/radar_cache_file.h):
  /// BuildMissionWorld fills the radar cache from the file of its content key, and
  /// SaveWorldCache writes back what the runs traced.
  std::filesystem::path disk_cache_dir;
  uint64_t disk_cache_max_bytes = uint64_t{2} << 30;  ///< bound of that folder (bytes)
  /// Progress of each build step over a second on stderr, and a one-line summary of a build
  /// over a second (docs/performance.md, "World build"). Off: silent (libraries, tests).
  bool progress = false;
};

/// WorldBuildOptions of a config (threads, radar_cache, disk_cache_max_gib); the disk cache
/// folder stays empty: only a command decides to use one (`drnsim run`: DefaultCacheDir()).
WorldBuildOptions BuildOptionsOf(const MissionConfig& config);

/// One timed step of a world build.
struct WorldBuildStep {
  std::string name;  ///< "traversability", "radar cache", …
  double wall_s = 0;
};

struct MissionWorld {
  /// What the world was built from: MissionRun demands WorldServes(params, its config).
  MissionWorldParams params;
  std::shared_ptr<const grid::GridModel> model;
  std::unique_ptr<const physics::CollisionWorld> collision;
  /// Flight mode only (null in grid mode): the building's BVH triangle mesh, built once here and
  /// shared read-only by every run's FlightWorld, on any thread (physics::FlightBuilding).
  std::unique_ptr<const physics::FlightBuilding> flight_building;
  std::unique_ptr<const grid::Traversability> traversability;
  /// Components of the free cells under traversability's open moves, with the scene's UAV
  /// starts (all of them) as the starts (docs/grid.md, "Reachability").
  grid::Reachability reachability;
  scene::RadarParams radar;  ///< the scene's, with the config's range
  std::unique_ptr<const sensing::RadarModel> radar_model;
  /// Grid mode only (null in flight mode, which traces every scan at the true pose).
  std::unique_ptr<const sensing::RadarCache> radar_cache;
  /// The sensing seam (sensing/scan_sensor.h): what a run measures with, here the radar of
  /// radar_model and radar_cache. A run reads scans through it alone.
  std::unique_ptr<const sensing::ScanSensor> sensor;
  sensing::ScanGeometry scan_geometry;  ///< sensor->geometry(): what mapping consumes
  std::unique_ptr<const sensing::LosCache> los;
  /// UAV–target links from any position (flight mode measures at the true pose).
  std::unique_ptr<const sensing::LinkTracer> links;
  std::vector<sensing::RadioConstants> radio;  ///< per target
  mapping::MappingParams mapping;              ///< with r_free resolved
  std::unique_ptr<const mapping::BeamFootprintCache> footprints;
  /// Noiseless radar only: the scan vector per (free cell slot, axis heading).
  std::vector<sensing::ScanVector> noiseless_scans;
  /// Noiseless radar only: the belief marks of that scan (OccupancyBelief::MarkScan) per (free
  /// cell slot, axis heading), flat, entry i in noiseless_marks[mark_offsets[i] ..
  /// mark_offsets[i + 1]): a deterministic scan always updates the same cells the same way.
  std::vector<int32_t> noiseless_marks;
  std::vector<uint32_t> mark_offsets;
  std::vector<int32_t> cell_slot;  ///< CellId → index among free cells, or −1
  double build_s = 0;              ///< wall time to build the world
  double build_cpu_s = 0;          ///< CPU time of the process (all threads) during the build
  std::vector<WorldBuildStep> build_steps;  ///< the steps over 10 ms, in order
  /// The radar cache on disk (grid mode with WorldBuildOptions::disk_cache_dir): the file of
  /// its content key, the entries filled from it at the build, and why a file there was
  /// refused (empty if none was, or none was found). Empty file: no disk cache.
  std::filesystem::path radar_cache_file;
  std::string radar_cache_key;
  uint64_t disk_cache_max_bytes = 0;
  size_t radar_cache_from_disk = 0;
  size_t radar_cache_traced_in_build = 0;  ///< the rest is traced by the runs (lazy)
  std::string radar_cache_file_problem;

  const grid::NavigationGrid& grid() const { return model->grid(); }
  std::span<const int32_t> NoiselessMarks(grid::CellId c, int heading) const {
    const size_t i =
        static_cast<size_t>(cell_slot[static_cast<size_t>(c)]) * 4 + static_cast<size_t>(heading);
    return {noiseless_marks.data() + mark_offsets[i], noiseless_marks.data() + mark_offsets[i + 1]};
  }
  const sensing::ScanVector& NoiselessScan(grid::CellId c, int heading) const {
    return noiseless_scans[static_cast<size_t>(cell_slot[static_cast<size_t>(c)]) * 4 +
                           static_cast<size_t>(heading)];
  }
};

/// The radar parameters of a config: the scene's, with T_f set from the radar range
/// (RR = c·T_f/2, docs/model.md §4).
scene::RadarParams RadarParamsFor(const scene::RadarParams& scene_radar, double range_m);

/// Throws InputError naming the scene file when the scene has fewer than `config.uavs` UAV
/// starts or no target.
void CheckSceneFitsConfig(const grid::GridModel& model, const MissionConfig& config);

/// Per region of world.reachability: 1 when one of the first `uavs` UAV starts (the flying UAVs)
/// lies in it.
std::vector<uint8_t> FlownRegions(const MissionWorld& world, int uavs);

/// Throws InputError naming the target's file, line and key when a target lies in a region that
/// none of the `config.uavs` flying UAVs' starts reaches (docs/grid.md, "Reachability"), unless
/// the scene's grid.unreachable_targets is `allow`.
void CheckTargetsReachable(const MissionWorld& world, const MissionConfig& config);

/// Makes a world's sensor once the rest of its sensing is built (radar_model, radar_cache): the
/// seam through which a program plugs in another ScanSensor (sensing/scan_sensor.h). Null = the
/// 140 GHz radar of docs/model.md §4 (RadarSensor). Configs and world caches (which key on
/// MissionWorldParams alone) always use the radar.
using SensorFactory =
    std::function<std::unique_ptr<const sensing::ScanSensor>(const MissionWorld& world)>;

/// Builds the world of `params` as `options` say (results do not depend on them), measuring
/// with the sensor of `make_sensor`.
std::shared_ptr<const MissionWorld> BuildMissionWorld(std::shared_ptr<const grid::GridModel> model,
                                                      const MissionWorldParams& params,
                                                      const WorldBuildOptions& options,
                                                      const SensorFactory& make_sensor = nullptr);
/// The same with WorldBuildOptions{threads} (lazy radar cache, no disk cache, silent).
std::shared_ptr<const MissionWorld> BuildMissionWorld(std::shared_ptr<const grid::GridModel> model,
                                                      const MissionWorldParams& params, int threads,
                                                      const SensorFactory& make_sensor = nullptr);

/// What SaveWorldCache did.
struct WorldCacheSave {
  bool saved = false;  ///< a file was written
  size_t entries = 0;  ///< entries it holds
  int evicted = 0;     ///< older cache files deleted to keep the folder under its bound
};
/// Writes the world's radar cache to its disk cache file when the runs traced entries that
/// the file lacks (first merging in what another process saved meanwhile), then evicts least
/// recently used files beyond the bound. Nothing without a disk cache. Throws
/// EnvironmentError when the OS refuses the write.
WorldCacheSave SaveWorldCache(const MissionWorld& world);

/// CheckSceneFitsConfig, then the world of WorldParamsOf(config) with BuildOptionsOf(config)
/// (no disk cache) or `options`, then CheckTargetsReachable.
std::shared_ptr<const MissionWorld> BuildMissionWorld(std::shared_ptr<const grid::GridModel> model,
                                                      const MissionConfig& config);
std::shared_ptr<const MissionWorld> BuildMissionWorld(std::shared_ptr<const grid::GridModel> model,
                                                      const MissionConfig& config,
                                                      const WorldBuildOptions& options);

}  // namespace drnsim::mission
