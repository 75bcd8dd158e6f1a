// The world's radar cache filled lazily, eagerly or from disk (docs/performance.md, "World
// build"): missions give the same results from each, run on several threads at once; a disk
// cache saved by one world fills the next world of the same inputs, which then traces nothing.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <thread>

#include "drnsim/mission/mission.h"
#include "drnsim/mission/mission_world.h"
#include "drnsim/scene/scene_file.h"

namespace drnsim::mission {
namespace {
namespace fs = std::filesystem;

MissionConfig Config() {
  return LoadMissionConfig("", {"uavs=2", "episodes=3", "steps=40", "is_episodes=all"});
}

std::shared_ptr<const grid::GridModel> Model() {
  static const auto model = grid::GridModel::Load("paper-single");
  return model;
}

void ExpectSameRun(const RunResult& a, const RunResult& b) {
  EXPECT_EQ(a.khat, b.khat);
  EXPECT_EQ(a.is_episodes, b.is_episodes);
  ASSERT_EQ(a.is_team.size(), b.is_team.size());
  EXPECT_EQ(std::memcmp(a.is_team.data(), b.is_team.data(), a.is_team.size() * sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(a.is_mean_uav.data(), b.is_mean_uav.data(),
                        a.is_mean_uav.size() * sizeof(double)),
            0);
  EXPECT_EQ(a.obstacle_hits, b.obstacle_hits);
  EXPECT_EQ(a.refused_moves, b.refused_moves);
}

TEST(WorldCache, LazyAndEagerWorldsGiveTheSameRunsOnAnyThreads) {
  const MissionConfig c = Config();
  WorldBuildOptions eager = BuildOptionsOf(c);
  eager.radar_cache = sensing::RadarCacheFill::kEager;
  const auto e = BuildMissionWorld(Model(), c, eager);
  const auto l = BuildMissionWorld(Model(), c);  // lazy by default
  ASSERT_EQ(l->radar_cache->num_ready(), 0u);
  EXPECT_EQ(e->radar_cache->num_ready(), e->radar_cache->num_entries());
  // Four runs on the lazy world at once, racing for its entries.
  std::vector<RunResult> lazy(4);
  std::vector<std::thread> threads;
  for (int r = 0; r < 4; ++r)
    threads.emplace_back([&, r] { lazy[static_cast<size_t>(r)] = RunMission(*l, c, r); });
  for (auto& t : threads) t.join();
  EXPECT_GT(l->radar_cache->num_traced(), 0);
  EXPECT_LT(l->radar_cache->num_ready(), l->radar_cache->num_entries());
  EXPECT_EQ(static_cast<size_t>(l->radar_cache->num_traced()), l->radar_cache->num_ready());
  for (int r = 0; r < 4; ++r) ExpectSameRun(RunMission(*e, c, r), lazy[static_cast<size_t>(r)]);
  // Negative control: two different runs differ where ExpectSameRun looks.
  ASSERT_EQ(lazy[0].is_team.size(), lazy[1].is_team.size());
  EXPECT_NE(std::memcmp(lazy[0].is_team.data(), lazy[1].is_team.data(),
                        lazy[0].is_team.size() * sizeof(double)),
            0);
}

TEST(WorldCache, DiskCacheFillsTheNextWorld) {
  const fs::path dir =
      fs::temp_directory_path() / ("drnsim-world-cache-test-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const MissionConfig c = Config();
  WorldBuildOptions o = BuildOptionsOf(c);
  o.disk_cache_dir = dir;
  const auto first = BuildMissionWorld(Model(), c, o);
  EXPECT_EQ(first->radar_cache_from_disk, 0u);
  EXPECT_TRUE(first->radar_cache_file_problem.empty());
  const RunResult r1 = RunMission(*first, c, 0);
  const WorldCacheSave saved = SaveWorldCache(*first);
  EXPECT_TRUE(saved.saved);
  EXPECT_EQ(saved.entries, first->radar_cache->num_ready());
  ASSERT_TRUE(fs::exists(first->radar_cache_file));
  EXPECT_EQ(first->radar_cache_file.parent_path(), dir);

  const auto second = BuildMissionWorld(Model(), c, o);
  EXPECT_EQ(second->radar_cache_key, first->radar_cache_key);
  EXPECT_EQ(second->radar_cache_from_disk, saved.entries);
  ExpectSameRun(RunMission(*second, c, 0), r1);
  EXPECT_EQ(second->radar_cache->num_traced(), 0);  // every entry it read came from the file
  EXPECT_FALSE(SaveWorldCache(*second).saved);      // nothing new to save
  // Another run traces more; the save keeps the old entries and adds the new ones.
  RunMission(*second, c, 7);
  EXPECT_GT(second->radar_cache->num_traced(), 0);
  EXPECT_GT(SaveWorldCache(*second).entries, saved.entries);
  // A world without a disk cache neither reads nor writes one.
  const auto none = BuildMissionWorld(Model(), c);
  EXPECT_TRUE(none->radar_cache_file.empty());
  EXPECT_EQ(none->radar_cache_from_disk, 0u);
  EXPECT_FALSE(SaveWorldCache(*none).saved);
  fs::remove_all(dir);
}

TEST(WorldCache, ADamagedFileIsIgnoredAndRewritten) {
  const fs::path dir =
      fs::temp_directory_path() / ("drnsim-world-cache-damaged-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const MissionConfig c = Config();
  WorldBuildOptions o = BuildOptionsOf(c);
  o.disk_cache_dir = dir;
  const auto first = BuildMissionWorld(Model(), c, o);
  const RunResult r1 = RunMission(*first, c, 0);
  SaveWorldCache(*first);
  fs::resize_file(first->radar_cache_file, fs::file_size(first->radar_cache_file) / 2);
  testing::internal::CaptureStderr();
  const auto second = BuildMissionWorld(Model(), c, o);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("warning"), std::string::npos) << err;
  EXPECT_NE(err.find(first->radar_cache_file.string()), std::string::npos) << err;
  EXPECT_FALSE(second->radar_cache_file_problem.empty());
  EXPECT_EQ(second->radar_cache_from_disk, 0u);
  ExpectSameRun(RunMission(*second, c, 0), r1);
  EXPECT_TRUE(SaveWorldCache(*second).saved);
  const auto third = BuildMissionWorld(Model(), c, o);
  EXPECT_TRUE(third->radar_cache_file_problem.empty());
  EXPECT_EQ(third->radar_cache_from_disk, second->radar_cache->num_ready());
  fs::remove_all(dir);
}

// Progress (docs/performance.md, "World build"): off, a build prints nothing; on, with stderr
// not a terminal (a test's), a build over a second ends with one summary line naming its steps.
TEST(WorldCache, ProgressIsOneSummaryLineOffATerminalAndNothingWhenOff) {
  const MissionConfig c = Config();
  WorldBuildOptions o = BuildOptionsOf(c);
  o.radar_cache = sensing::RadarCacheFill::kEager;  // paper-single's eager build takes seconds
  testing::internal::CaptureStderr();
  const auto quiet = BuildMissionWorld(Model(), c, o);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  o.progress = true;
  testing::internal::CaptureStderr();
  const auto loud = BuildMissionWorld(Model(), c, o);
  const std::string err = testing::internal::GetCapturedStderr();
  ASSERT_GT(loud->build_s, 1.0) << "the summary is for builds over a second";
  EXPECT_EQ(err.rfind("drnsim: world built in ", 0), 0u) << err;
  EXPECT_NE(err.find("radar cache "), std::string::npos) << err;
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_EQ(err.find('\r'), std::string::npos) << "no refreshed line off a terminal";
  EXPECT_GT(loud->build_cpu_s, 0.5);
  ASSERT_FALSE(loud->build_steps.empty());
  double steps_s = 0;
  for (const auto& s : loud->build_steps) steps_s += s.wall_s;
  EXPECT_LE(steps_s, loud->build_s);
}

}  // namespace
}  // namespace drnsim::mission
