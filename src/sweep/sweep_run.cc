#include "drnsim/sweep/sweep_run.h"

#include <fmt/format.h>
#include <signal.h>
#include <sys/resource.h>
#include <tbb/task_arena.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <thread>

#include "drnsim/core/error.h"
#include "drnsim/core/io.h"
#include "drnsim/core/version.h"
#include "drnsim/experiment/experiments.h"
#include "drnsim/experiment/monte_carlo.h"
#include "drnsim/experiment/result_files.h"
#include "drnsim/experiment/run_directory.h"
#include "drnsim/experiment/stop.h"
#include "drnsim/mission/mission.h"
#include "drnsim/mission/success_rate.h"
#include "work_protocol.h"

namespace drnsim::sweep {
namespace fs = std::filesystem;
using internal::Unit;
using Json = nlohmann::ordered_json;

const std::vector<std::string>& TimingKeys() {
  static const std::vector<std::string> keys{
      "wall_s",
      "cpu_s",
      "world_build_s",
      "uav_steps_per_s",
      "uav_steps_per_cpu_s",
      "runs_resumed",
      "world_build_wall_s",
      "world_build_cpu_s",
      "radar_cache"};  // how a shared world's lazy cache filled depends on the order of units
  return keys;
}

namespace {

// Wall-clock time (seconds since the epoch): comparable between the ranks of one host, and
// between hosts as far as their clocks agree (NTP: milliseconds).
double Now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}

double ProcessCpuSeconds() {
  rusage ru{};
  getrusage(RUSAGE_SELF, &ru);
  return double(ru.ru_utime.tv_sec) + 1e-6 * double(ru.ru_utime.tv_usec) +
         double(ru.ru_stime.tv_sec) + 1e-6 * double(ru.ru_stime.tv_usec);
}

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
}

std::string HostName() {
  char name[256] = {};
  if (gethostname(name, sizeof name - 1) != 0) return "?";
  return name;
}

fs::path PointDir(const SweepOptions& o, const SweepPoint& p) {
  return fs::path(o.out_dir) / "points" / p.id;
}
fs::path RunPath(const SweepOptions& o, const SweepPoint& p, int run) {
  return PointDir(o, p) / "runs" / fmt::format("run_{:05d}.json", run);
}

// What one worker thread did, for timing.json.
struct WorkerStats {
  double start = 0;       // began asking for units
  double first_unit = 0;  // start of its first unit (0: it ran none)
  double last_end = 0;    // end of its last unit
  double done = 0;        // told that no unit is left
  int64_t units = 0;
  double busy_s = 0;  // wall time inside units
  double cpu_s = 0;   // thread CPU time inside units
};

Json StatsJson(const WorkerStats& s) {
  return Json{{"start", s.start}, {"first_unit", s.first_unit}, {"last_end", s.last_end},
              {"done", s.done},   {"units", s.units},           {"busy_s", s.busy_s},
              {"cpu_s", s.cpu_s}};
}
WorkerStats StatsFromJson(const Json& j) {
  WorkerStats s;
  s.start = j.at("start").get<double>();
  s.first_unit = j.at("first_unit").get<double>();
  s.last_end = j.at("last_end").get<double>();
  s.done = j.at("done").get<double>();
  s.units = j.at("units").get<int64_t>();
  s.busy_s = j.at("busy_s").get<double>();
  s.cpu_s = j.at("cpu_s").get<double>();
  return s;
}

// The worlds of this process, each built once (the radar cache costs seconds) and shared by
// every thread and by every point that differs only in what a world does not depend on
// (experiment::WorldCache's key: the scene and every mission::MissionWorldParams field).
// A world is built on at most `threads` cores (TBB arena), so P ranks on one host do not
// each spread their build over every core; a world does not depend on the thread count.
class Worlds {
 public:
  explicit Worlds(int threads) : threads_(threads) {}
  std::shared_ptr<const mission::MissionWorld> Get(const SweepPoint& p) {
    std::lock_guard<std::mutex> lock(mutex_);
    const size_t before = cache_.num_worlds();
    const double t0 = Now();
    mission::MissionConfig config = p.config;
    config.threads = threads_;
    std::shared_ptr<const mission::MissionWorld> w;
    tbb::task_arena arena(threads_);
    arena.execute([&] { w = cache_.World(p.scene, config); });
    if (cache_.num_worlds() != before) {
      ++builds_;
      build_s_ += Now() - t0;
    }
    return w;
  }
  std::shared_ptr<const grid::GridModel> Model(const std::string& scene) {
    std::lock_guard<std::mutex> lock(mutex_);
    return cache_.Model(scene);
  }
  int builds() const { return builds_; }
  double build_s() const { return build_s_; }

