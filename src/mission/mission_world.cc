#include "drnsim/mission/mission_world.h"

#include <fmt/format.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

#include "drnsim/core/error.h"
#include "drnsim/mapping/occupancy_belief.h"
#include "drnsim/sensing/radar_cache_file.h"
#include "drnsim/sensing/radar_sensor.h"
#include "drnsim/sensing/radar_wall.h"

namespace drnsim::mission {
namespace {

double ProcessCpuS() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// The build's steps, timed; with progress on, a step still running after a second shows a
// line on a terminal, refreshed four times a second ("drnsim: building radar cache: 40 %"),
// and erased when it ends; the build's one-line summary follows if it took over a second,
// terminal or not (docs/performance.md, "World build").
class BuildSteps {
 public:
  BuildSteps(bool progress, std::vector<WorldBuildStep>& steps)
      : progress_(progress), tty_(progress && isatty(STDERR_FILENO)), steps_(steps) {}

  /// Runs `fn` as step `name`; `fraction` (optional) says how much of it is done.
  template <class F>
  void Run(const char* name, F&& fn, std::function<double()> fraction = {}) {
    const auto t0 = std::chrono::steady_clock::now();
    std::thread monitor;
    bool shown = false;
    if (tty_) {
      done_ = false;
      monitor = std::thread([&] {
        std::unique_lock lock(mutex_);
        while (!cv_.wait_for(lock, std::chrono::milliseconds(250), [&] { return done_; })) {
          const double s =
              std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
          if (s < 1.0) continue;
          if (fraction)
            std::fprintf(stderr, "\rdrnsim: building %s: %.0f %% (%.0f s)\033[K", name,
                         100.0 * std::clamp(fraction(), 0.0, 1.0), s);
          else
            std::fprintf(stderr, "\rdrnsim: building %s (%.0f s)\033[K", name, s);
          std::fflush(stderr);
          shown = true;
        }
      });
    }
    auto stop = [&] {
      if (!monitor.joinable()) return;
      {
        std::lock_guard lock(mutex_);
        done_ = true;
      }
      cv_.notify_all();
      monitor.join();
      if (shown) std::fprintf(stderr, "\r\033[K");
    };
    try {
      fn();
    } catch (...) {
      stop();
      throw;
    }
    stop();
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (s >= 0.01) steps_.push_back({name, s});
  }

  void Summary(const MissionWorld& w) const {
    if (!progress_ || w.build_s < 1.0) return;
    std::string parts;
    for (const auto& st : steps_)
      if (st.wall_s >= 0.05)  // the steps worth naming
        parts += fmt::format("{}{} {:.1f} s", parts.empty() ? "" : ", ", st.name, st.wall_s);
    std::fprintf(stderr, "drnsim: world built in %.1f s (%.1f s CPU%s%s)\n", w.build_s,
                 w.build_cpu_s, parts.empty() ? "" : "; ", parts.c_str());
  }

