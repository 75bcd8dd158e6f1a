// What a run says about itself (run_report.h): fractions and warnings from hand-made run results,
// the K-versus-distance warning at its boundary, and the new per-run counters of a real mission
// against its trajectory.
#include "drnsim/experiment/run_report.h"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "drnsim/mission/mission.h"
#include "drnsim/scene/scene_file.h"

namespace drnsim::experiment {
namespace {

// A straight corridor: UAV A at the west end, targets S (12 moves east) and T (6 moves east).
const char* kCorridor = R"(name: corridor
geometry:
  plans:
    - ascii: |
        ################
        #A.....T......S#
        ################
grid: {cell_m: 0.5, altitude_m: 1.5}
uavs:
  - {mark: A}
targets:
  - {mark: S, name: far}
  - {mark: T, name: near}
)";

std::shared_ptr<const grid::GridModel> Model(const char* yaml) {
  scene::Scene s;
  s.spec = scene::ParseSceneString(yaml, "corridor.yaml", ".");
  s.soup = scene::BuildGeometry(s.spec);
  return grid::GridModel::FromScene(std::move(s));
}

mission::MissionConfig Config(std::vector<std::string> sets) {
  sets.push_back("uavs=1");
  return mission::LoadMissionConfig("", sets);
}

bool Mentions(const std::vector<std::string>& warnings, const std::string& text) {
  for (const auto& w : warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

// Two runs of 2 episodes, 2 targets, built by hand: fractions counted by hand.
TEST(RunReport, FractionsAndWarningsFromHandMadeRuns) {
  const auto world = mission::BuildMissionWorld(
      Model(kCorridor), Config({"episodes=2", "mc_runs=2", "radar.noise=off"}));
  const auto config = Config({"episodes=2", "mc_runs=2", "radar.noise=off"});
  MonteCarloResult mc;
  mission::RunResult a, b;
  a.num_targets = b.num_targets = 2;
  a.khat = {-1, -1};
  b.khat = {-1, -1};
  // [episode][target]: 'far' never found, 'near' found in 3 of 4 episodes.
  a.found_step = {-1, 5, -1, 7};
  b.found_step = {-1, 4, -1, -1};
  a.target_decoded_episodes = {0, 2};
  b.target_decoded_episodes = {0, 2};
  a.cells_visited = 6;
  b.cells_visited = 8;
  a.uav_steps = b.uav_steps = 100;
  a.refused_moves = 60;
  b.refused_moves = 50;
  mc.runs = {a, b};
  const RunReport r = MakeRunReport(mc, *world, config);
  ASSERT_EQ(r.targets.size(), 2u);
  EXPECT_EQ(r.targets[0].name, "far");
  EXPECT_DOUBLE_EQ(r.targets[0].found_fraction, 0.0);
  EXPECT_DOUBLE_EQ(r.targets[0].decoded_fraction, 0.0);
  EXPECT_DOUBLE_EQ(r.targets[1].found_fraction, 0.75);
  EXPECT_DOUBLE_EQ(r.targets[1].decoded_fraction, 1.0);
  EXPECT_EQ(r.reachable_free_cells, 14);
  EXPECT_DOUBLE_EQ(r.mean_cells_visited, 7.0);
  EXPECT_DOUBLE_EQ(r.visited_reachable_fraction, 0.5);
  EXPECT_DOUBLE_EQ(r.refused_fraction, 0.55);
  EXPECT_EQ(r.successful_episodes, 0);
  EXPECT_EQ(r.episodes, 4);
  EXPECT_TRUE(Mentions(r.warnings, "target 'far' was never decoded in any of the 4 episodes"));
  EXPECT_FALSE(Mentions(r.warnings, "'near'"));
  EXPECT_TRUE(Mentions(r.warnings, "55 % of the UAV-steps were moves refused"));
  EXPECT_FALSE(Mentions(r.warnings, "never all of them in one"));
  const std::string text = RunReportText(r, mc);
  EXPECT_NE(text.find("no episode succeeded in 4 episodes (mean k_hat undefined)"),
            std::string::npos)
      << text;
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;

  // Negative controls: 'far' decoded and found once, fewer refusals — the warnings go, and
  // "never all in one" appears (each target found somewhere, no episode with both).
  mc.runs[0].target_decoded_episodes = {1, 2};
  mc.runs[0].found_step = {3, -1, -1, 7};
  mc.runs[0].refused_moves = 10;
  const RunReport r2 = MakeRunReport(mc, *world, config);
  EXPECT_FALSE(Mentions(r2.warnings, "never decoded"));
  EXPECT_FALSE(Mentions(r2.warnings, "refused"));
  EXPECT_TRUE(Mentions(r2.warnings, "never all of them in one"));
}

// 'far' is 13 moves from A; success within 2 m = 4 cells short: hopeless iff K < 9.
TEST(RunReport, PreRunWarningAtItsBoundary) {
  const auto model = Model(kCorridor);
  const auto short_k = Config({"steps=8", "radar.noise=off"});
  const auto world = mission::BuildMissionWorld(model, short_k);
  const auto w8 = PreRunWarnings(*world, short_k);
  ASSERT_EQ(w8.size(), 1u);
  EXPECT_NE(w8[0].find("target 'far' is 13 moves"), std::string::npos) << w8[0];
  EXPECT_TRUE(PreRunWarnings(*world, Config({"steps=9", "radar.noise=off"})).empty());
}

// A real mission: cells_visited equals the distinct cells of the one episode's trajectory, and a
// target decoded at the start counts in its episode.
TEST(RunReport, MissionCountsVisitedCellsAndDecodedEpisodes) {
  const auto model = Model(kCorridor);
  const auto config = Config({"episodes=1", "steps=6", "radar.noise=off"});
  const auto world = mission::BuildMissionWorld(model, config);
  mission::RunArtifacts art;
  const mission::RunResult r = mission::RunMission(*world, config, 0, &art);
  const std::set<grid::CellId> cells(art.trajectories[0].begin(), art.trajectories[0].end());
  EXPECT_EQ(r.cells_visited, static_cast<int64_t>(cells.size()));
  EXPECT_GE(r.cells_visited, 2);  // it moved at least once (walls re-select)
  ASSERT_EQ(r.target_decoded_episodes.size(), 2u);
  EXPECT_EQ(r.target_decoded_episodes[1], 1) << "'near' is 6 cells away in line of sight";
}

}  // namespace
}  // namespace drnsim::experiment
