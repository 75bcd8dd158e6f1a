#include "run_command.h"

#include <fmt/format.h>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>

#include "common_options.h"
#include "drnsim/core/error.h"
#include "drnsim/experiment/monte_carlo.h"
#include "drnsim/experiment/result_files.h"
#include "drnsim/experiment/run_directory.h"
#include "drnsim/experiment/run_report.h"
#include "drnsim/scene/scene_file.h"
#include "drnsim/sensing/radar_cache_file.h"
#include "stop_handling.h"

namespace drnsim::cli {
namespace fs = std::filesystem;

namespace {
struct RunArgs {
  std::string scene;
  std::string config;
  std::string resume;
  int64_t seed = -1;
  bool no_cache = false;
  CommonOptions common;
};

std::string DefaultOutDir(const std::string& scene) {
  std::time_t t = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", std::localtime(&t));
  std::string base = fs::path(scene).stem().string();
  std::string dir = fmt::format("out/run-{}-{}", base, stamp);
  for (int i = 2; fs::exists(dir); ++i) dir = fmt::format("out/run-{}-{}-{}", base, stamp, i);
  return dir;
}

// The disk cache is a speed-up: a folder that refuses the write costs a warning, not the run.
void SaveCache(const mission::MissionWorld& world) {
  try {
    mission::SaveWorldCache(world);
  } catch (const EnvironmentError& e) {
    fmt::print(stderr, "drnsim: warning: radar cache not saved: {}\n", e.what());
  } catch (const std::filesystem::filesystem_error& e) {
    fmt::print(stderr, "drnsim: warning: radar cache not saved: {}\n", e.what());
  }
}
}  // namespace

void AddRunCommand(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* run = app.add_subcommand(
      "run",
      "Run a Monte Carlo mission (default: paper-single, M = 2, CC, eta = 1, xi = 0.3, "
      "N_MC = 50) and print its success-rate table");
  run->add_option("SCENE", args->scene, "scene file or built-in name (default: paper-single)");
  run->add_option("--config", args->config, "mission config YAML (docs/config.md)");
  AddSetOutThreadsQuiet(run, args->common, "override a config key: key=value (repeatable)",
                        "result directory (default: out/run-SCENE-TIME)",
                        "worker threads (default: all cores)");
  run->add_option("--resume", args->resume,
                  "continue the run stored in this directory (its config.yaml)");
  run->add_option("--seed", args->seed, "random seed (config key seed)");
  AddMc(run, args->common, "Monte Carlo runs (config key mc_runs)");
  run->add_flag("--no-cache", args->no_cache,
                "neither read nor write the radar cache on disk (config key disk_cache: off)");
  run->callback([args] {
    const CommonOptions& common = args->common;
    ValidateCommonOptions(common);
    std::string config_path = args->config;
    std::vector<std::string> sets = common.sets;
    std::string out = common.out;
    const bool resume = !args->resume.empty();
    if (resume) {
      if (!config_path.empty() || !out.empty())
        ThrowInputError("--resume", 0, "", "--resume with --config or --out",
                        "--resume DIR alone (the directory's config.yaml is used)");
      out = args->resume;
      config_path = (fs::path(out) / "config.yaml").string();
      if (!fs::exists(config_path))
        ThrowInputError(config_path, 0, "--resume", "a directory without config.yaml",
                        "a directory written by drnsim run");
    }
    if (args->seed >= 0) sets.push_back(fmt::format("seed={}", args->seed));
    if (common.mc > 0) sets.push_back(fmt::format("mc_runs={}", common.mc));
    mission::MissionConfig config = mission::LoadMissionConfig(config_path, sets);
    if (common.threads > 0) config.threads = common.threads;
    // Stored in config.yaml as a reference that resolves from any working directory (a
    // config file's scene is relative to that file's folder), so view and --resume work
    // from anywhere.
    const std::string scene =
        !args->scene.empty() ? scene::SceneReference(args->scene)
        : !config.scene.empty()
            ? scene::SceneReference(config.scene, fs::path(config_path).parent_path().string())
            : std::string(scene::kDefaultSceneName);
    if (out.empty()) out = DefaultOutDir(scene);
    // The directory first (no write before everything is checked; RunMonteCarlo checks it
    // again): a refused --out fails at once, not after the world build.
    experiment::CheckRunDirectory(out, mission::MissionConfigYaml(config, scene), config.mc_runs,
                                  resume);

    auto model = grid::GridModel::Load(scene);
    if (!common.quiet)
      fmt::print(stderr,
                 "drnsim run: scene {}, M = {}, {}, eta = {}, xi = {}/{}, N_MC = {}, "
                 "N_ep = {}, K = {}, radar {} m noise {}, {} mode\n",
                 model->spec().name, config.uavs, learning::ToString(config.cooperation.scheme),
                 config.reward.eta, config.reward.xi1, config.reward.xi2, config.mc_runs,
                 config.episodes, config.steps, config.radar_range_m,
                 config.radar_noise ? "on" : "off", mission::ToString(config.mode));
    mission::WorldBuildOptions build = mission::BuildOptionsOf(config);
    build.progress = !common.quiet;
    if (config.disk_cache && !args->no_cache) build.disk_cache_dir = sensing::DefaultCacheDir();
    auto world = mission::BuildMissionWorld(model, config, build);
    for (const auto& w : experiment::PreRunWarnings(*world, config))
      fmt::print(stderr, "warning: {}\n", w);
    experiment::MonteCarloOptions opt;
    opt.out_dir = out;
    opt.resume = resume;
    opt.threads = config.threads;
    opt.progress = !common.quiet;
    opt.scene_name = scene;
    // From here on SIGINT and SIGTERM stop cleanly (before, nothing is written: they kill).
    experiment::InstallStopHandlers();
    experiment::MonteCarloResult mc;
    try {
      mc = experiment::RunMonteCarlo(*world, config, opt);
    } catch (const experiment::Interrupted& e) {
      SaveCache(*world);  // what the stopped runs traced serves the resumed ones
      ExitInterrupted(e, ShellCommand({"drnsim", "run", "--resume", out}));
    }
    SaveCache(*world);
    experiment::WriteMonteCarloOutputs(out, *world, config, mc, scene);
    fmt::print("{}", experiment::SrTable(mc, config));
    const experiment::RunReport report = experiment::MakeRunReport(mc, *world, config);
    fmt::print("{}", experiment::RunReportText(report, mc));
    fmt::print("{}; {} UAV-steps in {:.2f} s ({:.0f} UAV-steps/s); results in {}\n",
               experiment::WorldBuildLine(*world), mc.uav_steps, mc.wall_s,
               mc.wall_s > 0 ? double(mc.uav_steps) / mc.wall_s : 0.0, out);
    std::fflush(stdout);
    for (const auto& w : report.warnings) fmt::print(stderr, "warning: {}\n", w);
  });
}

}  // namespace drnsim::cli
