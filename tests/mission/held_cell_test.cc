// A move refused by another UAV (docs/model.md §5.5, config `held_cell`) and the update of a UAV
// whose target was just found (§6.1, config `found_target_update`), on small corridors where
// every move is known in advance: the Q rows are set by hand and the last episode is greedy.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "drnsim/experiment/monte_carlo.h"
#include "drnsim/mission/mission.h"
#include "drnsim/mission/mission_run.h"
#include "drnsim/scene/scene_file.h"

namespace drnsim::mission {
namespace {

using grid::Action;

std::shared_ptr<const grid::GridModel> Model(const std::string& yaml) {
  scene::Scene s;
  s.spec = scene::ParseSceneString(yaml, "test.yaml", ".");
  s.soup = scene::BuildGeometry(s.spec);
  return grid::GridModel::FromScene(std::move(s));
}

// A one-cell-wide corridor holding the plan's row (marks A, B: UAV starts; S: the target).
std::string Corridor(const std::string& row) {
  const std::string wall(row.size() + 2, '#');
  return "name: corridor\ngeometry:\n  plans:\n    - ascii: |\n        " + wall + "\n        #" +
         row + "#\n        " + wall +
         "\n      wall_height_m: 3\ngrid: {cell_m: 0.5, altitude_m: 1.5}\nuavs:\n  - {mark: A}\n"
         "  - {mark: B}\ntargets:\n  - {mark: S}\n";
}

// One greedy episode (episodes = 1: ε = 0, Table II's last episode), independent learners, a
// noiseless radar (the moves do not depend on it).
MissionConfig Greedy(const std::string& held_cell, int steps) {
  return LoadMissionConfig(
      "", {"uavs=2", "cooperation=il", "episodes=1", "mc_runs=1", fmt::format("steps={}", steps),
           "radar.noise=off", "held_cell=" + held_cell});
}

int X(const MissionWorld& w, grid::CellId c) { return w.grid().Coords(c).x(); }

// UAV 0 prefers `a0` at its start, UAV 1 `a1` at its (Q = 5 against 0 for the other actions).
void Prefer(MissionRun& run, Action a0, Action a1) {
  run.q_tables().table(0).at(0, run.cell(0), static_cast<int>(a0)) = 5.0;
  run.q_tables().table(1).at(0, run.cell(1), static_cast<int>(a1)) = 5.0;
}

// Two UAVs side by side in a corridor, each greedily choosing the other's cell: the freeze of
// the literal rule (every move refused, no Q update, so the same choice at every step), which
// re-selection breaks at the first step, each UAV taking its one open move.
TEST(HeldCell, BlockedSwapFreezesWithStayAndMovesWithReselect) {
  const auto model = Model(Corridor("S..AB...."));
  const int kSteps = 30;
  {
    const MissionConfig c = Greedy("stay", kSteps);
    const auto world = BuildMissionWorld(model, c);
    MissionRun run(*world, c, 0);
    run.BeginEpisode();
    const grid::CellId a = run.cell(0), b = run.cell(1);
    ASSERT_EQ(X(*world, b), X(*world, a) + 1);
    Prefer(run, Action::kRight, Action::kLeft);
    for (int k = 1; k <= kSteps; ++k) {
      run.Step();
      ASSERT_EQ(run.cell(0), a) << "step " << k;
      ASSERT_EQ(run.cell(1), b) << "step " << k;
    }
    EXPECT_EQ(run.result().refused_moves, 2 * kSteps);
    EXPECT_EQ(run.q_tables().table(0).at(0, a, 0), 5.0);  // never updated
  }
  {
    const MissionConfig c = Greedy("reselect", kSteps);
    const auto world = BuildMissionWorld(model, c);
    MissionRun run(*world, c, 0);
    run.BeginEpisode();
    const grid::CellId a = run.cell(0), b = run.cell(1);
    Prefer(run, Action::kRight, Action::kLeft);
    run.Step();
    // Walls above and below, the other UAV's cell refused: left for UAV 0, right for UAV 1.
    EXPECT_EQ(X(*world, run.cell(0)), X(*world, a) - 1);
    EXPECT_EQ(X(*world, run.cell(1)), X(*world, b) + 1);
    EXPECT_EQ(run.result().refused_moves, 0);
    // The re-selected move is learned (eq. 8 on (s, left)); the refused one is not.
    EXPECT_NE(run.q_tables().table(0).at(0, a, static_cast<int>(Action::kLeft)), 0.0);
    EXPECT_EQ(run.q_tables().table(0).at(0, a, static_cast<int>(Action::kRight)), 5.0);
  }
}

// No open move: UAV 0 at the dead end (wall left, UAV 1 right) stays, refused, with or without
// re-selection; UAV 1 re-selects away.
TEST(HeldCell, NoOpenMoveStays) {
  const auto model = Model(Corridor("AB....S"));
  const MissionConfig c = Greedy("reselect", 1);
  const auto world = BuildMissionWorld(model, c);
  MissionRun run(*world, c, 0);
  run.BeginEpisode();
  const grid::CellId a = run.cell(0), b = run.cell(1);
  Prefer(run, Action::kRight, Action::kLeft);
  run.Step();
  EXPECT_EQ(run.cell(0), a);
  EXPECT_EQ(X(*world, run.cell(1)), X(*world, b) + 1);
  EXPECT_EQ(run.result().refused_moves, 1);
  EXPECT_EQ(run.result().obstacle_hits, 0);  // a refusal is not a wall: no penalty
}

// Both UAVs choose the free cell between them: the lower index wins it (rule 2), and the other
// re-selects among the cells nobody holds or was granted: its only one is to the right.
TEST(HeldCell, AClaimedCellIsNotReselected) {
  const auto model = Model(Corridor("S.A.B..."));
  for (const char* held : {"stay", "reselect"}) {
    const MissionConfig c = Greedy(held, 1);
    const auto world = BuildMissionWorld(model, c);
    MissionRun run(*world, c, 0);
    run.BeginEpisode();
    const grid::CellId a = run.cell(0), b = run.cell(1);
    Prefer(run, Action::kRight, Action::kLeft);
    run.Step();
    EXPECT_EQ(X(*world, run.cell(0)), X(*world, a) + 1) << held;
    const bool reselect = std::string(held) == "reselect";
    EXPECT_EQ(X(*world, run.cell(1)), X(*world, b) + (reselect ? 1 : 0)) << held;
    EXPECT_EQ(run.result().refused_moves, reselect ? 0 : 1) << held;
  }
}

// Re-selection draws from each UAV's own exploration stream inside its run: the same results
// for any thread count; and it changes them (the corridor makes the UAVs meet often).
TEST(HeldCell, ReselectionIsIdenticalForAnyThreadCount) {
  const auto model = Model(Corridor("S..A.B..."));
  auto config = [](const std::string& held) {
    return LoadMissionConfig("", {"episodes=4", "steps=40", "mc_runs=6", "held_cell=" + held});
  };
  const MissionConfig c = config("reselect");
  const auto world = BuildMissionWorld(model, c);
  experiment::MonteCarloOptions one, two;
  one.threads = 1;
  two.threads = 2;
  const auto a = experiment::RunMonteCarlo(*world, c, one);
  const auto b = experiment::RunMonteCarlo(*world, c, two);
  const auto s = experiment::RunMonteCarlo(*world, config("stay"), one);
  ASSERT_EQ(a.runs.size(), b.runs.size());
  int64_t refused_reselect = 0, refused_stay = 0;
  bool differs = false;
  for (size_t r = 0; r < a.runs.size(); ++r) {
    EXPECT_EQ(a.runs[r].khat, b.runs[r].khat) << r;
    EXPECT_EQ(a.runs[r].is_mean_uav, b.runs[r].is_mean_uav) << r;  // bit for bit
    EXPECT_EQ(a.runs[r].refused_moves, b.runs[r].refused_moves) << r;
    refused_reselect += a.runs[r].refused_moves;
    refused_stay += s.runs[r].refused_moves;
    differs = differs || a.runs[r].is_mean_uav != s.runs[r].is_mean_uav;
  }
  EXPECT_TRUE(differs);
  EXPECT_GT(refused_stay, 0);
  EXPECT_LT(refused_reselect, refused_stay);
}

// Two targets, one UAV beside S (target 0), the other target T far away: max-RSSI assigns S at
// k = 1, the first move finds it (SNR ≥ ζ within 1 m; ζ is the LOS SNR at 2 m), and the UAV's
// update of that step is terminal, Q ← Q + α(r − Q), by default, or bootstraps on the task's
// max_a Q(s′, a) (set to 4 beside the start) with `found_target_update: bootstrap`.
TEST(FoundTargetUpdate, TerminalWhenTheAssignedTargetIsFound) {
  const auto model = Model(R"(name: two-targets
geometry:
  plans:
    - ascii: |
        ######################
        #.SA................T#
        ######################
      wall_height_m: 3
grid: {cell_m: 0.5, altitude_m: 1.5}
uavs:
  - {mark: A}
targets:
  - {mark: S}
  - {mark: T}
)");
  for (const char* update : {"terminal", "bootstrap"}) {
    const MissionConfig c = LoadMissionConfig(
        "", {"uavs=1", "cooperation=il", "episodes=1", "mc_runs=1", "steps=2", "radar.noise=off",
             "assignment=max_rssi", std::string("found_target_update=") + update});
    const auto world = BuildMissionWorld(model, c);
    ASSERT_EQ(model->targets().size(), 2u);
    MissionRun run(*world, c, 0);
    run.BeginEpisode();
    const grid::CellId s0 = run.cell(0);
    auto& q = run.q_tables().table(0);
    const auto& g = world->grid();
    for (Action a : {Action::kLeft, Action::kRight})
      for (int b = 0; b < grid::kNumActions; ++b) q.at(0, g.Neighbour(s0, a), b) = 4.0;
    ASSERT_TRUE(run.decoded(0, 0));
    run.Step();
    ASSERT_TRUE(run.found(0));
    ASSERT_FALSE(run.found(1));
    const int x0 = g.Coords(s0).x(), x1 = g.Coords(run.cell(0)).x();
    ASSERT_EQ(std::abs(x1 - x0), 1);
    const int a = static_cast<int>(x1 > x0 ? Action::kRight : Action::kLeft);
    const double r = run.reward(0), alpha = c.q.alpha, gamma = c.q.gamma;
    const double expected =
        std::string(update) == "terminal" ? alpha * r : alpha * (r + gamma * 4.0);
    EXPECT_DOUBLE_EQ(q.at(0, s0, a), expected) << update;
    EXPECT_GT(r, 0) << update;  // a found target gives r_d > 0: the two readings differ
  }
}

}  // namespace
}  // namespace drnsim::mission
