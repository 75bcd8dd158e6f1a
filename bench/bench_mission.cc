// Mission benchmarks (docs/performance.md, "Mission and assignment benchmarks"):
//  (a) UAV-steps per CPU second of a grid-mode mission: mission::RunMission on paper-single,
//      M = 2, one Monte Carlo run of N_ep = 10 episodes × K = 150 steps per iteration, with the
//      radar noise on and off. The world (traversability, radar cache, LOS cache, footprints)
//      is built once per setting, outside the timed loop.
//  (b) The cost of one MAB-UCB assignment instant for M = T = 4 (24 arms):
//      learning::TaskBandits::Select + Arms + Update on a 4-target available set, and its share
//      of the mission time: assignment instants come every 20 steps, so one instant is compared
//      with 20 × M UAV-steps (the target: under 5 %).
//      BM_AssignmentVsMission times both in one benchmark, alternating one mission run and a
//      batch of instants and measuring each in thread CPU time, so that the host's drift cancels
//      out of the ratio.
//  (c) Flight mode (docs/flight.md): one Monte Carlo run of 1 episode × K = 30 steps per
//      iteration on paper-single with M = 2 (the scene's starts) and M = 16 (starts spread over
//      the free cells), radar noise on, sensing at the true poses. Counters: UAV-steps per CPU
//      second, physics steps per CPU second and the real-time factor (simulated seconds per
//      CPU second; target ≥ 300 for M = 2).
#include <benchmark/benchmark.h>

#include <time.h>

#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "bench_timing.h"
#include "drnsim/core/random.h"
#include "drnsim/grid/grid_model.h"
#include "drnsim/learning/bandit.h"
#include "drnsim/mission/mission.h"
#include "drnsim/mission/mission_config.h"
#include "drnsim/mission/mission_world.h"
#include "drnsim/scene/scene_file.h"