 private:
  bool progress_, tty_;
  std::vector<WorldBuildStep>& steps_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool done_ = false;
};

}  // namespace

WorldBuildOptions BuildOptionsOf(const MissionConfig& config) {
  WorldBuildOptions o;
  o.threads = config.threads;
  o.radar_cache = config.radar_cache;
  o.disk_cache_max_bytes =
      static_cast<uint64_t>(config.disk_cache_max_gib * static_cast<double>(uint64_t{1} << 30));
  return o;
}

scene::RadarParams RadarParamsFor(const scene::RadarParams& scene_radar, double range_m) {
  scene::RadarParams p = scene_radar;
  p.frame_s = 2.0 * range_m / sensing::kSpeedOfLight_mps;
  return p;
}

MissionWorldParams WorldParamsOf(const MissionConfig& config) {
  MissionWorldParams p;
  p.mode = config.mode;
  p.radar_range_m = config.radar_range_m;
  p.radar_noise = config.radar_noise;
  p.mapping = config.mapping;
  p.free_range_from_radar = config.free_range_from_radar;
  return p;
}

bool WorldServes(const MissionWorldParams& built, const MissionConfig& config) {
  MissionWorldParams wanted = WorldParamsOf(config);
  if (config.radar_noise) wanted.radar_noise = built.radar_noise;  // either world serves it
  return built == wanted;
}

void CheckSceneFitsConfig(const grid::GridModel& model, const MissionConfig& config) {
  const auto& spec = model.spec();
  if (static_cast<int>(model.uav_starts().size()) < config.uavs)
    ThrowInputError(spec.file, 0, "uavs",
                    fmt::format("{} UAV starts for a mission with uavs = {}",
                                model.uav_starts().size(), config.uavs),
                    fmt::format("at least {} entries in the scene's uavs list", config.uavs));
  if (model.targets().empty())
    ThrowInputError(spec.file, 0, "targets", "no targets", "at least one target");
}

std::vector<uint8_t> FlownRegions(const MissionWorld& world, int uavs) {
  const auto& starts = world.model->uav_starts();
  const auto& r = world.reachability;
  std::vector<uint8_t> flown(r.component_size.size(), 0);
  for (size_t i = 0; i < starts.size() && i < static_cast<size_t>(uavs); ++i)
    flown[static_cast<size_t>(r.component[static_cast<size_t>(starts[i].cell)])] = 1;
  return flown;
}

void CheckTargetsReachable(const MissionWorld& world, const MissionConfig& config) {
  const auto& model = *world.model;
  const auto& spec = model.spec();
  if (spec.grid.unreachable_targets == scene::UnreachableTargets::kAllow) return;
  const auto& g = model.grid();
  const auto& r = world.reachability;
  const size_t flying = std::min(model.uav_starts().size(), static_cast<size_t>(config.uavs));
  // The regions the flying UAVs start in, and their free cells (for the message).
  const std::vector<uint8_t> flown = FlownRegions(world, config.uavs);
  int flown_cells = 0;
  for (size_t k = 0; k < flown.size(); ++k) flown_cells += flown[k] ? r.component_size[k] : 0;
  for (size_t t = 0; t < model.targets().size(); ++t) {
    const auto& target = model.targets()[t];
    const auto k = static_cast<size_t>(r.component[static_cast<size_t>(target.cell)]);
    if (flown[k]) continue;
    const Eigen::Vector2i c = g.Coords(target.cell);
    const auto& ref = spec.targets[t].at.ref;
    ThrowInputError(
        ref.file, ref.line, ref.key,
        fmt::format("target '{}' in cell [{}, {}], in a region of {} free cells that none of the "
                    "{} flying UAVs' starts reaches (they reach {} of the grid's {} free cells)",
                    target.name, c.x(), c.y(), r.component_size[k], flying, flown_cells,
                    g.free_cells().size()),
        "a target in a cell a UAV can fly to (`drnsim scene info` lists the regions), or "
        "grid.unreachable_targets: allow in the scene");
  }
}

std::shared_ptr<const MissionWorld> BuildMissionWorld(std::shared_ptr<const grid::GridModel> model,
                                                      const MissionConfig& config) {
  return BuildMissionWorld(std::move(model), config, BuildOptionsOf(config));
}

std::shared_ptr<const MissionWorld> BuildMissionWorld(std::shared_ptr<const grid::GridModel> model,
                                                      const MissionConfig& config,
                                                      const WorldBuildOptions& options) {
  CheckSceneFitsConfig(*model, config);
  auto world = BuildMissionWorld(std::move(model), WorldParamsOf(config), options);
  CheckTargetsReachable(*world, config);
  return world;
}

std::shared_ptr<const MissionWorld> BuildMissionWorld(std::shared_ptr<const grid::GridModel> model,
                                                      const MissionWorldParams& params, int threads,
                                                      const SensorFactory& make_sensor) {
  WorldBuildOptions options;
  options.threads = threads;
  return BuildMissionWorld(std::move(model), params, options, make_sensor);
}

std::shared_ptr<const MissionWorld> BuildMissionWorld(std::shared_ptr<const grid::GridModel> model,
                                                      const MissionWorldParams& params,
                                                      const WorldBuildOptions& options,
                                                      const SensorFactory& make_sensor) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = ProcessCpuS();
  const int threads = options.threads;
  const auto& spec = model->spec();
  auto w = std::make_shared<MissionWorld>();
  w->params = params;
  w->model = model;
  const auto& g = model->grid();
  const scene::RadarParams radar = RadarParamsFor(spec.radar, params.radar_range_m);
  // The config's range and the scene's bandwidth together size every cached scan: bound the
  // bins before anything is allocated from them.
  if (const double bins = radar.frame_s * radar.bandwidth_hz;
      !(bins >= 0.5 && bins < scene::kMaxRangeBins + 0.5))
    ThrowInputError(
        spec.file, 0, "radar.bandwidth_hz",
        fmt::format("{} Hz, which with the config's radar.range_m = {} m makes {} "
                    "range bins",
                    radar.bandwidth_hz, params.radar_range_m, std::lround(bins)),
        fmt::format("1 to {} range bins (2 · range_m · bandwidth_hz / c)", scene::kMaxRangeBins));
  // Beam footprints are precomputed on a lattice of (2 · range / Δ)² cells per heading, and
  // grid mode caches every scan (free cells × 4 headings × beams × bins, 8 bytes each): bound
  // both by the grid's cell size before they are allocated.
  {
    constexpr double kMaxRangeInCells = 1000;
    constexpr double kMaxRadarCacheBytes = 8.0 * (uint64_t{1} << 30);
    const auto& grid_ref = spec.grid.ref;
    if (params.radar_range_m / g.cell_m() > kMaxRangeInCells)
      ThrowInputError(
          grid_ref.file, grid_ref.line, "grid.cell_m",
          fmt::format("{} m, {} cells along the config's radar.range_m = {} m", g.cell_m(),
                      params.radar_range_m / g.cell_m(), params.radar_range_m),
          fmt::format("cells of at least radar.range_m / {} = {} m", kMaxRangeInCells,
                      params.radar_range_m / kMaxRangeInCells));
    const long bins = std::lround(radar.frame_s * radar.bandwidth_hz);
    const double cache_bytes = static_cast<double>(g.free_cells().size()) * 4 * radar.num_beams *
                               static_cast<double>(bins) * sizeof(double);
    if (params.mode == Mode::kGrid && cache_bytes > kMaxRadarCacheBytes)
      ThrowInputError(grid_ref.file, grid_ref.line, "grid.cell_m",
                      fmt::format("{} m, which makes {} free cells: {:.1f} GiB of cached scans "
                                  "(4 headings x {} beams x {} range bins per free cell)",
                                  g.cell_m(), g.free_cells().size(), cache_bytes / (1 << 30),
                                  radar.num_beams, bins),
                      "at most 8 GiB of cached scans (a coarser grid, fewer radar.num_beams or "
                      "a shorter radar.range_m)");
  }
  BuildSteps steps(options.progress, w->build_steps);
  steps.Run("collision world",
            [&] { w->collision = std::make_unique<physics::CollisionWorld>(model->soup()); });
  steps.Run("traversability", [&] {
    w->traversability = std::make_unique<grid::Traversability>(g, *w->collision, spec.uav_radius_m);
    std::vector<grid::CellId> starts;
    for (const auto& u : model->uav_starts()) starts.push_back(u.cell);
    w->reachability = grid::ComputeReachability(g, *w->traversability, starts);
  });
  if (params.mode == Mode::kFlight)
    steps.Run("flight building", [&] {
      w->flight_building = std::make_unique<physics::FlightBuilding>(model->soup());
    });

