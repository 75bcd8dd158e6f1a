#include "drnsim/experiment/monte_carlo.h"

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>

#include "drnsim/core/error.h"
#include "drnsim/core/io.h"
#include "drnsim/experiment/result_files.h"

namespace drnsim::experiment {
namespace fs = std::filesystem;

std::string ConfigHash(const std::string& text) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return fmt::format("{:016x}", h);
}

std::string RunResultJson(const mission::RunResult& r, const std::string& config_hash) {
  nlohmann::json j;
  j["run"] = r.run;
  j["config_hash"] = config_hash;
  j["khat"] = r.khat;
  j["is_episodes"] = r.is_episodes;
  j["is_mean_uav"] = r.is_mean_uav;
  j["is_team"] = r.is_team;
  j["num_targets"] = r.num_targets;
  j["found_step"] = r.found_step;
  j["assign_instants"] = r.assign_instants;
  j["shared_instants"] = r.shared_instants;
  j["uav_steps"] = r.uav_steps;
  j["obstacle_hits"] = r.obstacle_hits;
  j["refused_moves"] = r.refused_moves;
  j["physics_steps"] = r.physics_steps;
  j["flight_timeouts"] = r.flight_timeouts;
  j["wall_collisions"] = r.wall_collisions;
  j["uav_collisions"] = r.uav_collisions;
  j["max_impulse_ns"] = r.max_impulse_ns;
  return j.dump() + "\n";
}

mission::RunResult RunResultFromJson(const std::string& text, const std::string& file,
                                     const std::string& expected_config_hash) {
  mission::RunResult r;
  try {
    nlohmann::json j = nlohmann::json::parse(text);
    if (j.at("config_hash").get<std::string>() != expected_config_hash)
      ThrowInputError(file, 0, "config_hash", j.at("config_hash").dump(),
                      fmt::format("'{}', the hash of this run's config (the directory holds "
                                  "runs of another config: use a new --out)",
                                  expected_config_hash));
    r.run = j.at("run").get<int>();
    r.khat = j.at("khat").get<std::vector<int>>();
    r.is_episodes = j.at("is_episodes").get<std::vector<int>>();
    r.is_mean_uav = j.at("is_mean_uav").get<std::vector<double>>();
    r.is_team = j.at("is_team").get<std::vector<double>>();
    r.num_targets = j.at("num_targets").get<int>();
    r.found_step = j.at("found_step").get<std::vector<int>>();
    r.assign_instants = j.at("assign_instants").get<int64_t>();
    r.shared_instants = j.at("shared_instants").get<int64_t>();
    r.uav_steps = j.at("uav_steps").get<int64_t>();
    r.obstacle_hits = j.at("obstacle_hits").get<int64_t>();
    r.refused_moves = j.at("refused_moves").get<int64_t>();
    r.physics_steps = j.at("physics_steps").get<int64_t>();
    r.flight_timeouts = j.at("flight_timeouts").get<int64_t>();
    r.wall_collisions = j.at("wall_collisions").get<int64_t>();
    r.uav_collisions = j.at("uav_collisions").get<int64_t>();
    r.max_impulse_ns = j.at("max_impulse_ns").get<double>();
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError(file, 0, "", fmt::format("a damaged run record ({})", e.what()),
                    "a run record written by drnsim (delete it to rerun that run)");
  }
  return r;
}

namespace {

double ProcessCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

}  // namespace