namespace {

// Every radar entry traced before the timed loops (docs/performance.md, "World build"): the
// figures time missions, not the lazy cache's first traces.
drnsim::mission::WorldBuildOptions EagerBuild(const drnsim::mission::MissionConfig& config) {
  drnsim::mission::WorldBuildOptions o = drnsim::mission::BuildOptionsOf(config);
  o.radar_cache = drnsim::sensing::RadarCacheFill::kEager;
  return o;
}

using drnsim::bench::ThreadCpuSeconds;

using namespace drnsim;

constexpr int kEpisodes = 10;
constexpr int kAssignEvery = 20;  // MissionConfig::assign_every's default
constexpr int kAssignUavs = 4, kAssignTargets = 4;

struct MissionSetup {
  mission::MissionConfig config;
  std::shared_ptr<const mission::MissionWorld> world;
};

// paper-single, M = 2, N_ep = 10, K = 150; IS recorded in no episode (with 10 episodes the
// default "first two and last" would record 3 in 10 instead of 3 in 100).
const MissionSetup& Mission(bool noise) {
  static std::array<std::unique_ptr<MissionSetup>, 2> setups;
  auto& s = setups[noise ? 1 : 0];
  if (!s) {
    s = std::make_unique<MissionSetup>();
    s->config = mission::LoadMissionConfig(
        "", {"uavs=2", "episodes=" + std::to_string(kEpisodes), "steps=150", "is_episodes=none",
             std::string("radar.noise=") + (noise ? "on" : "off")});
    s->world = mission::BuildMissionWorld(grid::GridModel::Load("paper-single"), s->config,
                                          EagerBuild(s->config));
  }
  return *s;
}

// (a) One Monte Carlo run per iteration (runs 0, 1, 2, … in turn); items = UAV-steps.
void BM_Mission(benchmark::State& state) {
  const MissionSetup& s = Mission(state.range(0) != 0);
  int64_t uav_steps = 0;
  int run = 0;
  for (auto _ : state) {
    const mission::RunResult r = mission::RunMission(*s.world, s.config, run++ % 8);
    uav_steps += r.uav_steps;
    benchmark::DoNotOptimize(r.khat.data());
  }
  state.SetItemsProcessed(uav_steps);
  state.counters["world_build_s"] = s.world->build_s;
  state.SetLabel(std::string("paper-single, M = 2, 10 episodes, radar noise ") +
                 (state.range(0) ? "on" : "off") + ", items = UAV-steps");
}
BENCHMARK(BM_Mission)->ArgName("noise")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// One assignment instant: Select on the available set, read the chosen arm's association,
// Update with a reward (as RunMission does when it closes the arm at the next instant).
struct AssignmentBench {
  learning::TaskBandits bandits{kAssignUavs, kAssignTargets, learning::UcbParams{}};
  std::array<int, kAssignTargets> available{0, 1, 2, 3};
  RandomStream rng{1, {0, 99}};
  std::vector<double> rewards;
  size_t next = 0;
  AssignmentBench() {
    bandits.Prepare(available);
    RandomStream r(2, {0, 98});
    rewards.resize(4096);
    for (double& x : rewards) x = r.Uniform01();
  }
  int Instant() {
    const int arm = bandits.Select(available, rng);
    const int first = bandits.Arms(available)[static_cast<size_t>(arm)].target_of_uav[0];
    bandits.Update(available, arm, rewards[next]);
    next = (next + 1) % rewards.size();
    return arm + first;
  }
};

// (b) The instant alone; items = instants.
void BM_AssignmentInstant(benchmark::State& state) {
  AssignmentBench a;
  for (auto _ : state) benchmark::DoNotOptimize(a.Instant());
  state.SetItemsProcessed(state.iterations());
  state.counters["arms"] = static_cast<double>(a.bandits.Arms(a.available).size());
  state.SetLabel("M = T = 4, 24 arms, items = instants");
}
BENCHMARK(BM_AssignmentInstant)->Unit(benchmark::kNanosecond);

// (b) Paired: per iteration one mission run (noise per range(0)) and 20,000 instants, each timed
// in thread CPU time. Counters: ns per UAV-step, ns per instant, and
// assign_share = instant / (20 × M UAV-steps), M = 4.
void BM_AssignmentVsMission(benchmark::State& state) {
  const MissionSetup& s = Mission(state.range(0) != 0);
  AssignmentBench a;
  constexpr int kInstants = 20000;
  double mission_s = 0, assign_s = 0;
  int64_t uav_steps = 0, instants = 0;
  int run = 0;
  for (auto _ : state) {
    double t0 = ThreadCpuSeconds();
    const mission::RunResult r = mission::RunMission(*s.world, s.config, run++ % 8);
    double t1 = ThreadCpuSeconds();
    mission_s += t1 - t0;
    uav_steps += r.uav_steps;
    int sink = 0;
    t0 = ThreadCpuSeconds();
    for (int i = 0; i < kInstants; ++i) sink += a.Instant();
    t1 = ThreadCpuSeconds();
    benchmark::DoNotOptimize(sink);
    assign_s += t1 - t0;
    instants += kInstants;
  }
  const double step_ns = 1e9 * mission_s / static_cast<double>(uav_steps);
  const double instant_ns = 1e9 * assign_s / static_cast<double>(instants);
  state.counters["uav_step_ns"] = step_ns;
  state.counters["instant_ns"] = instant_ns;
  state.counters["assign_share"] = instant_ns / (kAssignEvery * kAssignUavs * step_ns);
  state.SetLabel(std::string("radar noise ") + (state.range(0) ? "on" : "off") +
                 ", share = instant / (20 x 4 UAV-steps)");
}
BENCHMARK(BM_AssignmentVsMission)->ArgName("noise")->Arg(1)->Arg(0)->Unit(benchmark::kMillisecond);

// (c) paper-single with M starts: the scene's own for M ≤ 2, else M free cells spread evenly
// over the grid's free cells (every ⌊N_free / M⌋-th), heading 0.
const MissionSetup& FlightMission(int m) {
  static std::array<std::unique_ptr<MissionSetup>, 2> setups;
  auto& s = setups[m <= 2 ? 0 : 1];
  if (!s) {
    s = std::make_unique<MissionSetup>();
    s->config =
        mission::LoadMissionConfig("", {"uavs=" + std::to_string(m), "episodes=1", "steps=30",
                                        "is_episodes=none", "mode=flight", "cooperation=il"});
    scene::Scene sc = scene::LoadScene("paper-single");
    if (m > 2) {
      auto probe = grid::GridModel::FromScene(sc);
      const auto& free = probe->grid().free_cells();
      sc.spec.uavs.clear();
      for (int i = 0; i < m; ++i) {
        scene::UavStart u;
        u.at.cell = probe->grid().Coords(free[static_cast<size_t>(i) * (free.size() / m)]);
        sc.spec.uavs.push_back(u);
      }
    }
    s->world = mission::BuildMissionWorld(grid::GridModel::FromScene(std::move(sc)), s->config,
                                          EagerBuild(s->config));
  }
  return *s;
}

void BM_FlightMission(benchmark::State& state) {
  const int m = static_cast<int>(state.range(0));
  const MissionSetup& s = FlightMission(m);
  int64_t uav_steps = 0, physics_steps = 0;
  double cpu_s = 0;
  int run = 0;
  for (auto _ : state) {
    const double t0 = ThreadCpuSeconds();
    const mission::RunResult r = mission::RunMission(*s.world, s.config, run++ % 8);
    cpu_s += ThreadCpuSeconds() - t0;
    uav_steps += r.uav_steps;
    physics_steps += r.physics_steps;
    benchmark::DoNotOptimize(r.khat.data());
  }
  const double rate = s.world->model->spec().flight.physics_rate_hz;
  state.SetItemsProcessed(uav_steps);
  state.counters["physics_steps_per_cpu_s"] = static_cast<double>(physics_steps) / cpu_s;
  state.counters["real_time_factor"] = static_cast<double>(physics_steps) / rate / cpu_s;
  state.counters["sim_s_per_step"] =
      static_cast<double>(physics_steps) / rate / static_cast<double>(uav_steps / m);
  state.SetLabel("paper-single flight mode, noise on, items = UAV-steps");
}
BENCHMARK(BM_FlightMission)->ArgName("M")->Arg(2)->Arg(16)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