 private:
  int threads_;
  std::mutex mutex_;
  experiment::WorldCache cache_;
  int builds_ = 0;
  double build_s_ = 0;
};

// The first error of any worker; the others stop asking for units once it is set.
class Failure {
 public:
  void Set(std::exception_ptr e) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_ = std::move(e);
    stopped_ = true;
  }
  bool stopped() const { return stopped_.load(); }
  std::exception_ptr error() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return error_;
  }
  std::string message() const {
    auto e = error();
    if (!e) return "";
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      return x.what();
    } catch (...) {
      return "unknown error";
    }
  }

 private:
  mutable std::mutex mutex_;
  std::exception_ptr error_;
  std::atomic<bool> stopped_{false};
};

// Runs units in this process: RunMission, then the unit's record (and for run 0 the
// artifacts `drnsim run` writes), each file atomic.
class Executor {
 public:
  Executor(const SweepSpec& spec, const SweepOptions& options, Worlds* worlds)
      : spec_(spec), options_(options), worlds_(worlds) {}

  void Run(const Unit& u, WorkerStats* st) {
    DRNSIM_DEMAND(u.point >= 0 && u.point < static_cast<int>(spec_.points.size()));
    const SweepPoint& p = spec_.points[static_cast<size_t>(u.point)];
    DRNSIM_DEMAND(u.run >= 0 && u.run < p.config.mc_runs);
    auto world = worlds_->Get(p);
    // A stop signal (single process, experiment/stop.h) drops the unit before it starts or at
    // an episode boundary (the last episode's end completes it); --resume recomputes it.
    experiment::ThrowIfStopRequested();
    const double t0 = Now(), c0 = ThreadCpuSeconds();
    if (st->first_unit == 0) st->first_unit = t0;
    const bool artifacts = spec_.artifacts && u.run == 0;
    mission::RunArtifacts a;
    int episode = 0;
    auto each_episode = [&] {
      if (++episode < p.config.episodes) experiment::ThrowIfStopRequested();
    };
    mission::RunResult r =
        mission::RunMission(*world, p.config, u.run, artifacts ? &a : nullptr, each_episode);
    experiment::ArtifactSums sums;
    if (artifacts)
      sums = experiment::WriteRunArtifacts(PointDir(options_, p).string(), *world, p.config, a);
    WriteFileAtomic(RunPath(options_, p, u.run).string(),
                    experiment::RunResultJson(r, p.config_hash, sums));
    const double t1 = Now(), cpu = ThreadCpuSeconds() - c0;
    st->last_end = t1;
    ++st->units;
    st->busy_s += t1 - t0;
    st->cpu_s += cpu;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto& e = per_point_[u.point];
      e.first += cpu;
      ++e.second;
    }
    const int64_t n = ++units_run_;
    if (options_.die_after_units > 0 && n == options_.die_after_units) ::kill(::getpid(), SIGKILL);
    if (options_.unit_delay_ms > 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(options_.unit_delay_ms));
  }

  /// The crash test's hook when this process ran out of units before its n-th: die before
  /// reporting, so the sweep still fails without its final files.
  void DieIfDesignated() const {
    if (options_.die_after_units > 0) ::kill(::getpid(), SIGKILL);
  }

  int64_t units_run() const { return units_run_.load(); }
  /// point index → (CPU seconds, units) of the units this process ran.
  std::map<int, std::pair<double, int64_t>> per_point() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return per_point_;
  }

 private:
  const SweepSpec& spec_;
  const SweepOptions& options_;
  Worlds* worlds_;
  std::atomic<int64_t> units_run_{0};
  mutable std::mutex mutex_;
  std::map<int, std::pair<double, int64_t>> per_point_;
};

