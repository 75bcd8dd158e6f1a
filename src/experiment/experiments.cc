#include "drnsim/experiment/experiments.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <filesystem>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>

#include "drnsim/core/error.h"
#include "drnsim/core/io.h"
#include "drnsim/core/version.h"
#include "drnsim/experiment/monte_carlo.h"
#include "drnsim/experiment/result_files.h"
#include "drnsim/experiment/run_directory.h"
#include "drnsim/experiment/stop.h"
#include "drnsim/mission/mission_world.h"

namespace drnsim::experiment {
namespace fs = std::filesystem;

const char* ToString(PlotKind k) {
  switch (k) {
    case PlotKind::kTrajectories:
      return "trajectories";
    case PlotKind::kQActions:
      return "q_actions";
    case PlotKind::kQRight:
      return "q_right";
    case PlotKind::kIs:
      return "is";
    case PlotKind::kSrBars:
      return "sr_bars";
    case PlotKind::kOffice:
      return "office";
    default:
      return "sr";
  }
}

namespace {

constexpr const char* kSingle = "paper-single";  // docs/model.md §2, Fig. 3

// The cooperation schemes the figures compare (Fig. 2), with the paper's names. "DC" in
// Figs. 4–12 is DC with BestAbs-Q (Fig. 4 and Fig. 11 captions).
struct Scheme {
  const char* key;     // config value (docs/config.md `cooperation`)
  const char* name;    // legend
  const char* style;   // Fig. 11 caption: IL dashed, CC dot-dashed, DC continuous
  const char* figure;  // panel title
};
constexpr Scheme kIl{"il", "IL", "dashed", "Independent learning (IL)"};
constexpr Scheme kCc{"cc", "CC", "dashdot", "Centralized cooperative learning (CC)"};
constexpr Scheme kDc{"dc_bestabs", "DC", "solid", "Distributed cooperation, BestAbs-Q (DC)"};
constexpr Scheme kSchemes[] = {kIl, kCc, kDc};

// Numbers as they appear in labels and overrides: 0, 0.3, 1, 7.5, 3.75.
std::string Num(double v) { return fmt::format("{}", v); }

std::vector<std::string> Mission(const Scheme& s, double xi, int uavs = 2) {
  return {fmt::format("cooperation={}", s.key), "eta=1", fmt::format("xi={}", Num(xi)),
          fmt::format("uavs={}", uavs)};
}

// Figs. 4–9 show one Monte Carlo realisation (Fig. 4 caption), so those curves fix mc_runs.
std::vector<std::string> OneRun(std::vector<std::string> o) {
  o.insert(o.begin(), "mc_runs=1");
  return o;
}

ExperimentSpec Trajectories(const std::string& name, int fig, double xi) {
  ExperimentSpec e{name,
                   fmt::format("Fig. {}", fig),
                   fmt::format("Trajectories of the last episode (e = N_ep) of one Monte Carlo "
                               "run over the estimated and true maps, M = 2, eta = 1, xi = {}: "
                               "IL (top), CC (middle), DC BestAbs-Q (bottom)",
                               Num(xi)),
                   PlotKind::kTrajectories,
                   {}};
  for (const Scheme& s : kSchemes)
    e.curves.push_back({s.key, kSingle, OneRun(Mission(s, xi)), {s.figure}, s.name, s.name});
  return e;
}

ExperimentSpec QActions(const std::string& name, int fig, double xi) {
  // Figs. 6–7 show the Q-table of Figs. 4–5 bottom: the same mission, so the same run.
  return {name,
          fmt::format("Fig. {}", fig),
          fmt::format("Q-table of each action (right, left, up, down) for DC BestAbs-Q, one "
                      "Monte Carlo run, M = 2, eta = 1, xi = {} (the run of Fig. {} bottom)",
                      Num(xi), fig - 2),
          PlotKind::kQActions,
          {{kDc.key, kSingle, OneRun(Mission(kDc, xi)), {kDc.figure}, kDc.name, kDc.name}}};
}

ExperimentSpec QRight(const std::string& name, int fig, double xi) {
  ExperimentSpec e{name,
                   fmt::format("Fig. {}", fig),
                   fmt::format("Q-table of action right for IL (left), CC (middle) and DC "
                               "BestAbs-Q (right), one Monte Carlo run, M = 2, eta = 1, xi = {}",
                               Num(xi)),
                   PlotKind::kQRight,
                   {}};
  for (const Scheme& s : kSchemes)
    e.curves.push_back({s.key, kSingle, OneRun(Mission(s, xi)), {s.name}, s.name, s.name});
  return e;
}

std::string Rr(double rr) { return fmt::format("radar.range_m={}", Num(rr)); }
const char* RrStyle(double rr) { return rr < 7.5 ? "dashed" : "solid"; }  // Fig. 10 caption

// Fig. 10 plots the IS of episodes 1 and 2 only, and nothing in those episodes depends on
// later ones except ε: Table II (docs/model.md §5) gives episode e the `early` column when 2e <
// N_ep, `late` up to N_ep − 1 and greedy at N_ep. N_ep = 5 is the smallest that keeps episodes 1
// and 2 in `early`, as with the paper's N_ep = 100, so their IS is bit-identical (tested) at 1/20
// of the cost. N_ep = 2 would not do: episode 1 would explore with `late` and episode 2 be
// greedy. first_two_and_last records episodes 1, 2 (and 5).
constexpr int kFig10Episodes = 5;

ExperimentSpec Fig10() {
  ExperimentSpec e{"fig10",
                   "Fig. 10",
                   "IS (eq. 28, mean over UAVs) vs time over the first two episodes, M = 2, "
                   "eta = 1; left: CC with xi in {0, 0.3, 1}; right: xi = 0.3 with IL / CC / "
                   "DC BestAbs-Q; solid RR = 7.5 m, dashed RR = 3.75 m; N_ep = 5 (episodes 1-2 "
                   "as with N_ep = 100)",
                   PlotKind::kIs,
                   {}};
  const std::string left = "CC, different xi", right = "xi = 0.3, different cooperation";
  for (double rr : {7.5, 3.75}) {
    const std::string rr_text = fmt::format("RR {} m", Num(rr));
    auto is_only = [&](std::vector<std::string> o) {
      o.push_back(Rr(rr));
      o.push_back(fmt::format("episodes={}", kFig10Episodes));
      o.push_back("is_episodes=first_two_and_last");
      return o;
    };
    for (double xi : {0.0, 0.3, 1.0}) {
      auto o = is_only(Mission(kCc, xi));
      CurveSpec c{fmt::format("cc_xi{}_rr{}", Num(xi), Num(rr)),
                  kSingle,
                  o,
                  {left},
                  fmt::format("xi = {}", Num(xi)),
                  fmt::format("CC, xi = {}, {}", Num(xi), rr_text),
                  RrStyle(rr)};
      if (xi == 0.3) c.panels.push_back(right);  // the CC curve of the right panel too
      e.curves.push_back(c);
    }
    for (const Scheme& s : {kIl, kDc}) {
      auto o = is_only(Mission(s, 0.3));
      e.curves.push_back({fmt::format("{}_xi0.3_rr{}", s.key, Num(rr)),
                          kSingle,
                          o,
                          {right},
                          s.name,
                          fmt::format("{}, xi = 0.3, {}", s.name, rr_text),
                          RrStyle(rr)});
    }
  }
  return e;
}

ExperimentSpec Fig11() {
  ExperimentSpec e{"fig11",
                   "Fig. 11",
                   "SR vs episode (cumulative, eq. 26, 95 % band), M = 2, eta = 1, xi = 0.3: "
                   "IL dashed, CC dot-dashed, DC BestAbs-Q solid",
                   PlotKind::kSr,
                   {}};
  for (const Scheme& s : kSchemes)
    e.curves.push_back(
        {s.key, kSingle, Mission(s, 0.3), {"M = 2, xi = 0.3"}, s.name, s.name, s.style});
  return e;
}

ExperimentSpec Fig12() {
  ExperimentSpec e{"fig12",
                   "Fig. 12",
                   "SR vs episode, M = 2, eta = 1, xi in {0, 0.3, 1} x IL / CC / DC BestAbs-Q; "
                   "RR = 7.5 m (top) and 3.75 m (bottom)",
                   PlotKind::kSr,
                   {}};
  for (double rr : {7.5, 3.75})
    for (double xi : {0.0, 0.3, 1.0})
      for (const Scheme& s : kSchemes) {
        auto o = Mission(s, xi);
        o.push_back(Rr(rr));
        e.curves.push_back({fmt::format("rr{}_xi{}_{}", Num(rr), Num(xi), s.key),
                            kSingle,
                            o,
                            {fmt::format("RR = {} m", Num(rr))},
                            fmt::format("xi = {}", Num(xi)),
                            fmt::format("xi = {}, {}", Num(xi), s.name),
                            s.style});
      }
  return e;
}

ExperimentSpec Fig13() {
  ExperimentSpec e{"fig13",
                   "Fig. 13",
                   "SR vs episode for the DC schemes MaxQ (eq. 15), BestAbs-Q (eq. 16) and "
                   "Avg-Q (eq. 17), eta = 1, xi = 0.3; solid M = 2, dashed M = 4",
                   PlotKind::kSr,
                   {}};
  const std::pair<const char*, const char*> dc[] = {
      {"dc_maxq", "MaxQ"}, {"dc_bestabs", "BestAbs-Q"}, {"dc_avg", "Avg-Q"}};
  for (int m : {2, 4})
    for (const auto& [key, label] : dc)
      e.curves.push_back({fmt::format("m{}_{}", m, key),
                          kSingle,
                          Mission(Scheme{key, label, "", ""}, 0.3, m),
                          {"DC, xi = 0.3"},
                          label,
                          fmt::format("{}, M = {}", label, m),
                          m == 2 ? "solid" : "dashed"});
  return e;
}

ExperimentSpec Fig14() {
  // The assignment strategies of §6 on the three two-target configurations; the radar range
  // is the paper's default (docs/model.md §8 [choice]: the paper does not say).
  ExperimentSpec e{"fig14",
                   "Fig. 14",
                   "Final SR per task assignment strategy (MAB-UCB, max-RSSI, random) and "
                   "geometric configuration (paper-multi-1/2/3), M = 2, T = 2, DC BestAbs-Q, "
                   "eta = 1, xi = 0.3, RR = 7.5 m",
                   PlotKind::kSrBars,
                   {}};
  const std::pair<const char*, const char*> strategies[] = {
      {"mab", "MAB"}, {"max_rssi", "max-RSSI"}, {"random", "Random"}};
  for (int config = 1; config <= 3; ++config)
    for (const auto& [key, label] : strategies) {
      auto o = Mission(kDc, 0.3);
      o.push_back(Rr(7.5));
      o.push_back(fmt::format("assignment={}", key));
      e.curves.push_back({fmt::format("config{}_{}", config, key),
                          fmt::format("paper-multi-{}", config),
                          o,
                          {fmt::format("Config. #{}", config)},
                          label,
                          fmt::format("{}, config. #{}", label, config)});
    }
  return e;
}

// Beyond the paper: the Fig. 11 and Fig. 14 settings on the real cpr_office building
// (docs/experiments.md). K follows paper-single's ratio: K = 150 for its longest start-target
// path, 25 grid cells (A to S; paper-multi's are 25 and 30), so K = 6 L_max rounded up to a
// multiple of 10, with L_max the longest shortest grid path from any of the scene's eight
// starts (so M = 4 and M = 8 share K) to any of its targets (tested): 45 cells to central_room
// gives K = 270, 66 to east_wing K = 400. N_ep stays the paper's 100 (not scaled: the cost).
// IS is not recorded (it costs a distance transform per UAV and step on the 89 x 51 grid).
constexpr const char* kOfficeOne = "cpr_office-1target";  // central_room only
constexpr const char* kOfficeThree = "cpr_office";        // east_wing, north_room, central_room
constexpr int kOfficeStepsOne = 270;
constexpr int kOfficeStepsThree = 400;
constexpr int kOfficeEpisodes = 100;

std::vector<std::string> OfficeRun(std::vector<std::string> o, int steps) {
  o.push_back(fmt::format("steps={}", steps));
  o.push_back(fmt::format("episodes={}", kOfficeEpisodes));
  o.push_back("is_episodes=none");
  return o;
}

ExperimentSpec Office() {
  ExperimentSpec e{"office",
                   "beyond the paper",
                   fmt::format("The Fig. 11 and Fig. 14 settings on the real cpr_office building, "
                               "M = 4 and 8, eta = 1, xi = 0.3, N_ep = {}: one target "
                               "(central_room, K = {}) with IL / CC / DC BestAbs-Q; three targets "
                               "(K = {}) with MAB / max-RSSI / random assignment, DC BestAbs-Q",
                               kOfficeEpisodes, kOfficeStepsOne, kOfficeStepsThree),
                   PlotKind::kOffice,
                   {}};
  for (int m : {4, 8})
    for (const Scheme& s : kSchemes)
      e.curves.push_back({fmt::format("single_m{}_{}", m, s.key),
                          kOfficeOne,
                          OfficeRun(Mission(s, 0.3, m), kOfficeStepsOne),
                          {fmt::format("One target (central_room), M = {}", m)},
                          s.name,
                          fmt::format("{}, M = {}", s.name, m),
                          s.style});
  const std::pair<const char*, const char*> strategies[] = {
      {"mab", "MAB"}, {"max_rssi", "max-RSSI"}, {"random", "Random"}};
  for (int m : {4, 8})
    for (const auto& [key, label] : strategies) {
      auto o = Mission(kDc, 0.3, m);
      o.push_back(Rr(7.5));
      o.push_back(fmt::format("assignment={}", key));
      e.curves.push_back({fmt::format("multi_m{}_{}", m, key),
                          kOfficeThree,
                          OfficeRun(o, kOfficeStepsThree),
                          {fmt::format("Three targets, M = {}", m)},
                          label,
                          fmt::format("{}, M = {}", label, m)});
    }
  return e;
}

std::vector<ExperimentSpec> AllExperiments() {
  return {Trajectories("fig4", 4, 0.0),
          Trajectories("fig5", 5, 0.3),
          QActions("fig6", 6, 0.0),
          QActions("fig7", 7, 0.3),
          QRight("fig8", 8, 0.0),
          QRight("fig9", 9, 0.3),
          Fig10(),
          Fig11(),
          Fig12(),
          Fig13(),
          Fig14()};
}

// Not part of `all` (its cost: docs/experiments.md).
std::vector<ExperimentSpec> ExtraExperiments() { return {Office()}; }

}  // namespace

std::shared_ptr<const grid::GridModel> WorldCache::Model(const std::string& scene) {
  auto& m = models_[scene];
  if (!m) m = grid::GridModel::Load(scene);
  return m;
}

std::shared_ptr<const mission::MissionWorld> WorldCache::World(
    const std::string& scene, const mission::MissionConfig& config) {
  auto model = Model(scene);
  mission::CheckSceneFitsConfig(*model, config);
  const mission::MissionWorldParams params = mission::WorldParamsOf(config);
  for (const auto& e : worlds_)
    if (e.scene == scene && e.world->params == params) {
      mission::CheckTargetsReachable(*e.world, config);
      return e.world;
    }
  worlds_.push_back({scene, mission::BuildMissionWorld(model, params, config.threads)});
  mission::CheckTargetsReachable(*worlds_.back().world, config);
  return worlds_.back().world;
}

namespace {

// A curve is finished when its summary.json is intact JSON, its config.yaml is the one this
// run would write, every run record is intact and carries that config's hash (so a stale
// summary never counts), and run 0's artifacts match the checksums of its record; otherwise it
// is resumed, which rewrites its end-of-run files.
bool CurveFinished(const fs::path& dir, const std::string& config_yaml, int mc_runs) {
  if (!fs::exists(dir / "summary.json") || !fs::exists(dir / "config.yaml")) return false;
  if (ReadFile((dir / "config.yaml").string()) != config_yaml) return false;
  if (!nlohmann::json::accept(ReadFile((dir / "summary.json").string()))) return false;
  const std::string hash = ConfigHash(config_yaml);
  for (int r = 0; r < mc_runs; ++r) {
    const std::string p = RunRecordPath(dir.string(), r);
    if (!fs::exists(p)) return false;
    try {
      const RunRecord rec = ReadRunRecord(ReadFile(p), p, hash);
      if (r == 0 && (rec.artifacts.empty() || !ArtifactsIntact(dir.string(), rec.artifacts)))
        return false;
    } catch (const InputError&) {
      return false;
    }
  }
  return true;
}

void ReadSummary(const fs::path& dir, CurveOutcome& out) {
  const std::string path = (dir / "summary.json").string();
  try {
    auto j = nlohmann::json::parse(ReadFile(path));
    auto last = [&](const char* key) {
      const auto& v = j.at(key);
      return v.empty() ? 0.0 : v.back().get<double>();
    };
    out.sr_final = last("sr_by_episode");
    out.sr_final_lo = last("sr_by_episode_lo");
    out.sr_final_hi = last("sr_by_episode_hi");
    out.sr_per_episode_final = last("sr_per_episode_by_episode");
    out.wall_s = j.at("wall_s").get<double>();
  } catch (const nlohmann::json::exception& e) {
    ThrowInputError(path, 0, "", fmt::format("a damaged summary ({})", e.what()),
                    "a summary.json written by drnsim (delete it to rerun the curve)");
  }
}

// An experiment ready to run: its configs resolved and its scenes checked.
struct Prepared {
  ExperimentSpec spec;
  ExperimentOptions options;
  std::vector<mission::MissionConfig> configs;
  ExperimentOutcome outcome;
};

// Resolves every curve's config and checks it against its scene (what BuildMissionWorld
// checks), writing nothing.
Prepared Prepare(const ExperimentSpec& spec, const ExperimentOptions& options, WorldCache& cache) {
  DRNSIM_DEMAND(!options.out_dir.empty());
  Prepared p{spec, options, {}, {spec.name, options.out_dir, {}}};
  for (const auto& c : spec.curves) {
    p.configs.push_back(CurveConfig(spec, c, options));
    CurveOutcome co;
    co.label = c.label;
    co.dir = (fs::path(options.out_dir) / c.label).string();
    auto model = cache.Model(c.scene);
    const int uavs = p.configs.back().uavs;
    if (static_cast<int>(model->uav_starts().size()) < uavs || model->targets().empty())
      throw InputError(fmt::format(
          "experiment {}, curve {}: {}", spec.name, c.label,
          FormatInputError(model->spec().file, 0, model->targets().empty() ? "targets" : "uavs",
                           model->targets().empty()
                               ? std::string("no targets")
                               : fmt::format("{} UAV starts for a mission with uavs = {}",
                                             model->uav_starts().size(), uavs),
                           "a scene with at least one target and a start per UAV")));
    for (const auto& t : model->targets()) {
      Eigen::Vector2i xy = model->grid().Coords(t.cell);
      co.targets.push_back({xy.x(), xy.y()});
    }
    p.outcome.curves.push_back(co);
  }
  return p;
}

// Refuses, before anything is written, a directory that holds another experiment or another
// command's results, a fresh run into curve directories that hold results, and a resume of
// curves that hold another config's runs or a damaged record (CheckRunDirectory).
void CheckDirectories(const Prepared& p) {
  const ExperimentSpec& spec = p.spec;
  const fs::path top(p.options.out_dir);
  const fs::path json = top / "experiment.json";
  if (const std::string found = FindResults(top.string()); !found.empty() && found != json.string())
    ThrowInputError(found, 0, "--out",
                    "the results of another drnsim command (a run or a sweep directory)",
                    fmt::format("a new directory for experiment {}", spec.name));
  if (fs::exists(json)) {
    const auto j = nlohmann::json::parse(ReadFile(json.string()), nullptr, false);
    const std::string other =
        j.is_object() && j.contains("experiment") && j["experiment"].is_string()
            ? j["experiment"].get<std::string>()
            : std::string(j.is_object() && j.contains("experiments") ? "a list of experiments (all)"
                                                                     : "a damaged experiment.json");
    if (other != spec.name)
      ThrowInputError(json.string(), 0, "--out", fmt::format("the directory of {}", other),
                      fmt::format("a new directory for experiment {}, or its own", spec.name));
  }
  for (size_t i = 0; i < spec.curves.size(); ++i) {
    const fs::path d = p.outcome.curves[i].dir;
    const std::string yaml = mission::MissionConfigYaml(p.configs[i], spec.curves[i].scene);
    if (!p.options.resume) {
      if (const std::string found = FindResults(d.string()); !found.empty())
        ThrowInputError(d.string(), 0, "--out",
                        fmt::format("a curve directory of experiment {} that already holds "
                                    "results ({})",
                                    spec.name, found),
                        "--resume to continue it, or a new --out");
      continue;
    }
    const bool has_runs = fs::is_directory(d / "runs") && !fs::is_empty(d / "runs");
    if (has_runs && fs::exists(d / "config.yaml") && ReadFile((d / "config.yaml").string()) != yaml)
      ThrowInputError((d / "config.yaml").string(), 0, "--resume",
                      fmt::format("the runs of another config (experiment {}, curve {})", spec.name,
                                  spec.curves[i].label),
                      "the settings of the interrupted run, or a new --out");
    CheckRunDirectory(d.string(), yaml, p.configs[i].mc_runs, /*resume=*/true);
  }
}

// Runs the curves of a checked experiment; finished curves are skipped on resume.
ExperimentOutcome Execute(Prepared& p, WorldCache& cache) {
  const ExperimentSpec& spec = p.spec;
  const ExperimentOptions& options = p.options;
  ExperimentOutcome& outcome = p.outcome;
  const fs::path json = fs::path(options.out_dir) / "experiment.json";
  WriteFileAtomic(json.string(), ExperimentJson(spec, options, &outcome));

  for (size_t i = 0; i < spec.curves.size(); ++i) {
    const CurveSpec& curve = spec.curves[i];
    const mission::MissionConfig& config = p.configs[i];
    CurveOutcome& co = outcome.curves[i];
    const std::string yaml = mission::MissionConfigYaml(config, curve.scene);
    if (options.resume && CurveFinished(co.dir, yaml, config.mc_runs)) {
      ReadSummary(co.dir, co);
      co.skipped = true;
      co.status = "skipped";
      if (options.progress)
        fmt::print(stderr, "[{} {}/{}] {}: finished before, skipped\n", spec.name, i + 1,
                   spec.curves.size(), curve.label);
      continue;
    }
    // A stop signal between curves: the next curve does not start.
    ThrowIfStopRequested();
    if (options.progress)
      fmt::print(stderr, "[{} {}/{}] {}: {} {}\n", spec.name, i + 1, spec.curves.size(),
                 curve.label, curve.scene, fmt::join(CurveOverrides(curve, options), " "));
    try {
      auto world = cache.World(curve.scene, config);
      MonteCarloOptions opt;
      opt.out_dir = co.dir;
      opt.resume = options.resume;
      opt.threads = options.threads;
      opt.progress = options.progress;
      opt.scene_name = curve.scene;
      MonteCarloResult mc = RunMonteCarlo(*world, config, opt);
      WriteMonteCarloOutputs(co.dir, *world, config, mc, curve.scene);
      co.runs_resumed = mc.runs_resumed;
      co.wall_s = mc.wall_s;
      if (!mc.sr.cumulative.empty()) {
        co.sr_final = mc.sr.cumulative.back().mean;
        co.sr_final_lo = mc.sr.cumulative.back().lo;
        co.sr_final_hi = mc.sr.cumulative.back().hi;
        co.sr_per_episode_final = mc.sr.per_episode.back().mean;
      }
      co.status = "done";
    } catch (const InputError& e) {
      throw InputError(
          fmt::format("experiment {}, curve {}: {}", spec.name, curve.label, e.what()));
    } catch (const Interrupted& e) {
      throw Interrupted(e.signal(), fmt::format("experiment {}, curve {}: {}", spec.name,
                                                curve.label, e.detail()));
    }
    WriteFileAtomic(json.string(), ExperimentJson(spec, options, &outcome));
  }
  WriteFileAtomic(json.string(), ExperimentJson(spec, options, &outcome));
  return outcome;
}

ExperimentOutcome RunWith(const ExperimentSpec& spec, const ExperimentOptions& options,
                          WorldCache& cache) {
  Prepared p = Prepare(spec, options, cache);
  CheckDirectories(p);
  return Execute(p, cache);
}

}  // namespace

std::vector<std::string> ExperimentNames() {
  std::vector<std::string> names;
  for (const auto& e : AllExperiments()) names.push_back(e.name);
  return names;
}

std::vector<std::string> ExtraExperimentNames() {
  std::vector<std::string> names;
  for (const auto& e : ExtraExperiments()) names.push_back(e.name);
  return names;
}

ExperimentSpec GetExperiment(const std::string& name) {
  for (auto& e : AllExperiments())
    if (e.name == name) return e;
  for (auto& e : ExtraExperiments())
    if (e.name == name) return e;
  ThrowInputError("experiment", 0, "NAME", fmt::format("'{}'", name),
                  fmt::format("one of: {}, {}, all", fmt::join(ExperimentNames(), ", "),
                              fmt::join(ExtraExperimentNames(), ", ")));
}

std::vector<std::string> CurveOverrides(const CurveSpec& curve, const ExperimentOptions& options) {
  // mc_runs first so that a curve that fixes it (Figs. 4–9: one run) wins over --mc, and the
  // user's --set last so that it wins over everything.
  std::vector<std::string> o{fmt::format("mc_runs={}", options.mc_runs)};
  o.insert(o.end(), curve.overrides.begin(), curve.overrides.end());
  o.insert(o.end(), options.sets.begin(), options.sets.end());
  return o;
}

mission::MissionConfig CurveConfig(const ExperimentSpec& spec, const CurveSpec& curve,
                                   const ExperimentOptions& options) {
  try {
    mission::MissionConfig c = mission::LoadMissionConfig("", CurveOverrides(curve, options));
    c.threads = options.threads;  // not part of the resolved config: results never depend on it
    return c;
  } catch (const InputError& e) {
    std::string msg = e.what();
    // A key of the experiment's own definition that the mission rejects as unknown is a
    // feature this build lacks, not a typo of the user's: say which.
    for (const auto& o : curve.overrides) {
      const std::string key = o.substr(0, o.find('='));
      if (msg.find(fmt::format("key '{}': got an unknown key", key)) != std::string::npos)
        msg += fmt::format(
            " — {} needs the config key '{}', which this build's mission does not support yet",
            spec.name, key);
    }
    throw InputError(fmt::format("experiment {}, curve {}: {}", spec.name, curve.label, msg));
  }
}

void ValidateExperiment(const ExperimentSpec& spec, const ExperimentOptions& options) {
  for (const auto& c : spec.curves) CurveConfig(spec, c, options);
}

ExperimentOutcome RunExperiment(const ExperimentSpec& spec, const ExperimentOptions& options,
                                WorldCache* cache) {
  WorldCache own;
  return RunWith(spec, options, cache ? *cache : own);
}

std::vector<ExperimentOutcome> RunExperiments(const std::vector<std::string>& names,
                                              const ExperimentOptions& options,
                                              std::vector<std::string>* errors_out,
                                              WorldCache* shared_cache) {
  DRNSIM_DEMAND(!options.out_dir.empty());
  WorldCache own;
  WorldCache& cache = shared_cache ? *shared_cache : own;
  std::vector<ExperimentOutcome> outcomes;
  std::vector<std::string> errors;
  nlohmann::json list = nlohmann::json::array();
  for (const auto& name : names) {
    ExperimentSpec spec = GetExperiment(name);
    list.push_back({{"experiment", spec.name}, {"figure", spec.figure}, {"directory", spec.name}});
  }
  nlohmann::json top{{"drnsim_version", Version()}, {"experiments", list}};
  const std::string top_text = top.dump(2) + "\n";

  // An experiment whose curves do not resolve is reported and the others run; but every
  // directory is checked before anything is written, and one that holds other results stops
  // them all.
  std::vector<Prepared> prepared;
  for (const auto& name : names) {
    ExperimentOptions o = options;
    o.out_dir = (fs::path(options.out_dir) / name).string();
    try {
      prepared.push_back(Prepare(GetExperiment(name), o, cache));
    } catch (const InputError& e) {
      if (options.progress) fmt::print(stderr, "drnsim: error: {}\n", e.what());
      errors.push_back(e.what());
    }
  }
  const fs::path top_json = fs::path(options.out_dir) / "experiment.json";
  if (const std::string found = FindResults(options.out_dir);
      !found.empty() && found != top_json.string())
    ThrowInputError(found, 0, "--out",
                    "the results of another drnsim command (a run or a sweep directory)",
                    "a new directory for the experiments");
  if (fs::exists(top_json) && ReadFile(top_json.string()) != top_text)
    ThrowInputError(top_json.string(), 0, "--out",
                    "the directory of another experiment or list of experiments",
                    "a new directory for these experiments, or their own");
  for (const auto& p : prepared) CheckDirectories(p);

  if (!prepared.empty()) WriteFileAtomic(top_json.string(), top_text);
  for (auto& p : prepared) {
    try {
      outcomes.push_back(Execute(p, cache));
    } catch (const InputError& e) {
      if (options.progress) fmt::print(stderr, "drnsim: error: {}\n", e.what());
      errors.push_back(e.what());
    }
  }
  if (errors_out)
    *errors_out = errors;
  else if (!errors.empty())
    throw InputError(fmt::format("{}", fmt::join(errors, "; ")));
  return outcomes;
}

std::string ExperimentJson(const ExperimentSpec& spec, const ExperimentOptions& options,
                           const ExperimentOutcome* outcome) {
  nlohmann::json j;
  j["drnsim_version"] = Version();
  j["experiment"] = spec.name;
  j["figure"] = spec.figure;
  j["description"] = spec.description;
  j["plot"] = ToString(spec.plot);
  j["mc_runs"] = options.mc_runs;
  j["sets"] = options.sets;
  nlohmann::json curves = nlohmann::json::array();
  bool finished = outcome != nullptr;
  for (size_t i = 0; i < spec.curves.size(); ++i) {
    const CurveSpec& c = spec.curves[i];
    nlohmann::json cj{
        {"label", c.label},         {"scene", c.scene},
        {"overrides", c.overrides}, {"effective_overrides", CurveOverrides(c, options)},
        {"directory", c.label},     {"panels", c.panels},
        {"series", c.series},       {"legend", c.legend},
        {"style", c.style}};
    if (outcome && i < outcome->curves.size()) {
      const CurveOutcome& co = outcome->curves[i];
      cj["status"] = co.status;
      cj["targets"] = co.targets;
      if (co.status == "pending") finished = false;
      if (co.status != "pending") {
        cj["sr_final"] = co.sr_final;
        cj["sr_final_lo"] = co.sr_final_lo;
        cj["sr_final_hi"] = co.sr_final_hi;
        cj["sr_per_episode_final"] = co.sr_per_episode_final;
        cj["runs_resumed"] = co.runs_resumed;
        cj["wall_s"] = co.wall_s;
      }
    }
    curves.push_back(cj);
  }
  j["curves"] = curves;
  j["status"] = !outcome ? "defined" : finished ? "finished" : "running";
  return j.dump(2) + "\n";
}

std::string ExperimentTable(const ExperimentOutcome& outcome) {
  size_t w = 5;
  for (const auto& c : outcome.curves) w = std::max(w, c.label.size());
  std::string out =
      fmt::format("{} ({})\n{:<{}}  {:>8}  {:>26}  {:>9}  {:>8}\n", outcome.name, outcome.dir,
                  "curve", w, "status", "SR cumulative [95% CI]", "SR per ep", "wall s");
  for (const auto& c : outcome.curves)
    out += fmt::format("{:<{}}  {:>8}  {:>8.3f} [{:.3f}, {:.3f}]  {:>9.3f}  {:>8.1f}\n", c.label, w,
                       c.status, c.sr_final, c.sr_final_lo, c.sr_final_hi, c.sr_per_episode_final,
                       c.wall_s);
  return out;
}

}  // namespace drnsim::experiment
