// End-to-end missions on small worlds: learning finds the shortest path, cooperation
// invariants, determinism across thread counts, resume equivalence.
#include <gtest/gtest.h>

#include <filesystem>

#include "drnsim/core/io.h"
#include "drnsim/experiment/monte_carlo.h"
#include "drnsim/experiment/result_files.h"
#include "drnsim/mission/mission.h"
#include "drnsim/scene/scene_file.h"
#include "test_support.h"

namespace drnsim::mission {
namespace {

// A straight corridor: UAV at the west end, target at the east end (6 m apart).
const char* kCorridor = R"(name: corridor
geometry:
  plans:
    - ascii: |
        ##############
        #A..........S#
        ##############
      wall_height_m: 3
grid: {cell_m: 0.5, altitude_m: 1.5}
uavs:
  - {mark: A}
targets:
  - {mark: S}
)";

// A room for two UAVs.
const char* kRoom = R"(name: room
geometry:
  plans:
    - ascii: |
        ##########
        #A......S#
        #........#
        #B.......#
        ##########
grid: {cell_m: 0.5, altitude_m: 1.5}
uavs:
  - {mark: A}
  - {mark: B}
targets:
  - {mark: S}
)";

std::shared_ptr<const grid::GridModel> Model(const char* yaml) {
  scene::Scene s;
  s.spec = scene::ParseSceneString(yaml, "test.yaml", ".");
  s.soup = scene::BuildGeometry(s.spec);
  return grid::GridModel::FromScene(std::move(s));
}

MissionConfig Config(std::vector<std::string> sets) { return LoadMissionConfig("", sets); }

TEST(Mission, GreedyLastEpisodeOnACorridorIsAShortestPath) {
  auto model = Model(kCorridor);
  MissionConfig c = Config(
      {"uavs=1", "cooperation=il", "xi=0", "episodes=40", "steps=30", "mc_runs=1", "seed=3"});
  auto world = BuildMissionWorld(model, c);
  RunArtifacts a;
  RunResult r = RunMission(*world, c, 0, &a);
  ASSERT_EQ(a.trajectories.size(), 1u);
  const auto& tr = a.trajectories[0];
  const auto& g = world->grid();
  const Eigen::Vector3d target = model->targets()[0].position_m;
  // The greedy (ε = 0) last episode must head straight east until the target is within the
  // success distance (2 m): every move before that is +x.
  size_t k = 0;
  while (k + 1 < tr.size() && (g.Centre_m(tr[k]) - target).norm() > 2.0) {
    EXPECT_EQ(g.Coords(tr[k + 1]).x(), g.Coords(tr[k]).x() + 1) << "step " << k + 1;
    ++k;
  }
  // Start at x = 1; arriving within 2 m of x = 12 takes at least 7 moves; it was reached.
  EXPECT_GE(k, 7u);
  EXPECT_LT(k, 12u);
  EXPECT_GT(r.khat.back(), 0);
  EXPECT_LE(r.khat.back(), static_cast<int>(k) + 3);
}

TEST(Mission, CentralisedWithOneUavEqualsIndependent) {
  auto model = Model(kCorridor);
  auto base = std::vector<std::string>{"uavs=1", "episodes=6", "steps=20", "seed=9"};
  MissionConfig cc = Config(base), il = Config(base);
  cc.cooperation.scheme = learning::CooperationScheme::kCentralized;
  il.cooperation.scheme = learning::CooperationScheme::kIndependent;
  auto world = BuildMissionWorld(model, cc);
  RunArtifacts a_cc, a_il;
  RunResult r_cc = RunMission(*world, cc, 0, &a_cc);
  RunResult r_il = RunMission(*world, il, 0, &a_il);
  EXPECT_EQ(r_cc.khat, r_il.khat);
  EXPECT_EQ(r_cc.is_mean_uav, r_il.is_mean_uav);
  EXPECT_EQ(a_cc.trajectories, a_il.trajectories);
  auto q1 = a_cc.q.table(0).values(), q2 = a_il.q.table(0).values();
  EXPECT_TRUE(std::equal(q1.begin(), q1.end(), q2.begin(), q2.end()));
}

