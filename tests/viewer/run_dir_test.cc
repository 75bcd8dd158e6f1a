// The replay viewer's run-directory reader and site writer (docs/viewer.md): a real run
// directory made by `drnsim run` reads back consistently; every spoiled file is an InputError
// that names it; the site's arrays are what the manifest says.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <unistd.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "drnsim/core/error.h"
#include "drnsim/core/io.h"
#include "drnsim/core/npy.h"
#include "drnsim/viewer/run_dir.h"
#include "drnsim/viewer/site.h"
#include "test_support.h"

namespace drnsim::viewer {
namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::MatchesRegex;

// One small paper-single run (2 UAVs, 2 episodes of 12 steps) shared by the suite.
class RunDirTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // CTest runs every test in its own process: make the run once per drnsim binary and
    // share it (built in a private directory, then renamed into place atomically).
    const std::string bin = std::string(DRNSIM_BINARY_DIR) + "/drnsim";
    const auto stamp = fs::last_write_time(bin).time_since_epoch().count();
    const fs::path root = fs::path(DRNSIM_BINARY_DIR) / "tests" / "viewer";
    base_ = (root / fmt::format("gtest_{}", stamp)).string();
    scratch_ = (root / fmt::format("gtest_scratch_{}", ::getpid())).string();
    fs::remove_all(scratch_);
    fs::create_directories(scratch_);
    if (fs::exists(base_ + "/run/runs/run_00000.json")) return;
    const std::string tmp = (root / fmt::format("gtest_tmp_{}", ::getpid())).string();
    fs::remove_all(tmp);
    const std::string cmd = fmt::format(
        "'{}' run paper-single --set mc_runs=2 --set episodes=2 --set steps=12 --threads 1 "
        "--quiet --out '{}/run' > /dev/null",
        bin, tmp);
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    std::error_code ec;
    fs::rename(tmp, base_, ec);  // fails harmlessly if another process got there first
    if (ec) fs::remove_all(tmp);
    ASSERT_TRUE(fs::exists(base_ + "/run/runs/run_00000.json"));
  }
  static void TearDownTestSuite() { fs::remove_all(scratch_); }

  // A fresh copy of the run to spoil.
  std::string Copy(const std::string& name) {
    const std::string dir = scratch_ + "/" + name;
    fs::remove_all(dir);
    fs::copy(base_ + "/run", dir, fs::copy_options::recursive);
    return dir;
  }
  static std::string Run() { return base_ + "/run"; }

  static std::string ErrorOf(const std::string& dir, ViewOptions o = {}) {
    try {
      ReadRunDir(dir, o);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  static inline std::string base_, scratch_;
};

TEST_F(RunDirTest, ReadsARealRun) {
  RunData d = ReadRunDir(Run(), {});
  EXPECT_EQ(d.uavs, 2);
  EXPECT_EQ(d.steps, 12);
  EXPECT_EQ(d.episode, 2);
  EXPECT_EQ(d.run, 0);
  ASSERT_EQ(d.cells.size(), 2u);
  EXPECT_EQ(d.cells[0].size(), 13u);
  // Starts are the scene's.
  EXPECT_EQ(d.cells[0][0], d.model->uav_starts()[0].cell);
  EXPECT_EQ(d.cells[1][0], d.model->uav_starts()[1].cell);
  // Consecutive cells are neighbours or equal (one grid move per step).
  const auto& g = d.model->grid();
  for (const auto& path : d.cells)
    for (size_t k = 1; k < path.size(); ++k) {
      const auto a = g.Coords(path[k - 1]), b = g.Coords(path[k]);
      EXPECT_LE(std::abs(a.x() - b.x()) + std::abs(a.y() - b.y()), 1);
    }
  ASSERT_TRUE(d.has_scans);
  EXPECT_EQ(d.num_beams, 25);
  EXPECT_EQ(d.ranges.size(), 2u * 12 * 25);
  for (double h : d.heading_deg) EXPECT_TRUE(h == 0 || h == 90 || h == 180 || h == 270) << h;
  // A scan's heading is the move that led into its cell, whenever the UAV moved.
  for (size_t i = 0; i < 2; ++i)
    for (size_t k = 1; k <= 12; ++k) {
      const auto a = g.Coords(d.cells[i][k - 1]), b = g.Coords(d.cells[i][k]);
      if (a == b) continue;
      const double want = b.x() > a.x() ? 0 : b.x() < a.x() ? 180 : b.y() > a.y() ? 90 : 270;
      EXPECT_EQ(d.heading_deg[i * 12 + k - 1], want) << "uav " << i << " step " << k;
    }
  EXPECT_FALSE(d.flight.has_value());
  ASSERT_EQ(d.maps.size(), 4u);
  EXPECT_EQ(d.maps[2].name, "belief_team");
  EXPECT_EQ(d.sr.size(), 2u);
  EXPECT_EQ(d.found_step.size(), 1u);
  EXPECT_FALSE(d.is.empty());
}

TEST_F(RunDirTest, MapsAreStoredBottomRowFirst) {
  RunData d = ReadRunDir(Run(), {});
  const auto& g = d.model->grid();
  // The ground truth map against the grid's own occupancy, cell by cell.
  const RunMap& gt = d.maps.back();
  ASSERT_EQ(gt.name, "ground_truth");
  for (int y = 0; y < g.height(); ++y)
    for (int x = 0; x < g.width(); ++x)
      EXPECT_EQ(MapClass(gt.values[static_cast<size_t>(y) * g.width() + x]),
                g.occupied(g.Id(x, y)) ? 1 : 0)
          << x << "," << y;
}

TEST_F(RunDirTest, OptionsNameWhatExists) {
  EXPECT_THAT(ErrorOf(Run(), {1, -1}),
              MatchesRegex("--episode: got 1, expected 2: only the last episode \\(2 of 2\\) of "
                           "run 0 in .* is recorded"));
  EXPECT_THAT(ErrorOf(Run(), {-1, 1}),
              MatchesRegex("--run: got 1, expected 0: only run 0 of the 2 runs in .* is recorded"));
  EXPECT_NO_THROW(ReadRunDir(Run(), {2, 0}));
}

TEST_F(RunDirTest, SpoiledFilesAreNamed) {
  std::string d = Copy("no_config");
  fs::remove(d + "/config.yaml");
  EXPECT_THAT(ErrorOf(d), HasSubstr("config.yaml: got no such file"));

  d = Copy("short_traj");
  {
    std::string csv = ReadFile(d + "/trajectories.csv");
    WriteFileAtomic(d + "/trajectories.csv", csv.substr(0, csv.rfind('\n', csv.size() - 2) + 1));
  }
  EXPECT_THAT(ErrorOf(d), MatchesRegex(".*trajectories.csv: got 25 rows, expected 26 rows.*"));

  d = Copy("bad_cell");
  {
    std::string csv = ReadFile(d + "/trajectories.csv");
    const size_t p = csv.find('\n') + 1;  // first data row: uav 0, step 0
    const size_t q = csv.find('\n', p);
    WriteFileAtomic(d + "/trajectories.csv",
                    csv.substr(0, p) + "0,0,99,2,1.75,1.25,0" + csv.substr(q));
  }
  EXPECT_THAT(ErrorOf(d), MatchesRegex(".*trajectories.csv:2: key 'cell_x': got \\(99, 2\\), "
                                       "expected a cell of the 20 x 20 grid"));

  d = Copy("small_pgm");
  Image8 img;
  img.width = img.height = 5;
  img.pixels.assign(25, 254);
  WritePgm(d + "/belief_uav1.pgm", img);
  EXPECT_THAT(ErrorOf(d), MatchesRegex(".*belief_uav1.pgm: key 'size': got 5 x 5 pixels, "
                                       "expected 20 x 20 \\(the scene's grid\\)"));

  d = Copy("summary");
  {
    auto j = nlohmann::json::parse(ReadFile(d + "/summary.json"));
    j["steps"] = 99;
    WriteFileAtomic(d + "/summary.json", j.dump());
  }
  EXPECT_THAT(ErrorOf(d), MatchesRegex(".*summary.json: key 'steps': got 99, expected 12 .*"));

  d = Copy("scans");
  WriteNpy(d + "/scans.npy", std::vector<double>(10, 1.0), {2, 5});
  EXPECT_THAT(ErrorOf(d), MatchesRegex(".*scans.npy: key 'shape': got \\(2, 5\\), expected "
                                       "\\(2, 12, 25\\): UAVs, steps, beams"));

  d = Copy("run_record");
  fs::remove(d + "/runs/run_00000.json");
  EXPECT_THAT(ErrorOf(d), HasSubstr("run_00000.json: got no such file"));

  // Older runs without scans still open, without beams.
  d = Copy("no_scans");
  fs::remove(d + "/scans.npy");
  fs::remove(d + "/scan_headings.npy");
  RunData r = ReadRunDir(d, {});
  EXPECT_FALSE(r.has_scans);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_THAT(r.notes[0], HasSubstr("no scans.npy"));
}

TEST_F(RunDirTest, FlightTrajectoryIsChecked) {
  std::string d = Copy("flight");
  std::string csv = "t_s,uav,x_m,y_m,z_m,yaw_deg\n";
  for (int s = 0; s <= 24; ++s)
    for (int i = 0; i < 2; ++i)
      csv += fmt::format("{},{},{},{},1.5,0\n", s * 0.5, i, 1 + 0.1 * s, 2.0 + i);
  WriteFileAtomic(d + "/flight_trajectory.csv", csv);
  EXPECT_THAT(ErrorOf(d), HasSubstr("flight_steps.csv: got no such file"));
  std::string steps = "step,t_s\n";
  for (int k = 0; k <= 12; ++k) steps += fmt::format("{},{}\n", k, k * 1.0);
  WriteFileAtomic(d + "/flight_steps.csv", steps);
  RunData r = ReadRunDir(d, {});
  ASSERT_TRUE(r.flight.has_value());
  EXPECT_EQ(r.flight->t_s.size(), 25u);
  EXPECT_EQ(r.flight->step_t_s.size(), 13u);
  EXPECT_DOUBLE_EQ(r.flight->uav[1][3][1], 3.0);

  // Steps 1..K only: step 0 starts at the first sample.
  std::string steps1 = "step,t_s\n";
  for (int k = 1; k <= 12; ++k) steps1 += fmt::format("{},{}\n", k, k * 1.0);
  WriteFileAtomic(d + "/flight_steps.csv", steps1);
  EXPECT_EQ(ReadRunDir(d, {}).flight->step_t_s.size(), 13u);

  WriteFileAtomic(d + "/flight_trajectory.csv", csv + "12.5,0,1,2,1.5,0\n");
  EXPECT_THAT(ErrorOf(d), MatchesRegex(".*flight_trajectory.csv: key 'uav': got 25 samples of "
                                       "UAV 1, expected .*the same number \\(26\\)"));
  WriteFileAtomic(d + "/flight_trajectory.csv", csv + "1.0,0,1,2,1.5,0\n");
  EXPECT_THAT(ErrorOf(d), MatchesRegex(".*flight_trajectory.csv:52: key 't_s': got 1.0, expected "
                                       "a time after 12.*"));
}

TEST_F(RunDirTest, SiteArraysMatchTheManifest) {
  RunData d = ReadRunDir(Run(), {});
  const std::string out = scratch_ + "/site";
  SiteReport r = WriteSite(d, out);
  EXPECT_TRUE(fs::exists(r.index_html));
  auto man = nlohmann::json::parse(ReadFile(out + "/manifest.json"));
  EXPECT_EQ(man["format"], "drnsim-view 1");
  EXPECT_EQ(man["mode"], "grid");
  for (const auto& [name, a] : man["arrays"].items()) {
    const std::string bytes = ReadFile(out + "/" + a["file"].get<std::string>());
    EXPECT_EQ(bytes.size(), a["bytes"].get<size_t>()) << name;
    EXPECT_EQ(Fnv1a32(bytes), a["fnv1a"].get<uint32_t>()) << name;
    const std::string js = ReadFile(out + "/" + a["script"].get<std::string>());
    EXPECT_THAT(js, HasSubstr("\"" + Base64(bytes) + "\"")) << name;
  }
  // poses[uav][step] = cell centre at the flight altitude.
  const std::string poses = ReadFile(out + "/data/poses.bin");
  ASSERT_EQ(poses.size(), 2u * 13 * 4 * sizeof(float));
  const float* p = reinterpret_cast<const float*>(poses.data());
  const auto c = d.model->grid().Centre_m(d.cells[1][7]);
  EXPECT_FLOAT_EQ(p[(13 + 7) * 4 + 0], static_cast<float>(c.x()));
  EXPECT_FLOAT_EQ(p[(13 + 7) * 4 + 1], static_cast<float>(c.y()));
  EXPECT_FLOAT_EQ(p[(13 + 7) * 4 + 2], 1.5f);
  // The page embeds the bundle (three.js inside) and the index names the scripts.
  EXPECT_GT(ViewerBundleJs().size(), 100000u);
  EXPECT_THAT(ReadFile(out + "/index.html"), HasSubstr("<script src=\"viewer.js\"></script>"));
}

TEST_F(RunDirTest, ErrorSiteShowsTheMessage) {
  const std::string out = scratch_ + "/error_site";
  WriteErrorSite(out, "x.csv: got <bad>, expected good");
  const std::string html = ReadFile(out + "/index.html");
  EXPECT_THAT(html, HasSubstr("<div id=\"error\">drnsim view: error: x.csv: got &lt;bad&gt;, "
                              "expected good</div>"));
  EXPECT_THAT(ReadFile(out + "/data/manifest.js"), HasSubstr("\"error\""));
}

TEST(ViewerEncoding, Base64AndFnv) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(Fnv1a32(""), 0x811c9dc5u);
  EXPECT_EQ(Fnv1a32("a"), 0xe40c292cu);
  EXPECT_EQ(Fnv1a32("foobar"), 0xbf9cf968u);
}

TEST(ViewerNpy, ReadsWhatWriteNpyWrites) {
  const std::string path = (fs::temp_directory_path() / "drnsim_viewer_npy.npy").string();
  std::vector<double> v = {1, -1, 2.5, 7, 8, 9};
  WriteNpy(path, v, {2, 3});
  std::vector<size_t> shape;
  EXPECT_EQ(ReadNpy(path, shape), v);
  EXPECT_EQ(shape, (std::vector<size_t>{2, 3}));
  std::string bytes = ReadFile(path);
  WriteFileAtomic(path, bytes.substr(0, bytes.size() - 8));
  try {
    ReadNpy(path, shape);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("got 40 data bytes for shape (2, 3)"));
  }
  fs::remove(path);
}

TEST(ViewerMapClass, RosThresholds) {
  EXPECT_EQ(MapClass(254), 0);  // p = 0
  EXPECT_EQ(MapClass(0), 1);    // p = 1
  EXPECT_EQ(MapClass(205), 2);  // unknown
  EXPECT_EQ(MapClass(127), 2);  // p = 0.5
}

}  // namespace
}  // namespace drnsim::viewer