  w->radar = radar;
  auto fan = std::make_shared<const sensing::RadarFan>(w->radar);
  w->radar_model = std::make_unique<sensing::RadarModel>(
      fan, model->rays(), sensing::ReflectivityByMaterial(spec, model->soup()), [&] {
        std::vector<scene::PointScatterer> s(spec.scatterers.begin(), spec.scatterers.end());
        return s;
      }());
  const bool grid_mode = params.mode == Mode::kGrid;
  if (grid_mode) {
    // docs/performance.md, "World build": the entries from the disk cache first, then (eager)
    // the rest traced, or (lazy) each traced on its first use.
    auto cache = std::make_unique<sensing::RadarCache>(
        sensing::RadarCache::Build(*w->radar_model, g, threads, sensing::RadarCacheFill::kLazy));
    if (!options.disk_cache_dir.empty()) {
      steps.Run("radar cache from disk", [&] {
        w->radar_cache_key = sensing::RadarCacheKey(model->soup(), *cache);
        w->radar_cache_file =
            sensing::RadarCacheFilePath(options.disk_cache_dir, w->radar_cache_key);
        w->disk_cache_max_bytes = options.disk_cache_max_bytes;
        const sensing::RadarCacheLoad load =
            sensing::LoadRadarCacheFile(*cache, w->radar_cache_key, w->radar_cache_file);
        w->radar_cache_from_disk = load.filled;
        w->radar_cache_file_problem = load.problem;
        if (!load.problem.empty())
          std::fprintf(stderr, "drnsim: warning: %s: %s; ignored, it will be rewritten\n",
                       w->radar_cache_file.c_str(), load.problem.c_str());
      });
    }
    // A noiseless world measures every lattice pose below, so it needs every entry: traced
    // here in parallel rather than one by one there.
    if (options.radar_cache == sensing::RadarCacheFill::kEager || !params.radar_noise) {
      const sensing::RadarCache& c = *cache;
      const double to_trace =
          static_cast<double>(c.num_entries() - static_cast<size_t>(c.num_filled()));
      steps.Run(
          "radar cache", [&] { c.TraceAll(threads); },
          [&] { return to_trace > 0 ? static_cast<double>(c.num_traced()) / to_trace : 1.0; });
    }
    w->radar_cache_traced_in_build = static_cast<size_t>(cache->num_traced());
    w->radar_cache = std::move(cache);
  }
  if (make_sensor)
    w->sensor = make_sensor(*w);
  else
    w->sensor = std::make_unique<sensing::RadarSensor>(*w->radar_model, w->radar_cache.get());
  DRNSIM_DEMAND(w->sensor != nullptr);
  w->scan_geometry = w->sensor->geometry();
  steps.Run("LOS cache", [&] {
    w->los = std::make_unique<sensing::LosCache>(sensing::LosCache::Build(*model));
  });
  w->links = std::make_unique<sensing::LinkTracer>(*model);
  for (const auto& t : model->targets())
    w->radio.push_back(sensing::ComputeRadioConstants(spec.radio, g.cell_m(), t.power_dbm));