void WorkLoop(Executor& ex, const std::function<bool(Unit*)>& next, WorkerStats* st,
              Failure* failure) {
  st->start = Now();
  try {
    Unit u;
    while (!failure->stopped() && experiment::StopSignal() == 0 && next(&u)) ex.Run(u, st);
  } catch (const experiment::Interrupted&) {
    // Stopped by a signal: the unit in flight is dropped; the coordinator reports the stop.
  } catch (...) {
    failure->Set(std::current_exception());
  }
  st->done = Now();
}

int64_t UnitsRun(const std::vector<WorkerStats>& workers) {
  int64_t n = 0;
  for (const auto& w : workers) n += w.units;
  return n;
}

// This rank's report: what its workers did and what it cost (CPU of the whole process).
Json RankReport(int rank, int threads, double start, const std::vector<WorkerStats>& stats,
                const Executor& ex, const Worlds& worlds, const Failure& failure) {
  Json workers = Json::array();
  for (const auto& s : stats) workers.push_back(StatsJson(s));
  Json points = Json::array();
  for (const auto& [index, e] : ex.per_point()) points.push_back({index, e.first, e.second});
  return Json{{"rank", rank},
              {"host", HostName()},
              {"pid", static_cast<int64_t>(::getpid())},
              {"threads", threads},
              {"start", start},
              {"cpu_s", ProcessCpuSeconds()},
              {"units", ex.units_run()},
              {"world_builds", worlds.builds()},
              {"world_build_s", worlds.build_s()},
              {"workers", workers},
              {"points", points},
              {"error", failure.message()}};
}

// Rank 0 before any unit runs: checks the directory, the points' scenes and (--resume) every
// stored unit, all before the first write; then writes sweep.json and returns the units to
// run, longest first.
std::vector<Unit> Prepare(const SweepSpec& spec, const SweepOptions& o, Worlds& worlds,
                          int64_t* resumed) {
  const fs::path out(o.out_dir);
  const std::string plan = SweepPlanJson(spec);
  const fs::path plan_path = out / "sweep.json";
  std::error_code ec;
  const std::string found = experiment::FindResults(o.out_dir);
  if (!o.resume) {
    if (fs::exists(plan_path, ec) || found == (out / "points").string())
      ThrowInputError(o.out_dir, 0, "--out", "a directory that already holds a sweep",
                      "a new or empty directory, or --resume to continue that sweep");
    if (!found.empty())
      ThrowInputError(o.out_dir, 0, "--out",
                      fmt::format("a directory that already holds drnsim results ({})", found),
                      "a new or empty directory for the sweep");
  } else if (fs::exists(plan_path, ec)) {
    if (ReadFile(plan_path.string()) != plan)
      ThrowInputError(plan_path.string(), 0, "--resume",
                      "the plan of another sweep (its points, configs or drnsim version differ "
                      "from this sweep file's)",
                      "the sweep file and --set of the interrupted sweep, or a new --out");
  } else if (!found.empty() && found != (out / "points").string()) {
    ThrowInputError(o.out_dir, 0, "--resume",
                    fmt::format("a directory without sweep.json that holds other drnsim "
                                "results ({})",
                                found),
                    "the directory of the interrupted sweep");
  }
  // What BuildMissionWorld checks, for every point before any rank builds a world.
  for (const auto& p : spec.points) {
    auto model = worlds.Model(p.scene);
    if (static_cast<int>(model->uav_starts().size()) < p.config.uavs)
      ThrowInputError(spec.file, 0, "uavs",
                      fmt::format("{} at point {} (scene {} has {} UAV starts)", p.config.uavs,
                                  p.id, p.scene, model->uav_starts().size()),
                      "at most as many UAVs as the scene has starts");
    if (model->targets().empty())
      ThrowInputError(spec.file, 0, "scene", fmt::format("{}: a scene without targets", p.scene),
                      "a scene with at least one target");
  }

  struct Pending {
    Unit unit;
    double cost;
  };
  std::vector<Pending> pending;
  for (const auto& p : spec.points) {
    // A record of another config or a damaged one is refused here, before any write.
    const experiment::StoredRuns stored =
        o.resume ? experiment::CheckRunDirectory(PointDir(o, p).string(), p.config_yaml,
                                                 p.config.mc_runs, /*resume=*/true)
                 : experiment::StoredRuns{};
    const double cost = double(p.config.episodes) * p.config.steps * p.config.uavs;
    for (int r = 0; r < p.config.mc_runs; ++r) {
      const auto* rec =
          r < static_cast<int>(stored.records.size()) && stored.records[static_cast<size_t>(r)]
              ? &*stored.records[static_cast<size_t>(r)]
              : nullptr;
      // Run 0 runs again when an artifact of its record is missing or damaged.
      const bool keep = rec != nullptr &&
                        (r != 0 || !spec.artifacts ||
                         (!rec->artifacts.empty() &&
                          experiment::ArtifactsIntact(PointDir(o, p).string(), rec->artifacts)));
      if (keep) {
        ++*resumed;
        continue;
      }
      pending.push_back({{p.index, r}, cost});
    }
  }

  // Checked: now the writes.
  WriteFileAtomic(plan_path.string(), plan);
  if (o.resume) {
    experiment::RemoveStaleTemporaries(o.out_dir);
    for (const auto& p : spec.points) {
      experiment::RemoveStaleTemporaries(PointDir(o, p).string());
      experiment::RemoveStaleTemporaries((PointDir(o, p) / "runs").string());
    }
  }
  // Longest first, so the end of the sweep is made of short units; ties keep (point, run)
  // order. The order changes when units finish, never what they compute.
  std::stable_sort(pending.begin(), pending.end(),
                   [](const Pending& a, const Pending& b) { return a.cost > b.cost; });
  std::vector<Unit> units;
  units.reserve(pending.size());
  for (const auto& p : pending) units.push_back(p.unit);
  return units;
}

