#include "drnsim/experiment/monte_carlo.h"

#include <fmt/format.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>

#include "drnsim/core/error.h"
#include "drnsim/core/io.h"
#include "drnsim/experiment/result_files.h"
#include "drnsim/experiment/run_directory.h"
#include "drnsim/experiment/stop.h"

namespace drnsim::experiment {
namespace fs = std::filesystem;

std::string Fnv1a64Hex(std::string_view bytes) {
  uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return fmt::format("{:016x}", h);
}

std::string ConfigHash(const std::string& text) { return Fnv1a64Hex(text); }

namespace {

// What a record's checksum covers: its JSON without the checksum, as nlohmann dumps it
// (compact, keys sorted, numbers in their shortest exact form), so that a record read back
// and dumped again gives the same text.
std::string CanonicalRecord(nlohmann::json j) {
  j.erase("checksum");
  return j.dump();
}

constexpr const char* kDamaged =
    "checksum mismatch: the record was edited or truncated; delete it to recompute that run";

}  // namespace

std::string RunResultJson(const mission::RunResult& r, const std::string& config_hash,
                          const ArtifactSums& artifacts) {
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
  j["target_decoded_episodes"] = r.target_decoded_episodes;
  j["cells_visited"] = r.cells_visited;
  j["physics_steps"] = r.physics_steps;
  j["flight_timeouts"] = r.flight_timeouts;
  j["wall_collisions"] = r.wall_collisions;
  j["uav_collisions"] = r.uav_collisions;
  j["max_impulse_ns"] = r.max_impulse_ns;
  if (!artifacts.empty()) j["artifacts"] = artifacts;
  j["checksum"] = Fnv1a64Hex(CanonicalRecord(j));
  return j.dump() + "\n";
}

RunRecord ReadRunRecord(const std::string& text, const std::string& file,
                        const std::string& expected_config_hash) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError(file, 0, "checksum",
                    fmt::format("a record that is not complete JSON ({})", e.what()),
                    fmt::format("a complete run record ({})", kDamaged));
  }
  RunRecord rec;
  if (j.is_object() && j.contains("checksum")) {
    const std::string actual = Fnv1a64Hex(CanonicalRecord(j));
    const std::string stored =
        j["checksum"].is_string() ? j["checksum"].get<std::string>() : j["checksum"].dump();
    if (stored != actual)
      ThrowInputError(file, 0, "checksum",
                      fmt::format("'{}', but the content hashes to '{}'", stored, actual),
                      fmt::format("the checksum of the record's content ({})", kDamaged));
  } else {
    rec.verified = false;  // written before records had checksums: accepted as it is
  }
  mission::RunResult& r = rec.result;
  try {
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
    // Counters added after the first records (run_report.h): absent in older ones, which then
    // report no decodes and no visited cells.
    if (j.contains("target_decoded_episodes"))
      r.target_decoded_episodes = j.at("target_decoded_episodes").get<std::vector<int>>();
    if (j.contains("cells_visited")) r.cells_visited = j.at("cells_visited").get<int64_t>();
    r.physics_steps = j.at("physics_steps").get<int64_t>();
    r.flight_timeouts = j.at("flight_timeouts").get<int64_t>();
    r.wall_collisions = j.at("wall_collisions").get<int64_t>();
    r.uav_collisions = j.at("uav_collisions").get<int64_t>();
    r.max_impulse_ns = j.at("max_impulse_ns").get<double>();
    if (j.contains("artifacts")) rec.artifacts = j.at("artifacts").get<ArtifactSums>();
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError(file, 0, "", fmt::format("a damaged run record ({})", e.what()),
                    "a run record written by drnsim (delete it to rerun that run)");
  }
  return rec;
}

mission::RunResult RunResultFromJson(const std::string& text, const std::string& file,
                                     const std::string& expected_config_hash) {
  return ReadRunRecord(text, file, expected_config_hash).result;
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
  const bool write = !options.out_dir.empty();
  const bool want_artifacts = options.artifacts && write;

  if (write) {
    // Everything is checked before the first write: a refused run leaves the directory as it
    // was, byte for byte.
    StoredRuns stored = CheckRunDirectory(options.out_dir, config_yaml, n, options.resume);
    if (options.resume) {
      RemoveStaleTemporaries(options.out_dir);
      RemoveStaleTemporaries((fs::path(options.out_dir) / "runs").string());
    }
    fs::create_directories(fs::path(options.out_dir) / "runs");
    WriteFileAtomic((fs::path(options.out_dir) / "config.yaml").string(), config_yaml);
    int unverified = 0;
    for (int r = 0; r < n; ++r) {
      auto& rec = stored.records[static_cast<size_t>(r)];
      if (!rec) continue;
      // Run 0 is recomputed (the same run, bit for bit) when one of its artifact files is
      // missing or damaged, or its record does not list them (artifacts off, older drnsim).
      if (r == 0 && want_artifacts &&
          (rec->artifacts.empty() || !ArtifactsIntact(options.out_dir, rec->artifacts)))
        continue;
      unverified += rec->verified ? 0 : 1;
      mc.runs[static_cast<size_t>(r)] = std::move(rec->result);
      done[static_cast<size_t>(r)] = 1;
      ++mc.runs_resumed;
    }
    if (options.progress && unverified > 0)
      fmt::print(stderr,
                 "  note: {} run record{} without a checksum (written by an older drnsim) kept "
                 "unverified\n",
                 unverified, unverified == 1 ? "" : "s");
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
    if (done[static_cast<size_t>(r)] || StopSignal() != 0) return;
    mission::RunArtifacts artifacts;
    const bool with_artifacts = want_artifacts && r == 0;
    // A stop signal drops the run at its next episode boundary (the last episode's end
    // completes it): --resume recomputes it, bit for bit.
    int episode = 0;
    auto each_episode = [&] {
      on_episode();
      if (++episode < config.episodes) ThrowIfStopRequested();
    };
    mission::RunResult res;
    try {
      res = mission::RunMission(world, config, r, with_artifacts ? &artifacts : nullptr,
                                each_episode);
    } catch (const Interrupted&) {
      return;
    }
    if (write) {
      ArtifactSums sums;
      if (with_artifacts) sums = WriteRunArtifacts(options.out_dir, world, config, artifacts);
      WriteFileAtomic(RunRecordPath(options.out_dir, r), RunResultJson(res, hash, sums));
    }
    mc.runs[static_cast<size_t>(r)] = std::move(res);
    done[static_cast<size_t>(r)] = 1;
    report(++finished);
  };

  const int threads = options.threads > 0 ? options.threads : config.threads;
  tbb::task_arena arena(threads > 0 ? threads : tbb::task_arena::automatic);
  arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, n, 1), [&](const tbb::blocked_range<int>& range) {
      for (int r = range.begin(); r < range.end(); ++r) do_run(r);
    });
  });
  if (const int missing = static_cast<int>(std::count(done.begin(), done.end(), 0)); missing > 0) {
    DRNSIM_DEMAND(StopSignal() != 0);  // only a stop leaves runs undone
    if (tty) fmt::print(stderr, "\n");
    throw Interrupted(StopSignal(), write ? fmt::format("{} of {} runs are stored in {}",
                                                        n - missing, n, options.out_dir)
                                          : std::string());
  }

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
