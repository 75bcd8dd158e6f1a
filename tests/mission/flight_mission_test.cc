// Flight mode in missions (docs/flight.md): sensing at true poses with the grid mode's functions,
// steps that end at cell centres, recorded collisions, determinism, and agreement of the two
// modes' SR curves.
#include <gtest/gtest.h>

#include <cmath>

#include "drnsim/experiment/monte_carlo.h"
#include "drnsim/mapping/beam_footprint.h"
#include "drnsim/mapping/occupancy_belief.h"
#include "drnsim/mission/mission.h"
#include "drnsim/mission/mission_run.h"
#include "drnsim/scene/scene_file.h"
#include "drnsim/sensing/radar_cache.h"
#include "test_support.h"

namespace drnsim::mission {
namespace {

std::shared_ptr<const grid::GridModel> Model(const std::string& yaml) {
  scene::Scene s;
  s.spec = scene::ParseSceneString(yaml, "test.yaml", ".");
  s.soup = scene::BuildGeometry(s.spec);
  return grid::GridModel::FromScene(std::move(s));
}

MissionConfig Config(std::vector<std::string> sets) { return LoadMissionConfig("", sets); }

// A room for two UAVs (the radius is a parameter: 0.3 m makes adjacent starts overlap).
// A sphere wider than half a cell blocks the grid's moves beside walls, which can cut the target's
// corner off the move graph (docs/grid.md, "Reachability"); these tests are about flight, so the
// scene allows it.
std::string Room(double radius_m, const char* uav_row) {
  return std::string(R"(name: room
geometry:
  plans:
    - ascii: |
        ##########
        #........#
        #)") +
         uav_row + R"(#
        #.......S#
        ##########
grid: {cell_m: 0.5, altitude_m: 1.5, unreachable_targets: allow}
uav: {radius_m: )" +
         std::to_string(radius_m) +
         R"(}
uavs:
  - {mark: A}
  - {mark: B}
targets:
  - {mark: S}
)";
}

// Grid mode is a cache of flight mode: at a cell centre looking along an axis, the traced scan
// of the flight path equals the cached matrix bin for bin, and the footprints of the true pose
// give the same belief update as the cached footprints.
TEST(FlightMission, ScansAndMapUpdatesAtCellCentresEqualTheGridCache) {
  const auto model = grid::GridModel::Load("paper-single");
  const MissionConfig grid_cfg = Config({"radar.noise=off"});
  const auto world = BuildMissionWorld(model, grid_cfg);
  const auto& g = world->grid();
  sensing::RadarScratch scratch;
  std::vector<double> traced(world->radar_model->matrix_size());
  mapping::BeamFootprints fp;
  mapping::OccupancyBelief cached_belief(g, world->scan_geometry, world->mapping);
  mapping::OccupancyBelief flight_belief(g, world->scan_geometry, world->mapping);
  int compared = 0;
  for (size_t i = 0; i < g.free_cells().size(); i += 17) {
    const grid::CellId c = g.free_cells()[i];
    for (int h = 0; h < sensing::kNumAxisHeadings; ++h) {
      const double yaw_deg = sensing::AxisHeadingDeg(h);
      world->radar_model->Scan(g.Centre_m(c), yaw_deg, scratch, traced);
      const auto cached = world->radar_cache->Noiseless(c, h);
      ASSERT_EQ(cached.size(), traced.size());
      for (size_t b = 0; b < traced.size(); ++b)
        ASSERT_EQ(traced[b], cached[b]) << "cell " << c << " heading " << h << " bin " << b;
      sensing::ScanVector scan;
      sensing::ComputeScanVector(world->radar, traced, scan);
      // The action whose axis heading is h.
      grid::Action a = grid::Action::kRight;
      for (int x = 0; x < grid::kNumActions; ++x)
        if (sensing::AxisHeadingOfAction(static_cast<grid::Action>(x)) == h)
          a = static_cast<grid::Action>(x);
      const mapping::UavPose pose{g.Centre_m(c).head<2>(), yaw_deg * M_PI / 180.0};
      ASSERT_EQ(mapping::ComputeBeamFootprints(g, pose, world->scan_geometry, world->mapping, fp),
                c);
      cached_belief.Reset();
      flight_belief.Reset();
      const auto u1 = cached_belief.Update(*world->footprints, c, a, scan);
      const auto u2 = flight_belief.Update(fp, c, scan);
      EXPECT_EQ(u1.num_updated, u2.num_updated);
      EXPECT_EQ(u1.num_discovered, u2.num_discovered);
      EXPECT_EQ(cached_belief.log_odds().size(), flight_belief.log_odds().size());
      for (size_t x = 0; x < cached_belief.log_odds().size(); ++x)
        ASSERT_EQ(cached_belief.log_odds()[x], flight_belief.log_odds()[x]);
      ++compared;
    }
  }
  EXPECT_GT(compared, 40);
}

// Outside actions in flight mode: every step ends with each UAV hovering at the centre of its
// cell at the flight altitude (within the arrival tolerance), its cell one move from the last.
TEST(FlightMission, StepsEndAtTheChosenCellCentres) {
  const auto model = Model(Room(0.2, "A......B"));
  const MissionConfig cfg = Config({"mode=flight", "radar.noise=off", "episodes=1", "steps=8"});
  const auto world = BuildMissionWorld(model, cfg);
  const auto& g = world->grid();
  const double tol = model->spec().flight.arrival_tolerance_m;
  MissionRun run(*world, cfg, 0);
  run.BeginEpisode();
  // UAV 0 from (1, 2): right ×3, down, right ×2, up, left; UAV 1 from (8, 2): up, left ×4,
  // down, left, down. Never into a cell the other holds, never into a wall.
  const int plan[8][2] = {{0, 2}, {0, 1}, {0, 1}, {3, 1}, {0, 1}, {0, 3}, {2, 1}, {1, 3}};
  for (const auto& a : plan) {
    const grid::CellId before0 = run.cell(0), before1 = run.cell(1);
    std::vector<int> actions{a[0], a[1]};
    run.Step(actions);
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector3d p = run.position_m(i);
      EXPECT_LE((p - g.Centre_m(run.cell(i))).norm(), tol + 1e-9) << "uav " << i;
      EXPECT_NEAR(p.z(), g.altitude_m(), 0.02);
    }
    EXPECT_EQ(run.cell(0), g.Neighbour(before0, static_cast<grid::Action>(a[0])));
    EXPECT_EQ(run.cell(1), g.Neighbour(before1, static_cast<grid::Action>(a[1])));
    EXPECT_NE(run.cell(0), run.cell(1));
  }
  EXPECT_EQ(run.result().flight_timeouts, 0);
  EXPECT_GT(run.result().physics_steps, 8 * 60);  // a 0.5 m move takes > 0.25 s at 1.5 m/s
  EXPECT_EQ(run.result().wall_collisions + run.result().uav_collisions, 0);
}

// Two UAVs whose spheres overlap at their starts (r = 0.3 m, centres 0.5 m apart): the physics
// pushes them apart (no teleport: they move continuously), and the contact is one recorded
// collision with a positive impulse between them.
TEST(FlightMission, OverlappingUavsAreOneRecordedCollisionAndArePushedApart) {
  const auto model = Model(Room(0.3, ".AB....."));
  const MissionConfig cfg = Config({"mode=flight", "radar.noise=off", "episodes=1", "steps=2"});
  const auto world = BuildMissionWorld(model, cfg);
  RunArtifacts artifacts;
  MissionRun run(*world, cfg, 0, &artifacts);
  run.BeginEpisode();
  const Eigen::Vector3d a0 = run.position_m(0), b0 = run.position_m(1);
  std::vector<int> stay_apart{1, 0};  // UAV 0 left, UAV 1 right
  run.Step(stay_apart);
  EXPECT_EQ(run.result().uav_collisions, 1);
  ASSERT_FALSE(artifacts.collisions.empty());
  const FlightCollision& c = artifacts.collisions.front();
  EXPECT_EQ(c.uav, 0);
  EXPECT_EQ(c.other, 1);
  EXPECT_EQ(c.step, 1);
  EXPECT_GT(c.impulse_ns, 0);
  EXPECT_GT(c.position_m.x(), a0.x());
  EXPECT_LT(c.position_m.x(), b0.x());
  EXPECT_GE((run.position_m(1) - run.position_m(0)).norm(), 0.6 - 1e-3);
  // The trajectory is continuous: consecutive samples of a UAV are at most v_max·dt apart
  // (plus the solver's push, bounded here by 1 cm).
  const double dt = model->spec().flight.time_step_s();
  const double vmax = model->spec().flight.max_speed_mps;
  std::vector<const RunArtifacts::FlightSample*> last(2, nullptr);
  for (const auto& s : artifacts.flight_samples) {
    auto& l = last[static_cast<size_t>(s.uav)];
    if (l) {
      EXPECT_LE((s.position_m - l->position_m).norm(), vmax * (s.t_s - l->t_s) + 0.01);
      EXPECT_LE(s.t_s - l->t_s, dt * 1.0001);
    }
    l = &s;
  }
}

TEST(FlightMission, IdenticalRunsGiveIdenticalResults) {
  const auto model = grid::GridModel::Load("paper-single");
  const MissionConfig cfg = Config({"mode=flight", "episodes=2", "steps=12", "is_episodes=all"});
  const auto world = BuildMissionWorld(model, cfg);
  RunArtifacts a1, a2;
  const RunResult r1 = RunMission(*world, cfg, 3, &a1);
  const RunResult r2 = RunMission(*world, cfg, 3, &a2);
  EXPECT_EQ(experiment::RunResultJson(r1, "x"), experiment::RunResultJson(r2, "x"));
  ASSERT_EQ(a1.flight_samples.size(), a2.flight_samples.size());
  for (size_t i = 0; i < a1.flight_samples.size(); ++i)
    ASSERT_EQ(a1.flight_samples[i].position_m, a2.flight_samples[i].position_m);
  EXPECT_GT(r1.physics_steps, 0);
  EXPECT_EQ(r1.uav_steps, 2 * 2 * 12);
  // Another run index draws other numbers: the result differs.
  const RunResult r3 = RunMission(*world, cfg, 4);
  EXPECT_NE(experiment::RunResultJson(r1, "x"), experiment::RunResultJson(r3, "x"));
}

TEST(FlightMission, ModeIsAConfigChoice) {
  EXPECT_EQ(Config({}).mode, Mode::kGrid);
  EXPECT_EQ(Config({"mode=flight"}).mode, Mode::kFlight);
  EXPECT_THROW(Config({"mode=fly"}), InputError);
  EXPECT_THROW(Config({"flight.trajectory_every=0"}), InputError);
  try {
    Config({"mode=fly"});
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("mode"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("grid, flight"), std::string::npos);
  }
}

// Fig. 11's setting (M = 2, CC, η = 1, ξ = 0.3) on a small building and budget: the SR curves
// of grid mode and flight mode agree within their 95 % intervals at every episode. Flight mode
// moves between the same cell centres, so only the true-pose sensing (poses within the arrival
// tolerance, yaws that turn at a finite rate) separates them. (paper-single at N_MC = 20:
// docs/results.md.)
TEST(FlightMission, SrCurvesOfBothModesAgreeWithinTheirIntervals) {
  if (test::UnderSanitizer()) GTEST_SKIP() << "a minute under the sanitizers; runs in release";
  const auto model = Model(std::string(R"(name: l-room
geometry:
  plans:
    - ascii: |
        ############
        #A.........#
        #B.........#
        #######....#
        #######...S#
        ############
grid: {cell_m: 0.5, altitude_m: 1.5}
uavs:
  - {mark: A}
  - {mark: B}
targets:
  - {mark: S}
)"));
  const std::vector<std::string> base = {"mc_runs=12", "episodes=10", "steps=40",
                                         "is_episodes=none"};
  auto curves = [&](const char* mode) {
    auto sets = base;
    sets.push_back(std::string("mode=") + mode);
    const MissionConfig cfg = Config(sets);
    const auto world = BuildMissionWorld(model, cfg);
    experiment::MonteCarloOptions opt;
    opt.threads = 2;
    opt.artifacts = false;
    return experiment::RunMonteCarlo(*world, cfg, opt).sr;
  };
  const SrCurves grid_sr = curves("grid");
  const SrCurves flight_sr = curves("flight");
  ASSERT_EQ(grid_sr.cumulative.size(), flight_sr.cumulative.size());
  int both_nonzero = 0;
  for (size_t e = 0; e < grid_sr.cumulative.size(); ++e) {
    const auto& a = grid_sr.cumulative[e];
    const auto& b = flight_sr.cumulative[e];
    // Agreement: the intervals overlap.
    EXPECT_LE(a.lo, b.hi + 1e-12) << "episode " << e + 1;
    EXPECT_LE(b.lo, a.hi + 1e-12) << "episode " << e + 1;
    both_nonzero += a.mean > 0 && b.mean > 0;
  }
  EXPECT_GE(both_nonzero, 5);  // the comparison is not 0 = 0 throughout
}

}  // namespace
}  // namespace drnsim::mission
