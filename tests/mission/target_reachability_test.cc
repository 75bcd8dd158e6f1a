// A target that no flying UAV can reach is an input error naming the target's key
// (docs/grid.md, "Reachability"), unless the scene allows it; the check uses the flying UAVs'
// starts only.
#include <gtest/gtest.h>

#include <string>

#include "drnsim/core/error.h"
#include "drnsim/mission/mission_world.h"
#include "drnsim/scene/scene_file.h"

namespace drnsim::mission {
namespace {

// Two rooms without a door: A in the west room, B and the target S in the east one.
std::string TwoRooms(const std::string& grid_extra) {
  return "name: two-rooms\n"
         "geometry:\n"
         "  plans:\n"
         "    - ascii: |\n"
         "        ###########\n"
         "        #A...#....#\n"
         "        #....#..S.#\n"
         "        #....#B...#\n"
         "        ###########\n"
         "grid: {cell_m: 0.5, altitude_m: 1.5" +
         grid_extra +
         "}\n"
         "uavs:\n"
         "  - {mark: A}\n"
         "  - {mark: B}\n"
         "targets:\n"
         "  - {mark: S, name: victim}\n";
}

std::shared_ptr<const grid::GridModel> Model(const std::string& yaml) {
  scene::Scene s;
  s.spec = scene::ParseSceneString(yaml, "rooms.yaml", ".");
  s.soup = scene::BuildGeometry(s.spec);
  return grid::GridModel::FromScene(std::move(s));
}

TEST(TargetReachability, ATargetNoFlyingUavReachesIsAnInputError) {
  auto model = Model(TwoRooms(""));
  const MissionConfig one = LoadMissionConfig("", {"uavs=1", "mc_runs=1", "episodes=1"});
  try {
    BuildMissionWorld(model, one);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("rooms.yaml"), std::string::npos) << what;
    EXPECT_NE(what.find("targets[0]"), std::string::npos) << what;
    EXPECT_NE(what.find("victim"), std::string::npos) << what;
    EXPECT_NE(what.find("region of 12 free cells"), std::string::npos) << what;
    EXPECT_NE(what.find("unreachable_targets: allow"), std::string::npos) << what;
  }
}

// Negative controls: the second UAV starts beside the target, or the scene allows it.
TEST(TargetReachability, AFlyingUavInTheTargetsRoomOrAllowAccepts) {
  auto model = Model(TwoRooms(""));
  const auto world =
      BuildMissionWorld(model, LoadMissionConfig("", {"uavs=2", "mc_runs=1", "episodes=1"}));
  EXPECT_EQ(world->reachability.num_reachable, 24);
  EXPECT_EQ(world->reachability.num_unreachable, 0);
  auto allowed = Model(TwoRooms(", unreachable_targets: allow"));
  EXPECT_NO_THROW(
      BuildMissionWorld(allowed, LoadMissionConfig("", {"uavs=1", "mc_runs=1", "episodes=1"})));
}

TEST(TargetReachability, BadValueNamesTheKey) {
  try {
    Model(TwoRooms(", unreachable_targets: maybe"));
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("grid.unreachable_targets"), std::string::npos) << what;
    EXPECT_NE(what.find("error, allow"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace drnsim::mission