  w->mapping = params.mapping;
  if (params.free_range_from_radar)
    w->mapping.free_range_m = sensing::FreeRangeM(*fan, spec.Material("default").reflectivity);
  steps.Run("footprints", [&] {
    w->footprints = std::make_unique<mapping::BeamFootprintCache>(g, w->scan_geometry, w->mapping);
  });

  w->cell_slot.assign(static_cast<size_t>(g.num_cells()), -1);
  for (size_t i = 0; i < g.free_cells().size(); ++i)
    w->cell_slot[static_cast<size_t>(g.free_cells()[i])] = static_cast<int32_t>(i);
  if (grid_mode && !params.radar_noise)
    steps.Run("noiseless scans and marks", [&] {
      // The noiseless measurement is a pure function of the pose (ScanSensor::Measure), so its
      // scan at every lattice pose is measured once here.
      w->noiseless_scans.resize(g.free_cells().size() * 4);
      const auto state = w->sensor->NewState();
      for (size_t i = 0; i < g.free_cells().size(); ++i)
        for (int h = 0; h < 4; ++h) {
          w->sensor->Measure(sensing::SensorPose::Lattice(g, g.free_cells()[i], h), nullptr,
                             *state);
          w->noiseless_scans[i * 4 + static_cast<size_t>(h)] = state->scan;
        }
      // Their belief marks: the map update of grid mode's noiseless step, cached.
      mapping::OccupancyBelief scratch(g, w->scan_geometry, w->mapping);
      std::array<grid::Action, 4> action_of_heading{};
      for (int a = 0; a < grid::kNumActions; ++a)
        action_of_heading[static_cast<size_t>(sensing::AxisHeadingOfAction(
            static_cast<grid::Action>(a)))] = static_cast<grid::Action>(a);
      std::vector<int32_t> marks;
      w->mark_offsets.assign(1, 0);
      for (size_t i = 0; i < g.free_cells().size(); ++i)
        for (int h = 0; h < 4; ++h) {
          scratch.MarkScan(w->footprints->heading(action_of_heading[static_cast<size_t>(h)]),
                           g.free_cells()[i], w->noiseless_scans[i * 4 + static_cast<size_t>(h)],
                           marks);
          w->noiseless_marks.insert(w->noiseless_marks.end(), marks.begin(), marks.end());
          w->mark_offsets.push_back(static_cast<uint32_t>(w->noiseless_marks.size()));
        }
    });
  w->build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  w->build_cpu_s = ProcessCpuS() - cpu0;
  steps.Summary(*w);
  return w;
}

WorldCacheSave SaveWorldCache(const MissionWorld& world) {
  WorldCacheSave out;
  if (world.radar_cache_file.empty() || world.radar_cache == nullptr) return out;
  const sensing::RadarCache& cache = *world.radar_cache;
  if (cache.num_traced() == 0) return out;  // the file holds all of it already
  // Another process may have saved entries meanwhile: keep them (they are the same values).
  sensing::LoadRadarCacheFile(cache, world.radar_cache_key, world.radar_cache_file);
  sensing::SaveRadarCacheFile(cache, world.radar_cache_key, world.radar_cache_file);
  out.saved = true;
  out.entries = cache.num_ready();
  out.evicted = sensing::EvictCacheFiles(world.radar_cache_file.parent_path(),
                                         world.disk_cache_max_bytes, world.radar_cache_file);
  return out;
}

}  // namespace drnsim::mission
