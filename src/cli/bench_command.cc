#include "bench_command.h"

#include <fmt/format.h>

#include <unistd.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>

#include "drnsim/core/random.h"
#include "drnsim/grid/grid_model.h"
#include "drnsim/grid/traversability.h"
#include "drnsim/learning/policy.h"
#include "drnsim/learning/q_learning.h"
#include "drnsim/mapping/image_similarity.h"
#include "drnsim/mapping/occupancy_belief.h"
#include "drnsim/mission/mission.h"
#include "drnsim/physics/collision_world.h"
#include "drnsim/scene/scene_file.h"
#include "drnsim/sensing/radar_noise.h"

namespace drnsim::cli {
namespace {
namespace fs = std::filesystem;

double ThreadCpuS() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

// CPU seconds per call of `f`, repeated until `min_s` of CPU time has passed (median of 3).
double SecondsPerCall(const std::function<void()>& f, double min_s) {
  std::vector<double> per;
  for (int rep = 0; rep < 3; ++rep) {
    int64_t n = 0;
    const double t0 = ThreadCpuS();
    double t = t0;
    do {
      f();
      ++n;
      t = ThreadCpuS();
    } while (t - t0 < min_s / 3);
    per.push_back((t - t0) / double(n));
  }
  std::sort(per.begin(), per.end());
  return per[1];
}

struct Entry {
  std::string name;
  double value;
  std::string unit;
  double reference;
  std::string reference_is;  // what the reference is
  bool lower_is_better;
  double target_ratio = 1.0;  ///< met when ratio ≤ it (lower is better) or ≥ it
};

}  // namespace

void AddBenchCommand(CLI::App& app) {
  auto json = std::make_shared<bool>(false);
  auto quick = std::make_shared<bool>(false);
  CLI::App* b = app.add_subcommand(
      "bench", "Benchmark suite: scene load, traversability, radar, mapping, Q step, missions");
  b->add_flag("--json", *json, "print a JSON list of {name, value, unit, reference, ratio}");
  b->add_flag("--quick", *quick, "shorter timings (the whole suite in well under a minute)");
  b->callback([json, quick] {
    const double min_s = *quick ? 0.15 : 0.6;
    std::vector<Entry> out;
    auto note = [&](const std::string& s) {
      if (!*json) fmt::print(stderr, "  {}\n", s);
    };

    // 1. Scene load + BVH build of willowgarage (issue target 0.15 s).
    note("scene load and BVH build (willowgarage)");
    double load_s = SecondsPerCall(
        [] {
          auto s = scene::LoadScene("willowgarage");
          geometry::RayScene rays(s.soup);
        },
        *quick ? 0.3 : 1.0);
    out.push_back({"scene_load_bvh_willowgarage", load_s * 1e3, "ms", 150, "target", true});

    auto willow = grid::GridModel::Load("willowgarage");
    note("traversability cache (willowgarage)");
    physics::CollisionWorld cw(willow->soup());
    double trav_s = SecondsPerCall(
        [&] { grid::Traversability t(willow->grid(), cw, willow->spec().uav_radius_m); }, min_s);
    out.push_back({"traversability_cache_willowgarage", trav_s * 1e3, "ms", 500, "target", true});

    // 2. Radar on paper-single: traced scan vs the bare Embree rays of the same fan.
    note("world of the default mission (paper-single, radar cache)");
    // Eager: every entry is traced before the timed loops, so they time reads, not tracing.
    mission::WorldBuildOptions eager;
    eager.radar_cache = sensing::RadarCacheFill::kEager;
    auto world = mission::BuildMissionWorld(grid::GridModel::Load("paper-single"),
                                            mission::LoadMissionConfig("", {}), eager);
    const auto& g = world->grid();
    const grid::CellId cell = world->model->uav_starts()[0].cell;
    sensing::RadarScratch scratch;
    std::vector<double> energy(world->radar_model->matrix_size());
    note("traced radar scan vs bare Embree rays");
    double scan_s = SecondsPerCall(
        [&] { world->radar_model->Scan(g.Centre_m(cell), 0.0, scratch, energy); }, min_s);
    std::vector<geometry::Ray> fan_rays(static_cast<size_t>(world->radar_model->fan().num_rays()));
    world->radar_model->FanRays(g.Centre_m(cell), 0.0, fan_rays);
    std::vector<geometry::Hit> hits(fan_rays.size());
    double bare_s =
        SecondsPerCall([&] { world->model->rays().ClosestHits(fan_rays, hits); }, min_s);
    const double rays = double(fan_rays.size());
    out.push_back({"radar_traced_rays_per_s", rays / scan_s / 1e6, "M rays/s", rays / bare_s / 1e6,
                   "bare Embree ClosestHits on the same rays (target ratio >= 0.7)", false, 0.7});
    note("cached noisy scan vs the scalar one-bin-at-a-time draw");
    RandomStream rng(1, {uint64_t(StreamPurpose::kRadarNoise)});
    double noisy_s = SecondsPerCall(
        [&] { world->radar_cache->NoisyScan(cell, 0.0, rng, scratch, energy); }, min_s);
    out.push_back({"radar_cached_noisy_scan", noisy_s * 1e6, "us", 10, "target", true});
    const sensing::RadarNoise radar_noise(world->radar);
    const auto clean = world->radar_cache->Noiseless(cell, 0);
    double scalar_s = SecondsPerCall(
        [&] { radar_noise.Add(clean, rng, energy, sensing::NoiseKernel::kScalar); }, min_s);
    out.push_back({"radar_noisy_scan_scalar_draw", scalar_s * 1e6, "us", noisy_s * 1e6,
                   "the cached noisy scan (ratio = its speed-up, target ratio >= 1)", false});

    // 3. Mapping: a belief update and an IS evaluation.
    note("belief update and IS");
    mapping::OccupancyBelief belief(g, world->scan_geometry, world->mapping);
    sensing::ScanVector sv;
    sensing::ComputeScanVector(world->radar, world->radar_cache->Noiseless(cell, 0), sv);
    int updates = 0;
    double upd_s = SecondsPerCall(
        [&] {
          if (++updates % 150 == 0) belief.Reset();
          belief.Update(*world->footprints, cell, grid::Action::kRight, sv);
        },
        min_s);
    out.push_back({"belief_update", upd_s * 1e6, "us", 2, "target", true});
    mapping::ImageSimilarityEvaluator is(g);
    double is_s = SecondsPerCall([&] { (void)is.EvaluateLogOdds(belief.log_odds()); }, min_s);
    out.push_back({"image_similarity_20x20", is_s * 1e6, "us", 100,
                   "the 120 x 100 target (for scale)", true});
    // IS on 120 x 100 (the target's grid, willowgarage's size at 0.5 m): an office of 10 x 10
    // rooms against a partly known, partly wrong estimate; beside the raster reference (the
    // previous algorithm: classify, two-pass int32 transforms, four means).
    {
      const int w = 120, h = 100;
      std::vector<uint8_t> truth(size_t(w * h));
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const bool border = x == 0 || y == 0 || x == w - 1 || y == h - 1;
          const bool vx = x % 12 == 0 && y % 10 != 4 && y % 10 != 5;
          const bool hy = y % 10 == 0 && x % 12 != 5 && x % 12 != 6;
          truth[size_t(y * w + x)] =
              border || vx || hy ? mapping::kClassOccupied : mapping::kClassFree;
        }
      RandomStream er(1, {uint64_t(StreamPurpose::kTest)});
      std::vector<double> est(truth.size());
      for (size_t i = 0; i < est.size(); ++i) {
        const double r = er.Uniform01();
        const double sure = truth[i] == mapping::kClassOccupied ? 2.0 : -2.0;
        est[i] = r < 0.3 ? 0.0 : r < 0.35 ? -sure : sure;  // 30 % unknown, 5 % wrong
      }
      mapping::ImageSimilarityEvaluator is120(w, h, truth);
      double is120_s = SecondsPerCall([&] { (void)is120.EvaluateLogOdds(est); }, min_s);
      out.push_back({"image_similarity_120x100", is120_s * 1e6, "us", 100, "target", true});
      std::vector<int32_t> truth_dt[2], est_dt(truth.size());
      std::vector<uint8_t> classes(truth.size());
      for (uint8_t c = 0; c < 2; ++c) {
        truth_dt[c].resize(truth.size());
        mapping::ManhattanDistanceTransform(w, h, truth, c, truth_dt[c]);
      }
      auto raster = [&] {
        mapping::ClassifyLogOdds(est, classes);
        double d[2][2];
        for (uint8_t c = 0; c < 2; ++c) {
          d[c][0] = mapping::MeanDistanceToClass(w, h, classes, c, truth_dt[c]);
          mapping::ManhattanDistanceTransform(w, h, classes, c, est_dt);
          d[c][1] = mapping::MeanDistanceToClass(w, h, truth, c, est_dt);
        }
        return d[0][0] + d[0][1] + (d[1][0] + d[1][1]);  // ImageSimilarity::total()'s order
      };
      if (raster() != is120.EvaluateLogOdds(est).total())
        note("warning: the raster reference and the evaluator disagree");
      volatile double sink = 0;
      double raster_s = SecondsPerCall([&] { sink = raster(); }, min_s);
      (void)sink;
      out.push_back({"image_similarity_120x100_raster_reference", raster_s * 1e6, "us",
                     is120_s * 1e6,
                     "image_similarity_120x100 (ratio = its speed-up, target ratio >= 1)", false});
    }

    // 4. One Q step: ε-greedy choice and eq. 8 update.
    learning::QTable q(1, g.num_cells());
    learning::QLearningParams qp;
    RandomStream qr(1, {uint64_t(StreamPurpose::kExploration)});
    int s = cell;
    double q_s = SecondsPerCall(
        [&] {
          int a = learning::EpsilonGreedyAction(q, 0, s, learning::kAllActions, 0.3, qr);
          learning::QLearningUpdate(q, qp, 0, s, a, 0.1, s);
        },
        min_s);
    out.push_back({"q_step", q_s * 1e9, "ns", 1000, "1 us (for scale)", true});

    // 5. Full grid-mode missions (M = 2, paper-single), noise on and off.
    for (bool noise : {true, false}) {
      note(fmt::format("mission, radar noise {}", noise ? "on" : "off"));
      mission::MissionConfig c = mission::LoadMissionConfig(
          "", {"episodes=" + std::string(*quick ? "5" : "20"), "is_episodes=none",
               std::string("radar.noise=") + (noise ? "on" : "off")});
      std::shared_ptr<const mission::MissionWorld> w = world;
      if (!noise)
        w = mission::BuildMissionWorld(world->model, c, eager);  // noiseless scans precomputed
      int run = 0;
      double m_s = SecondsPerCall([&] { mission::RunMission(*w, c, run++); }, min_s * 2);
      const double steps = double(c.episodes) * c.steps * c.uavs;
      out.push_back({noise ? "mission_uav_steps_per_s_noisy" : "mission_uav_steps_per_s_noiseless",
                     steps / m_s, "UAV-steps/s", noise ? 50000.0 : 1000000.0, "target", false});
    }

    // 6. End to end, the user's command (docs/performance.md, "World build"): willowgarage,
    // M = 8, 3 episodes, 1 Monte Carlo run: scene load, world build (lazy radar cache), the
    // run, the cache saved (not the result files); cold (an empty disk cache) and warm (the cache
    // the cold one saved). Wall time, once each (a repetition would not be cold).
    {
      note("end to end: willowgarage, M = 8, 3 episodes, 1 run (cold and warm disk cache)");
      const fs::path dir = fs::temp_directory_path() /
                           fmt::format("drnsim-bench-cache-{}", static_cast<long>(::getpid()));
      fs::remove_all(dir);
      mission::MissionConfig c =
          mission::LoadMissionConfig("", {"uavs=8", "episodes=3", "mc_runs=1", "threads=2"});
      auto end_to_end = [&] {
        const auto t0 = std::chrono::steady_clock::now();
        mission::WorldBuildOptions o = mission::BuildOptionsOf(c);
        o.disk_cache_dir = dir;
        auto w = mission::BuildMissionWorld(grid::GridModel::Load("willowgarage"), c, o);
        mission::RunMission(*w, c, 0);  // one run: one thread, as RunMonteCarlo gives it
        mission::SaveWorldCache(*w);
        return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      };
      const double cold_s = end_to_end();
      const double warm_s = end_to_end();
      fs::remove_all(dir);
      out.push_back({"end_to_end_willowgarage_m8_cold", cold_s, "s wall", 10, "target", true});
      out.push_back({"end_to_end_willowgarage_m8_warm", warm_s, "s wall", 3, "target", true});
    }

    nlohmann::json j = nlohmann::json::array();
    for (const auto& e : out) {
      const double ratio = e.reference != 0 ? e.value / e.reference : 0;
      j.push_back({{"name", e.name},
                   {"value", e.value},
                   {"unit", e.unit},
                   {"reference", e.reference},
                   {"reference_is", e.reference_is},
                   {"ratio", ratio},
                   {"meets_reference",
                    e.lower_is_better ? ratio <= e.target_ratio : ratio >= e.target_ratio}});
    }
    if (*json) {
      std::cout << j.dump(2) << "\n";
      return;
    }
    fmt::print("{:<36} {:>12} {:<12} {:>12}  {:>7}  {}\n", "benchmark", "value", "unit",
               "reference", "ratio", "reference is");
    for (const auto& e : j)
      fmt::print("{:<36} {:>12.4g} {:<12} {:>12.4g}  {:>7.3f}  {}{}\n",
                 e["name"].get<std::string>(), e["value"].get<double>(),
                 e["unit"].get<std::string>(), e["reference"].get<double>(),
                 e["ratio"].get<double>(), e["reference_is"].get<std::string>(),
                 e["meets_reference"].get<bool>() ? "" : "  (not met)");
    fmt::print(
        "CPU time per call, median of 3 repetitions, one thread (end_to_end: wall time "
        "of one call).\n");
  });
}

}  // namespace drnsim::cli