// A unit record another rank wrote: on a network filesystem a file renamed into place on one
// host may take a moment to appear on another (attribute caching), so wait a little.
std::string ReadUnitRecord(const fs::path& path) {
  std::error_code ec;
  for (int i = 0; i < 120 && !fs::exists(path, ec); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  if (!fs::exists(path, ec))
    throw std::runtime_error(fmt::format(
        "drnsim sweep: {} is missing although its unit was reported done (a filesystem not "
        "shared by every rank?); rerun with --resume",
        path.string()));
  return ReadFile(path.string());
}

// Rank 0 once every unit is done: the point's result files as `drnsim run` writes them, from
// the unit records on disk; summary.json without the timing keys (timing.json has them).
PointResult AssemblePoint(const SweepOptions& o, const SweepPoint& p, Worlds& worlds) {
  const fs::path dir = PointDir(o, p);
  experiment::MonteCarloResult mc;
  mc.runs.resize(static_cast<size_t>(p.config.mc_runs));
  std::vector<std::vector<int>> khat;
  for (int r = 0; r < p.config.mc_runs; ++r) {
    const fs::path path = RunPath(o, p, r);
    auto& run = mc.runs[static_cast<size_t>(r)];
    run = experiment::RunResultFromJson(ReadUnitRecord(path), path.string(), p.config_hash);
    DRNSIM_DEMAND(run.run == r);
    mc.uav_steps += run.uav_steps;
    khat.push_back(run.khat);
  }
  mc.sr = mission::ComputeSr(khat, p.config.steps);
  auto world = worlds.Get(p);
  WriteFileAtomic((dir / "config.yaml").string(), p.config_yaml);
  experiment::WriteMonteCarloOutputs(dir.string(), *world, p.config, mc, p.scene);
  const fs::path summary = dir / "summary.json";
  nlohmann::json j = nlohmann::json::parse(ReadFile(summary.string()));
  for (const auto& k : TimingKeys()) j.erase(k);
  WriteFileAtomic(summary.string(),
                  j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");

  PointResult pr;
  pr.id = p.id;
  pr.dir = "points/" + p.id;
  pr.params = p.params;
  pr.mc_runs = p.config.mc_runs;
  if (!mc.sr.cumulative.empty()) {
    pr.sr_final = mc.sr.cumulative.back().mean;
    pr.sr_final_lo = mc.sr.cumulative.back().lo;
    pr.sr_final_hi = mc.sr.cumulative.back().hi;
    pr.sr_per_episode_final = mc.sr.per_episode.back().mean;
  }
  pr.mean_khat = mc.sr.mean_khat;
  return pr;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

Json MaybeNumber(double v) { return std::isnan(v) ? Json(nullptr) : Json(v); }

void WriteSweepFiles(const SweepSpec& spec, const SweepOptions& o,
                     const std::vector<PointResult>& points) {
  const fs::path out(o.out_dir);
  std::string csv = "point";
  // Appended piecewise: `"," + string` trips GCC 12's -Wrestrict false positive at -O3.
  for (const auto& k : spec.AxisKeys()) {
    csv += ',';
    csv += CsvField(k);
  }
  csv += ",dir,mc_runs,sr_final,sr_final_lo,sr_final_hi,sr_per_episode_final,mean_khat\n";
  for (const auto& p : points) {
    csv += p.id;
    for (const auto& [k, v] : p.params) {
      csv += ',';
      csv += CsvField(v);
    }
    csv +=
        fmt::format(",{},{},{:.6f},{:.6f},{:.6f},{:.6f},{}\n", p.dir, p.mc_runs, p.sr_final,
                    p.sr_final_lo, p.sr_final_hi, p.sr_per_episode_final,
                    std::isnan(p.mean_khat) ? std::string() : fmt::format("{:.6f}", p.mean_khat));
  }
  WriteFileAtomic((out / "index.csv").string(), csv);

  Json j;
  j["drnsim_version"] = Version();
  j["scene"] = spec.scene;
  j["config"] = spec.config_file;
  j["overrides"] = spec.base_overrides;
  j["zip"] = spec.zip_keys;
  j["grid"] = spec.grid_keys;
  j["points_total"] = points.size();
  j["units_total"] = spec.NumUnits();
  Json list = Json::array();
  for (size_t i = 0; i < points.size(); ++i) {
    const auto& p = points[i];
    Json params = Json::object();
    for (const auto& [k, v] : p.params) params[k] = v;
    list.push_back({{"id", p.id},
                    {"dir", p.dir},
                    {"params", params},
                    {"scene", spec.points[i].scene},
                    {"mc_runs", p.mc_runs},
                    {"config_hash", spec.points[i].config_hash},
                    {"sr_final", p.sr_final},
                    {"sr_final_lo", p.sr_final_lo},
                    {"sr_final_hi", p.sr_final_hi},
                    {"sr_per_episode_final", p.sr_per_episode_final},
                    {"mean_khat", MaybeNumber(p.mean_khat)}});
  }
  j["points"] = list;
  // As SweepPlanJson: bytes of the overrides that are not UTF-8 become U+FFFD.
  WriteFileAtomic((out / "summary.json").string(),
                  j.dump(2, ' ', false, Json::error_handler_t::replace) + "\n");
}

// Progress lines on stderr (rank 0): at every tenth of the units to run.
class Progress {
 public:
  Progress(bool on, int64_t total, int64_t resumed, double start)
      : on_(on), total_(total), resumed_(resumed), start_(start) {}
  void Update(int64_t finished_fresh) {
    if (!on_ || total_ <= resumed_) return;
    const int64_t todo = total_ - resumed_;
    const int64_t tenth = std::min<int64_t>(10, todo) * std::min(finished_fresh, todo) / todo;
    if (tenth <= shown_) return;
    shown_ = tenth;
    const double el = Now() - start_;
    const double eta =
        finished_fresh > 0 ? el / double(finished_fresh) * double(todo - finished_fresh) : 0.0;
    fmt::print(stderr, "  units {}/{} done, {:.1f} s, ETA {:.1f} s\n", resumed_ + finished_fresh,
               total_, el, std::max(0.0, eta));
  }

 private:
  bool on_;
  int64_t total_, resumed_;
  double start_;
  int64_t shown_ = 0;
};

constexpr int64_t kMinNap = 250;   // µs between polls of rank 0 after a message
constexpr int64_t kMaxNap = 4000;  // µs between polls while none comes

int ResolveThreads(const SweepOptions& o, const MpiSession* mpi) {
  if (o.threads > 0) return o.threads;
  if (mpi != nullptr && mpi->active()) return 1;
  return std::max(1u, std::thread::hardware_concurrency());
}

// A rank other than 0: asks rank 0 for units until none is left, then reports.
SweepOutcome RunRemoteRank(const SweepSpec& spec, const SweepOptions& options,
                           const MpiSession& mpi, int threads) {
  const double start = Now();
  if (threads > 1 && !mpi.threads_may_call()) threads = 1;  // MPI_THREAD_FUNNELED at most
  Worlds worlds(threads);
  Executor ex(spec, options, &worlds);
  internal::WorkClient client;
  Failure failure;
  std::atomic<int64_t> reported{0};
  std::function<bool(Unit*)> next = [&](Unit* u) {
    const int64_t now = ex.units_run();
    return client.Next(now - reported.exchange(now), u);
  };
  std::vector<WorkerStats> stats(static_cast<size_t>(threads));
  if (threads == 1) {
    WorkLoop(ex, next, &stats[0], &failure);  // the main thread: MPI_THREAD_FUNNELED suffices
  } else {
    std::vector<std::thread> pool;
    for (size_t i = 0; i < stats.size(); ++i)
      pool.emplace_back([&, i] { WorkLoop(ex, next, &stats[i], &failure); });
    for (auto& t : pool) t.join();
  }
  ex.DieIfDesignated();
  client.Done(RankReport(mpi.rank(), threads, start, stats, ex, worlds, failure)
                  .dump(-1, ' ', false, nlohmann::json::error_handler_t::replace));
  if (auto e = failure.error()) std::rethrow_exception(e);
  SweepOutcome out;
  out.coordinator = false;
  out.ranks = mpi.size();
  out.threads = threads;
  out.units_run = ex.units_run();
  return out;
}

// Rank 0, or the only process: hands out the units, works, and writes the final files.
SweepOutcome RunCoordinator(const SweepSpec& spec, const SweepOptions& options,
                            const MpiSession* mpi, int threads) {
  const double start = Now();
  const int ranks = mpi != nullptr && mpi->active() ? mpi->size() : 1;
  SweepOutcome out;
  out.ranks = ranks;
  out.threads = threads;
  out.units_total = spec.NumUnits();

  Worlds worlds(threads);
  Executor ex(spec, options, &worlds);
  Failure failure;
  std::vector<Unit> pending;
  std::exception_ptr prepare_error;
  try {
    pending = Prepare(spec, options, worlds, &out.units_resumed);
  } catch (...) {
    // The other ranks are waiting for work: tell them there is none, then fail.
    prepare_error = std::current_exception();
  }
  if (options.progress && !prepare_error)
    fmt::print(stderr,
               "drnsim sweep: {} points, {} units ({} stored), {} rank{} x {} thread{}, into {}\n",
               spec.points.size(), out.units_total, out.units_resumed, ranks, ranks == 1 ? "" : "s",
               threads, threads == 1 ? "" : "s", options.out_dir);

  std::atomic<size_t> next_index{0};
  std::function<bool(Unit*)> next = [&](Unit* u) {
    if (failure.stopped()) return false;
    const size_t i = next_index++;
    if (i >= pending.size()) return false;
    *u = pending[i];
    return true;
  };
  std::vector<WorkerStats> stats(static_cast<size_t>(threads));
  std::atomic<int> running{threads};
  std::vector<std::thread> pool;
  for (size_t i = 0; i < stats.size(); ++i)
    pool.emplace_back([&, i] {
      WorkLoop(ex, next, &stats[i], &failure);
      --running;
    });
  std::optional<internal::WorkServer> server;
  if (ranks > 1) server.emplace(ranks);
  int64_t remote_finished = 0;
  Progress progress(options.progress && !prepare_error, out.units_total, out.units_resumed, start);
  // The main thread serves the other ranks. It sleeps between polls so that it costs next
  // to no CPU time: 0.25 ms after a message, doubling up to 4 ms while none comes (a
  // request waits a few milliseconds at most; a unit takes a tenth of a second or more).
  std::chrono::microseconds nap(kMinNap);
  for (;;) {
    const int handled = server ? server->Poll(next, &remote_finished) : 0;
    progress.Update(ex.units_run() + remote_finished);
    if (running.load() == 0 && (!server || server->AllDone())) break;
    nap = !server       ? std::chrono::microseconds(20000)
          : handled > 0 ? std::chrono::microseconds(kMinNap)
                        : std::min(2 * nap, std::chrono::microseconds(kMaxNap));
    std::this_thread::sleep_for(nap);
  }
  for (auto& t : pool) t.join();
  if (prepare_error) std::rethrow_exception(prepare_error);
  if (const int sig = experiment::StopSignal(); sig != 0 && failure.error() == nullptr) {
    // Stopped by a signal (one process; under MPI the launcher ends the ranks): the final
    // files wait for the resume that runs the remaining units.
    int64_t stored = out.units_resumed + ex.units_run();
    if (stored < out.units_total)
      throw experiment::Interrupted(sig, fmt::format("{} of {} units are stored in {}", stored,
                                                     out.units_total, options.out_dir));
  }
  ex.DieIfDesignated();

  // Every rank's report, this one first.
  std::vector<Json> reports{RankReport(0, threads, start, stats, ex, worlds, failure)};
  if (server)
    for (const auto& text : server->reports()) reports.push_back(Json::parse(text));
  std::sort(reports.begin() + 1, reports.end(), [](const auto& a, const auto& b) {
    return a.at("rank").template get<int>() < b.at("rank").template get<int>();
  });
  std::string errors;
  for (const auto& r : reports)
    if (!r.at("error").get<std::string>().empty())
      errors +=
          fmt::format("\n  rank {}: {}", r.at("rank").get<int>(), r.at("error").get<std::string>());
  if (auto e = failure.error(); e && ranks == 1) std::rethrow_exception(e);
  if (!errors.empty())
    throw std::runtime_error(
        "drnsim sweep: units failed (the stored ones are kept; fix the cause "
        "and rerun with --resume):" +
        errors);

  // Timing: the end of the last unit, and how long each worker sat idle before it.
  std::vector<WorkerStats> all;
  double t0 = start;
  for (const auto& r : reports) {
    t0 = std::min(t0, r.at("start").get<double>());
    for (const auto& w : r.at("workers")) all.push_back(StatsFromJson(w));
  }
  double t_end = 0;
  for (const auto& w : all) t_end = std::max(t_end, w.units > 0 ? w.last_end : w.done);
  // Nothing ran (a resume of a finished sweep): no wall time, no idle time to speak of.
  const double wall = UnitsRun(all) > 0 ? std::max(0.0, t_end - t0) : 0.0;
  double idle_sum = 0, startup_sum = 0, busy_sum = 0, unit_cpu = 0;
  int64_t units_run = 0;
  for (const auto& w : all) {
    idle_sum += std::max(0.0, t_end - (w.units > 0 ? w.last_end : w.start));
    startup_sum += std::max(0.0, (w.units > 0 ? w.first_unit : t_end) - t0);
    busy_sum += w.busy_s;
    unit_cpu += w.cpu_s;
    units_run += w.units;
  }
  const double n_workers = std::max<double>(1.0, double(all.size()));
  out.units_run = units_run;
  out.wall_s = wall;
  out.idle_end_fraction = wall > 0 ? idle_sum / n_workers / wall : 0.0;
  if (options.progress)
    fmt::print(stderr, "  every unit done in {:.1f} s; writing the result files\n", wall);

  // The final files, points in parallel on this rank's threads.
  const double assemble_start = Now();
  out.points.resize(spec.points.size());
  {
    std::atomic<size_t> next_point{0};
    Failure assemble_failure;
    auto body = [&] {
      try {
        while (!assemble_failure.stopped()) {
          const size_t i = next_point++;
          if (i >= spec.points.size()) break;
          out.points[i] = AssemblePoint(options, spec.points[i], worlds);
        }
      } catch (...) {
        assemble_failure.Set(std::current_exception());
      }
    };
    std::vector<std::thread> writers;
    for (int i = 1; i < std::min<int>(threads, static_cast<int>(spec.points.size())); ++i)
      writers.emplace_back(body);
    body();
    for (auto& t : writers) t.join();
    if (auto e = assemble_failure.error()) std::rethrow_exception(e);
  }
  WriteSweepFiles(spec, options, out.points);
  const double assemble_s = Now() - assemble_start;

  // timing.json: everything that differs between two identical sweeps.
  reports[0]["cpu_s"] = ProcessCpuSeconds();  // rank 0 including the final files
  double cpu_total = 0;
  Json ranks_json = Json::array();
  std::map<int, std::pair<double, int64_t>> per_point;
  for (const auto& r : reports) {
    cpu_total += r.at("cpu_s").get<double>();
    for (const auto& e : r.at("points")) {
      auto& pp = per_point[e.at(0).get<int>()];
      pp.first += e.at(1).get<double>();
      pp.second += e.at(2).get<int64_t>();
    }
    Json rj = r;
    rj.erase("points");
    rj.erase("error");
    ranks_json.push_back(rj);
  }
  out.cpu_s = cpu_total;
  Json points_json = Json::array();
  for (const auto& p : spec.points) {
    auto it = per_point.find(p.index);
    points_json.push_back({{"id", p.id},
                           {"units_run", it == per_point.end() ? 0 : it->second.second},
                           {"cpu_s", it == per_point.end() ? 0.0 : it->second.first}});
  }
  Json timing{{"drnsim_version", Version()},
              {"ranks", ranks},
              {"threads_per_rank", threads},
              {"workers", all.size()},
              {"units_total", out.units_total},
              {"units_resumed", out.units_resumed},
              {"units_run", units_run},
              {"start", t0},
              {"wall_s", wall},
              {"assemble_s", assemble_s},
              {"cpu_s_total", cpu_total},
              {"cpu_s_units", unit_cpu},
              {"busy_fraction", wall > 0 ? busy_sum / n_workers / wall : 0.0},
              {"idle_end_s_mean", idle_sum / n_workers},
              {"idle_end_fraction", out.idle_end_fraction},
              {"startup_s_mean", startup_sum / n_workers},
              {"world_builds", 0},
              {"world_build_s", 0.0},
              {"rank_detail", ranks_json},
              {"points", points_json}};
  int builds = 0;
  double build_s = 0;
  for (const auto& r : reports) {
    builds += r.at("world_builds").get<int>();
    build_s += r.at("world_build_s").get<double>();
  }
  timing["world_builds"] = builds;
  timing["world_build_s"] = build_s;
  WriteFileAtomic((fs::path(options.out_dir) / "timing.json").string(), timing.dump(2) + "\n");
  return out;
}

}  // namespace

SweepOutcome RunSweep(const SweepSpec& spec, const SweepOptions& options, const MpiSession* mpi) {
  DRNSIM_DEMAND(!options.out_dir.empty());
  const int threads = ResolveThreads(options, mpi);
  if (mpi != nullptr && mpi->active() && mpi->size() > 1 && mpi->rank() != 0)
    return RunRemoteRank(spec, options, *mpi, threads);
  return RunCoordinator(spec, options, mpi, threads);
}

std::string SweepTable(const SweepSpec& spec, const SweepOutcome& outcome) {
  const std::vector<std::string> keys = spec.AxisKeys();
  std::vector<size_t> width;
  width.push_back(5);
  for (const auto& k : keys) width.push_back(k.size());
  for (const auto& p : outcome.points) {
    width[0] = std::max(width[0], p.id.size());
    for (size_t i = 0; i < p.params.size(); ++i)
      width[i + 1] = std::max(width[i + 1], p.params[i].second.size());
  }
  std::string out = fmt::format("{:<{}}", "point", width[0]);
  for (size_t i = 0; i < keys.size(); ++i) out += fmt::format("  {:>{}}", keys[i], width[i + 1]);
  out += fmt::format("  {:>26}  {:>10}\n", "SR final [95% CI]", "mean k_hat");
  constexpr size_t kMaxRows = 50;
  for (size_t n = 0; n < outcome.points.size() && n < kMaxRows; ++n) {
    const auto& p = outcome.points[n];
    out += fmt::format("{:<{}}", p.id, width[0]);
    for (size_t i = 0; i < p.params.size(); ++i)
      out += fmt::format("  {:>{}}", p.params[i].second, width[i + 1]);
    out += fmt::format(
        "  {:>8.3f} [{:.3f}, {:.3f}]  {:>10}\n", p.sr_final, p.sr_final_lo, p.sr_final_hi,
        std::isnan(p.mean_khat) ? std::string("-") : fmt::format("{:.2f}", p.mean_khat));
  }
  if (outcome.points.size() > kMaxRows)
    out += fmt::format("... {} more points in index.csv\n", outcome.points.size() - kMaxRows);
  return out;
}

}  // namespace drnsim::sweep