MonteCarloResult RunMonteCarlo(const mission::MissionWorld& world,
                               const mission::MissionConfig& config,
                               const MonteCarloOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = ProcessCpuSeconds();
  const std::string config_yaml = mission::MissionConfigYaml(config, options.scene_name);
  const std::string hash = ConfigHash(config_yaml);
  const int n = config.mc_runs;

  MonteCarloResult mc;
  mc.runs.resize(static_cast<size_t>(n));
  std::vector<uint8_t> done(static_cast<size_t>(n), 0);
  const fs::path runs_dir = fs::path(options.out_dir) / "runs";
  auto run_path = [&](int r) { return (runs_dir / fmt::format("run_{:05d}.json", r)).string(); };

  if (!options.out_dir.empty()) {
    fs::create_directories(runs_dir);
    WriteFileAtomic((fs::path(options.out_dir) / "config.yaml").string(), config_yaml);
    if (!options.resume) {
      // A fresh run must not silently mix with an old one.
      for (int r = 0; r < n; ++r)
        if (fs::exists(run_path(r)))
          ThrowInputError(
              options.out_dir, 0, "--out",
              fmt::format("a directory that already holds run records ({})", run_path(r)),
              "an empty or new directory, or --resume to continue it");
    } else {
      for (int r = 0; r < n; ++r) {
        if (!fs::exists(run_path(r))) continue;
        mc.runs[static_cast<size_t>(r)] =
            RunResultFromJson(ReadFile(run_path(r)), run_path(r), hash);
        done[static_cast<size_t>(r)] = 1;
        ++mc.runs_resumed;
      }
    }
  }

  std::atomic<int> finished{mc.runs_resumed};
  // Progress in runs × episodes: a bar redrawn on a terminal (at most every 0.1 s), plain
  // lines every 10 % of the runs otherwise.
  const int64_t total_episodes = int64_t(n) * config.episodes;
  std::atomic<int64_t> episodes_done{int64_t(mc.runs_resumed) * config.episodes};
  std::mutex print_mutex;
  double last_draw = -1.0;
  const bool tty = options.progress && isatty(STDERR_FILENO);
  auto draw = [&](bool final_line) {
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const int64_t eps = episodes_done.load();
    const int64_t fresh = eps - int64_t(mc.runs_resumed) * config.episodes;
    const double eta = fresh > 0 ? el / double(fresh) * double(total_episodes - eps) : 0.0;
    fmt::print(
        stderr, "\r  runs {:>5}/{:<5} episodes {:>7}/{:<7} [{:<30}] {:6.1f} s, ETA {:6.1f} s",
        finished.load(), n, eps, total_episodes,
        std::string(static_cast<size_t>(30 * eps / std::max<int64_t>(1, total_episodes)), '#'), el,
        eta);
    if (final_line) fmt::print(stderr, "\n");
  };
  auto on_episode = [&] {
    ++episodes_done;
    if (!tty) return;
    std::unique_lock<std::mutex> lock(print_mutex, std::try_to_lock);
    if (!lock.owns_lock()) return;
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (el - last_draw < 0.1) return;
    last_draw = el;
    draw(false);
  };
  auto report = [&](int count) {
    if (!options.progress) return;
    std::lock_guard<std::mutex> lock(print_mutex);
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const int fresh = count - mc.runs_resumed;
    const double eta = fresh > 0 ? el / fresh * (n - count) : 0.0;
    if (tty)
      draw(count == n);
    else if (count == n || count % std::max(1, n / 10) == 0)
      fmt::print(stderr, "  runs {}/{} done ({} episodes each), {:.1f} s, ETA {:.1f} s\n", count, n,
                 config.episodes, el, eta);
  };

  auto do_run = [&](int r) {
    if (done[static_cast<size_t>(r)]) return;
    mission::RunArtifacts artifacts;
    const bool want_artifacts = options.artifacts && r == 0 && !options.out_dir.empty();
    mission::RunResult res =
        mission::RunMission(world, config, r, want_artifacts ? &artifacts : nullptr, on_episode);
    if (want_artifacts) WriteRunArtifacts(options.out_dir, world, config, artifacts);
    if (!options.out_dir.empty()) WriteFileAtomic(run_path(r), RunResultJson(res, hash));
    mc.runs[static_cast<size_t>(r)] = std::move(res);
    report(++finished);
  };

  const int threads = options.threads > 0 ? options.threads : config.threads;
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 1), [&](const tbb::blocked_range<int>& range) {
      for (int r = range.begin(); r < range.end(); ++r) do_run(r);
    });
  });

  std::vector<std::vector<int>> khat;
  for (const auto& r : mc.runs) {
    khat.push_back(r.khat);
    mc.uav_steps += r.uav_steps;
  }
  mc.sr = mission::ComputeSr(khat, config.steps);
  mc.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  mc.cpu_s = ProcessCpuSeconds() - cpu0;
  return mc;
}

}  // namespace drnsim::experiment