TEST(Mission, DistributedFullSharingMakesAllTablesEqual) {
  auto model = Model(kRoom);
  for (const char* scheme : {"dc_maxq", "dc_bestabs"}) {
    MissionConfig c = Config({std::string("cooperation=") + scheme, "episodes=3", "steps=25"});
    auto world = BuildMissionWorld(model, c);
    RunArtifacts a;
    RunMission(*world, c, 0, &a);
    ASSERT_EQ(a.q.num_tables(), 2);
    auto q0 = a.q.table(0).values(), q1 = a.q.table(1).values();
    EXPECT_TRUE(std::equal(q0.begin(), q0.end(), q1.begin(), q1.end())) << scheme;
    double sum = 0;
    for (double v : q0) sum += std::abs(v);
    EXPECT_GT(sum, 0) << scheme;  // it learned something
  }
  // Independent learners do not end with equal tables.
  MissionConfig il = Config({"cooperation=il", "episodes=3", "steps=25"});
  auto world = BuildMissionWorld(model, il);
  RunArtifacts a;
  RunMission(*world, il, 0, &a);
  auto q0 = a.q.table(0).values(), q1 = a.q.table(1).values();
  EXPECT_FALSE(std::equal(q0.begin(), q0.end(), q1.begin(), q1.end()));
}

TEST(Mission, ResultsAreIdenticalForAnyThreadCount) {
  auto model = Model(kRoom);
  MissionConfig c =
      Config({"cooperation=dc_bestabs", "episodes=4", "steps=30", "mc_runs=6", "is_episodes=all"});
  auto world = BuildMissionWorld(model, c);
  experiment::MonteCarloOptions one, two;
  one.threads = 1;
  two.threads = 2;
  auto a = experiment::RunMonteCarlo(*world, c, one);
  auto b = experiment::RunMonteCarlo(*world, c, two);
  ASSERT_EQ(a.runs.size(), b.runs.size());
  for (size_t r = 0; r < a.runs.size(); ++r) {
    EXPECT_EQ(a.runs[r].khat, b.runs[r].khat) << r;
    EXPECT_EQ(a.runs[r].is_mean_uav, b.runs[r].is_mean_uav) << r;  // bit for bit
    EXPECT_EQ(a.runs[r].is_team, b.runs[r].is_team) << r;
  }
  // Different runs are different draws.
  EXPECT_NE(a.runs[0].is_mean_uav, a.runs[1].is_mean_uav);
}

TEST(Mission, ResumeGivesTheUninterruptedResult) {
  auto model = Model(kRoom);
  MissionConfig c = Config({"episodes=4", "steps=30", "mc_runs=5"});
  auto world = BuildMissionWorld(model, c);
  std::string dir = test::TempDir();
  experiment::MonteCarloOptions full;
  full.out_dir = dir + "/full";
  auto a = experiment::RunMonteCarlo(*world, c, full);
  experiment::WriteMonteCarloOutputs(full.out_dir, *world, c, a, "room");

  // An "interrupted" run: runs 1 and 3 never finished (their records are missing).
  experiment::MonteCarloOptions part = full;
  part.out_dir = dir + "/part";
  experiment::RunMonteCarlo(*world, c, part);
  std::filesystem::remove(part.out_dir + "/runs/run_00001.json");
  std::filesystem::remove(part.out_dir + "/runs/run_00003.json");
  part.resume = true;
  auto b = experiment::RunMonteCarlo(*world, c, part);
  EXPECT_EQ(b.runs_resumed, 3);
  experiment::WriteMonteCarloOutputs(part.out_dir, *world, c, b, "room");
  EXPECT_EQ(ReadFile(full.out_dir + "/sr.csv"), ReadFile(part.out_dir + "/sr.csv"));
  EXPECT_EQ(ReadFile(full.out_dir + "/is.csv"), ReadFile(part.out_dir + "/is.csv"));
  for (int r = 0; r < 5; ++r) {
    std::string name = "/runs/run_0000" + std::to_string(r) + ".json";
    EXPECT_EQ(ReadFile(full.out_dir + name), ReadFile(part.out_dir + name)) << r;
  }
  // A fresh run into a directory with records is refused; resuming another config too.
  part.resume = false;
  EXPECT_THROW(experiment::RunMonteCarlo(*world, c, part), InputError);
  MissionConfig other = c;
  other.seed = 77;
  part.resume = true;
  EXPECT_THROW(experiment::RunMonteCarlo(*world, other, part), InputError);
}

TEST(Mission, NoiselessRadarIsDeterministicAcrossRuns) {
  auto model = Model(kCorridor);
  MissionConfig c = Config(
      {"uavs=1", "episodes=2", "steps=10", "radar.noise=off", "xi=1", "eta=0", "cooperation=il"});
  auto world = BuildMissionWorld(model, c);
  // With the radar noiseless and η = 0 the rewards still depend on exploration, but the
  // world's scan vectors are fixed: two UAV paths that coincide see identical maps.
  RunArtifacts a, b;
  RunMission(*world, c, 0, &a);
  RunMission(*world, c, 0, &b);
  EXPECT_EQ(a.belief_probability, b.belief_probability);
  EXPECT_EQ(a.rewards, b.rewards);
}

}  // namespace
}  // namespace drnsim::mission
