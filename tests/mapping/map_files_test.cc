// Map files (ROS map_server PGM + YAML, PNG) of the ground truth, a belief and the team map.
#include "drnsim/mapping/map_files.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "drnsim/core/io.h"
#include "test_grids.h"
#include "test_support.h"

namespace drnsim::mapping {
namespace {

TEST(MapFiles, BeliefMapShowsFreeOccupiedAndUnknownCells) {
  const grid::NavigationGrid g = test::RoomGrid(20, 1, 0.5);
  const scene::RadarParams radar = test::Radar(1);
  const BeamFootprintCache cache(g, radar, {});
  OccupancyBelief b(g, radar, {});
  b.Update(cache, 0, grid::Action::kRight, test::Scan(1, 2.0));
  const std::string prefix = drnsim::test::TempDir() + "/uav0";
  WriteBeliefMaps(prefix, b);
  const Image8 pgm = ReadPgm(prefix + ".pgm");
  ASSERT_EQ(pgm.width, 20);
  ASSERT_EQ(pgm.height, 1);
  EXPECT_EQ(pgm.at(0, 0), 205);  // own cell, never updated: unknown
  EXPECT_EQ(pgm.at(1, 0), 178);  // 0.3 → 254 · 0.7
  EXPECT_EQ(pgm.at(4, 0), 76);   // 0.7 → 254 · 0.3
  EXPECT_EQ(pgm.at(10, 0), 205);
  EXPECT_NE(ReadFile(prefix + ".yaml").find("resolution: 0.5"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(prefix + ".png"));
}

TEST(MapFiles, GroundTruthAndTeamMaps) {
  const grid::NavigationGrid g = test::RoomGrid(6, 4, 0.5, {{2, 1}});
  const std::string dir = drnsim::test::TempDir();
  WriteGroundTruthMaps(dir + "/truth", g);
  const Image8 truth = ReadPgm(dir + "/truth.pgm");
  ASSERT_EQ(truth.width, 6);
  ASSERT_EQ(truth.height, 4);
  EXPECT_EQ(truth.at(2, 4 - 1 - 1), 0);  // wall (2, 1); row 0 of the image is the top row
  EXPECT_EQ(truth.at(3, 0), 254);

  const scene::RadarParams radar = test::Radar(1);
  const BeamFootprintCache cache(g, radar, {});
  OccupancyBelief a(g, radar, {}), b(g, radar, {});
  a.Update(cache, g.Id(0, 1), grid::Action::kRight, test::Scan(1, 1.0));  // (1,1) free, (2,1) occ
  const std::vector<const OccupancyBelief*> team = {&a, &b};
  WriteTeamMaps(dir + "/team", team);
  const Image8 t = ReadPgm(dir + "/team.pgm");
  EXPECT_EQ(t.at(1, 2), 178);
  EXPECT_EQ(t.at(2, 2), 76);
  EXPECT_EQ(t.at(5, 0), 205);
  EXPECT_TRUE(std::filesystem::exists(dir + "/team.png"));
}

}  // namespace
}  // namespace drnsim::mapping
