// The C++ reference of the Python binding's step rate (docs/performance.md, "Python
// binding"; bench/bench_python.py is the Python side): mission::MissionRun::Step(actions), the
// step behind drnsim.ParallelEnv.step(), on paper-single with M = 2, K = 150, IS recorded in no
// episode, outside actions drawn uniformly in 0..3 from RandomStream(1, {0, 99}) — the very
// sequence bench_python.py sends — and a new episode every K steps. One iteration = one episode
// (BeginEpisode + K steps); items = team steps (one Step call moves every UAV).
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "drnsim/core/random.h"
#include "drnsim/grid/grid_model.h"
#include "drnsim/mission/mission_config.h"
#include "drnsim/mission/mission_run.h"
#include "drnsim/mission/mission_world.h"

namespace {

// Every radar entry traced before the timed loops (docs/performance.md, "World build"): the
// figures time missions, not the lazy cache's first traces.
drnsim::mission::WorldBuildOptions EagerBuild(const drnsim::mission::MissionConfig& config) {
  drnsim::mission::WorldBuildOptions o = drnsim::mission::BuildOptionsOf(config);
  o.radar_cache = drnsim::sensing::RadarCacheFill::kEager;
  return o;
}

using namespace drnsim;

constexpr int kUavs = 2;
constexpr int kSteps = 150;
constexpr int kEpisodes = 100000;  // episodes of one MissionRun before a fresh one
constexpr int kActionRows = 20000;

struct Setup {
  mission::MissionConfig config;
  std::shared_ptr<const mission::MissionWorld> world;
};

const Setup& World(bool noise) {
  static std::unique_ptr<Setup> setups[2];
  auto& s = setups[noise ? 1 : 0];
  if (!s) {
    s = std::make_unique<Setup>();
    s->config = mission::LoadMissionConfig(
        "", {"uavs=" + std::to_string(kUavs), "steps=" + std::to_string(kSteps),
             "episodes=" + std::to_string(kEpisodes), "is_episodes=none", "seed=1",
             std::string("radar.noise=") + (noise ? "on" : "off")});
    s->world = mission::BuildMissionWorld(grid::GridModel::Load("paper-single"), s->config,
                                          EagerBuild(s->config));
  }
  return *s;
}

// Row s of the action sequence: kUavs draws of UniformInt(4), rows in turn.
std::vector<int> Actions() {
  RandomStream r(1, {0, 99});
  std::vector<int> a(static_cast<size_t>(kActionRows) * kUavs);
  for (int& x : a) x = static_cast<int>(r.UniformInt(4));
  return a;
}

void BM_OutsideActionStep(benchmark::State& state) {
  const Setup& s = World(state.range(0) != 0);
  const std::vector<int> actions = Actions();
  auto run = std::make_unique<mission::MissionRun>(*s.world, s.config, 0);
  int64_t steps = 0;
  for (auto _ : state) {
    if (run->episode() == kEpisodes)
      run = std::make_unique<mission::MissionRun>(*s.world, s.config, 0);
    run->BeginEpisode();
    for (int k = 0; k < kSteps; ++k) {
      const size_t row = static_cast<size_t>(steps % kActionRows) * kUavs;
      run->Step(std::span<const int>(actions.data() + row, kUavs));
      ++steps;
    }
    benchmark::DoNotOptimize(run->reward(0));
  }
  state.SetItemsProcessed(steps);
  state.counters["world_build_s"] = s.world->build_s;
  state.SetLabel(std::string("paper-single, M = 2, K = 150, radar noise ") +
                 (state.range(0) ? "on" : "off") + ", items = team steps");
}
BENCHMARK(BM_OutsideActionStep)->ArgName("noise")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
