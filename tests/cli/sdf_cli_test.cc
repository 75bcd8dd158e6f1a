// End to end: the shipped SDF scene (scenes/turtlebot3_house.yaml) through `drnsim scene info`
// (text and JSON: units, up axes, the Fuel warnings) and a short `drnsim run`; a bad SDF world
// exits with code 2 and one line naming the file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "run_process.h"
#include "test_support.h"

namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

drnsim::test::ProcessResult Drnsim(const std::vector<std::string>& args,
                                   const std::string& stdout_path = "") {
  std::vector<std::string> argv = {DRNSIM_EXE};
  argv.insert(argv.end(), args.begin(), args.end());
  drnsim::test::ProcessLimits lim;
  lim.timeout_s = 300;
  lim.stdout_path = stdout_path;
  return drnsim::test::RunProcess(argv, lim);
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

TEST(SdfCli, SceneInfoShowsUnitsUpAxesAndTheFuelWarnings) {
  const std::string dir = drnsim::test::TempDir();
  auto text = Drnsim({"scene", "info", "turtlebot3_house"});
  ASSERT_EQ(text.exit_code, 0) << text.out;
  EXPECT_THAT(text.out, AllOf(HasSubstr("up axis   z up, from the file: COLLADA <up_axis>Z_UP"),
                              HasSubstr("m per file unit, from the file: COLLADA <unit"),
                              HasSubstr("drnsim: warning: "),
                              HasSubstr("fuel.gazebosim.org/1.0/OpenRobotics/models/Sun")));

  auto json = Drnsim({"scene", "info", "turtlebot3_house", "--json"}, dir + "/info.json");
  ASSERT_EQ(json.exit_code, 0) << json.out;
  const auto j = nlohmann::json::parse(Slurp(dir + "/info.json"));
  ASSERT_EQ(j["import"]["warnings"].size(), 2u);
  EXPECT_THAT(j["import"]["warnings"][0].get<std::string>(), HasSubstr("models/Ground Plane"));
  EXPECT_GT(j["import"]["sdf_world"]["triangles"].get<int>(), 1000);
  ASSERT_EQ(j["import"]["meshes"].size(), 4u);
  EXPECT_EQ(j["import"]["meshes"][0]["up_axis"], "z");
  EXPECT_NEAR(j["import"]["meshes"][0]["unit_m"].get<double>(), 0.0254, 1e-7);
  EXPECT_EQ(j["import"]["meshes"][0]["up_axis_key"], "geometry.sdf_mesh_up_axis");
  EXPECT_EQ(j["uavs"].size(), 2u);
  EXPECT_EQ(j["targets"].size(), 1u);
}

TEST(SdfCli, ShortRunOnTheHouse) {
  const std::string dir = drnsim::test::TempDir();
  auto r = Drnsim({"run", "turtlebot3_house", "--mc", "2", "--set", "episodes=3", "--set",
                   "steps=20", "--out", dir + "/out", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(Slurp(dir + "/out/summary.json"));
  EXPECT_EQ(j["sr_by_episode"].size(), 3u);
  EXPECT_EQ(j["uav_steps"], 2 * 3 * 20 * 2);
}

TEST(SdfCli, BadWorldExitsWithCode2NamingTheFile) {
  const std::string dir = drnsim::test::TempDir();
  std::ofstream(dir + "/bad.world") << "<sdf version='1.8'><world name='w'><model";
  std::ofstream(dir + "/bad.yaml") << "geometry:\n  sdf_world: bad.world\n";
  auto r = Drnsim({"scene", "info", dir + "/bad.yaml"});
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_FALSE(r.timed_out);
  EXPECT_THAT(r.out, AllOf(HasSubstr("drnsim: error: "), HasSubstr("bad.yaml:2"),
                           HasSubstr("geometry.sdf_world"), HasSubstr("bad.world")));
}

}  // namespace
