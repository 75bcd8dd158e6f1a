// End-to-end tests of the drnsim executable: exit codes, messages, JSON output, files.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <signal.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "test_support.h"

namespace {

using ::testing::HasSubstr;
using ::testing::Not;

struct Result {
  int exit_code = -1;
  std::string out;  // stdout and stderr together
};

// A shell command line, stdout and stderr together.
Result RunShell(const std::string& command) {
  std::string cmd = command + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

Result RunDrnsim(const std::string& args) { return RunShell(std::string(DRNSIM_EXE) + " " + args); }

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

const std::string kScenes = drnsim::test::SourceDir() + "/scenes/";

TEST(Cli, VersionAndHelp) {
  Result v = RunDrnsim("--version");
  EXPECT_EQ(v.exit_code, 0);
  EXPECT_THAT(v.out, HasSubstr("drnsim 0."));
  Result h = RunDrnsim("--help");
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_THAT(h.out, HasSubstr("scene"));
  EXPECT_EQ(RunDrnsim("").exit_code, 2);
  EXPECT_EQ(RunDrnsim("no-such-command").exit_code, 2);
}

// The docs' key tables are what the keys commands print (the libraries' tests check them
// against the field lists).
TEST(Cli, KeysCommandsPrintTheDocsTables) {
  auto table_after = [](const std::string& doc, const std::string& marker) {
    std::ifstream in(drnsim::test::SourceDir() + "/" + doc);
    std::string line, table;
    bool found = false;
    while (std::getline(in, line)) {
      if (found && (line.empty() || line[0] != '|')) break;
      if (found) table += line + "\n";
      found = found || line == marker;
    }
    return table;
  };
  const std::pair<std::string, std::string> cases[] = {
      {"config keys", "docs/config.md"},
      {"scene keys grid", "docs/scene-format.md"},
      {"scene keys uav", "docs/scene-format.md"},
      {"scene keys radio", "docs/scene-format.md"},
      {"scene keys radar", "docs/scene-format.md"},
      {"scene keys flight", "docs/flight.md"},
  };
  for (const auto& [command, doc] : cases) {
    const std::string marker = "<!-- the key table: drnsim " + command + " --markdown -->";
    const std::string table = table_after(doc, marker);
    EXPECT_THAT(table, HasSubstr("| key | default | allowed | meaning |")) << doc << ": " << marker;
    Result r = RunDrnsim(command + " --markdown");
    EXPECT_EQ(r.exit_code, 0) << r.out;
    EXPECT_EQ(r.out, table) << command;
  }
  Result plain = RunDrnsim("config keys");
  EXPECT_EQ(plain.exit_code, 0);
  EXPECT_THAT(plain.out, HasSubstr("\nradar.range_m "));
  // Negative control: a section without a field list is refused.
  EXPECT_EQ(RunDrnsim("scene keys materials").exit_code, 2);
}

TEST(Cli, SceneInfoJsonOfTheDefaultScene) {
  Result r = RunDrnsim("scene info paper-single --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["grid"]["width"], 20);
  EXPECT_EQ(j["grid"]["height"], 20);
  EXPECT_EQ(j["grid"]["cell_m"], 0.5);
  EXPECT_EQ(j["grid"]["altitude_m"], 1.5);
  EXPECT_EQ(j["free_cells"], 293);
  EXPECT_EQ(j["bounds_min_m"], nlohmann::json({0.0, 0.0, 0.0}));
  EXPECT_EQ(j["bounds_max_m"], nlohmann::json({10.0, 10.0, 3.0}));
  EXPECT_GT(j["triangles"].get<int>(), 0);
  EXPECT_EQ(j["uavs"].size(), 4u);
  EXPECT_EQ(j["targets"][0]["cell"], nlohmann::json({14, 16}));
}

TEST(Cli, SceneInfoTextNamesTheGrid) {
  Result r = RunDrnsim("scene info " + kScenes + "paper-single-plan.yaml");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("20 x 20 cells"));
  EXPECT_THAT(r.out, HasSubstr("free cells  293 of 400"));
}

TEST(Cli, SceneGridWritesRosMapAndPng) {
  std::string dir = drnsim::test::TempDir();
  Result r = RunDrnsim("scene grid paper-single --out " + dir + "/gt");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* ext : {".pgm", ".yaml", ".png"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/gt" + ext)) << ext;
  std::ifstream yaml(dir + "/gt.yaml");
  std::string text((std::istreambuf_iterator<char>(yaml)), {});
  EXPECT_THAT(text, HasSubstr("resolution: 0.5"));
  EXPECT_THAT(text, HasSubstr("image: gt.pgm"));
  // The PGM: 20 × 20, 293 free pixels (254) and 107 occupied (0).
  std::ifstream pgm(dir + "/gt.pgm", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(pgm)), {});
  ASSERT_GE(bytes.size(), 400u);
  std::string px = bytes.substr(bytes.size() - 400);
  EXPECT_EQ(std::count(px.begin(), px.end(), char(254)), 293);
  EXPECT_EQ(std::count(px.begin(), px.end(), char(0)), 107);
}

// Two rooms without a door, the target in the east one (docs/grid.md, "Reachability"): scene
// info counts the regions by hand (12 + 12 free cells), marks the target, and a run refuses it
// with exit 2 naming the target's key — until a UAV starts in its room.
TEST(Cli, UnreachableTargetIsReportedAndRefused) {
  const std::string dir = drnsim::test::TempDir();
  auto scene = [](const char* east_row) {
    return std::string(
               "name: two-rooms\ngeometry:\n  plans:\n    - ascii: |\n        ###########\n"
               "        #A...#....#\n        #....#..S.#\n        ") +
           east_row +
           "\n        ###########\nuavs:\n  - {mark: A}\n  - {mark: B}\n"
           "targets:\n  - {mark: S, name: victim}\n";
  };
  WriteText(dir + "/cut.yaml", scene("#B...#....#"));
  Result info = RunDrnsim("scene info " + dir + "/cut.yaml --json");
  ASSERT_EQ(info.exit_code, 0) << info.out;
  const auto j = nlohmann::json::parse(info.out);
  EXPECT_EQ(j["reachability"]["reachable_free_cells"], 12);
  EXPECT_EQ(j["reachability"]["unreachable_free_cells"], 12);
  ASSERT_EQ(j["reachability"]["regions"].size(), 2u);
  EXPECT_EQ(j["reachability"]["regions"][1]["cells_min"], nlohmann::json({6, 1}));
  EXPECT_EQ(j["reachability"]["regions"][1]["cells_max"], nlohmann::json({9, 3}));
  EXPECT_EQ(j["targets"][0]["reachable"], false);
  Result text = RunDrnsim("scene info " + dir + "/cut.yaml");
  EXPECT_THAT(text.out, HasSubstr("reachable   12 free cells from the UAV starts, 12 unreachable"));
  EXPECT_THAT(text.out, HasSubstr("UNREACHABLE"));
  Result run = RunDrnsim("run " + dir + "/cut.yaml --set mc_runs=1 --set episodes=1 --out " + dir +
                         "/out --quiet");
  EXPECT_EQ(run.exit_code, 2) << run.out;
  EXPECT_THAT(run.out, HasSubstr("key 'targets[0].mark': got target 'victim' in cell [8, 2]"));
  // Negative control: UAV B in the east room.
  WriteText(dir + "/open.yaml", scene("#....#B...#"));
  Result ok = RunDrnsim("scene info " + dir + "/open.yaml --json");
  ASSERT_EQ(ok.exit_code, 0) << ok.out;
  EXPECT_EQ(nlohmann::json::parse(ok.out)["reachability"]["unreachable_free_cells"], 0);
  EXPECT_EQ(nlohmann::json::parse(ok.out)["targets"][0]["reachable"], true);
  Result run2 = RunDrnsim("run " + dir + "/open.yaml --set mc_runs=1 --set episodes=1 --out " +
                          dir + "/out2 --quiet");
  EXPECT_EQ(run2.exit_code, 0) << run2.out;
}

// Every bad-input case: exit code 2 and one message naming the file, line and key.
TEST(Cli, BadScenesExitWithCode2AndANamedKey) {
  std::string dir = drnsim::test::TempDir();
  std::string base =
      "geometry:\n  plans:\n    - ascii: |\n        #####\n        #...#\n        #...#\n        "
      "#####\n";
  struct Case {
    std::string name, yaml, expect;
  } cases[] = {
      {"unknown", base + "colour: red\n", "unknown.yaml:8: key 'colour': got an unknown key"},
      {"type", base + "uav:\n  radius_m: big\n", "type.yaml:9: key 'uav.radius_m': got 'big'"},
      {"mesh", "geometry:\n  meshes:\n    - file: nothere.obj\n",
       "mesh.yaml:3: key 'geometry.meshes[0].file'"},
      {"empty", "grid: {cell_m: 0.5}\n", "key 'geometry': got no meshes and no plans"},
      {"delta", base + "grid:\n  cell_m: 0\n", "delta.yaml:9: key 'grid.cell_m': got 0"},
      {"wall", base + "uavs:\n  - {cell: [0, 1]}\n",
       "wall.yaml:9: key 'uavs[0].cell': got cell [0, 1] (a UAV start inside a wall"},
      {"outside", base + "uavs:\n  - {cell: [7, 1]}\n",
       "outside.yaml:9: key 'uavs[0].cell': got cell [7, 1] (a UAV start outside the grid)"},
      {"target", base + "targets:\n  - {position_m: [0.1, 0.1]}\n",
       "key 'targets[0].position_m': got position [0.100, 0.100] m (a target inside a wall"},
      {"twice", base + "uavs:\n  - {cell: [1, 1]}\n  - {position_m: [0.75, 0.75]}\n",
       "twice.yaml:10: key 'uavs[1].position_m': got cell [1, 1], already the start of UAV 0, "
       "expected one UAV per cell"},
  };
  for (const auto& c : cases) {
    std::string path = dir + "/" + c.name + ".yaml";
    WriteText(path, c.yaml);
    Result r = RunDrnsim("scene info " + path);
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.out;
    EXPECT_THAT(r.out, HasSubstr(c.expect)) << c.name;
    EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << c.name << ": one line: " << r.out;
  }
  Result missing = RunDrnsim("scene info /no/such/file.yaml");
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.out, HasSubstr("/no/such/file.yaml"));
}

// --threads and --mc are shared by run, experiment and sweep (common_options.h): a negative
// value is an error naming the option on every command, before any work.
TEST(Cli, NegativeThreadsOrMcIsAnErrorOnEveryCommand) {
  for (const std::string cmd : {"run paper-single", "experiment fig11", "sweep no-file.yaml"}) {
    Result t = RunDrnsim(cmd + " --threads -2");
    EXPECT_EQ(t.exit_code, 2) << cmd << ": " << t.out;
    EXPECT_THAT(t.out, HasSubstr("--threads")) << cmd;
    EXPECT_THAT(t.out, HasSubstr("got -2")) << cmd;
  }
  for (const std::string cmd : {"run paper-single", "experiment fig11"}) {
    Result m = RunDrnsim(cmd + " --mc -1");
    EXPECT_EQ(m.exit_code, 2) << cmd << ": " << m.out;
    EXPECT_THAT(m.out, HasSubstr("--mc")) << cmd;
    EXPECT_THAT(m.out, HasSubstr("got -1")) << cmd;
  }
}

// TBB died with SIGSEGV at 65537 threads: the count is bounded, on the option and on the key.
TEST(Cli, ThreadCountAboveTheBoundIsAnError) {
  for (const std::string cmd : {"run paper-single", "experiment fig11", "sweep no-file.yaml"}) {
    Result t = RunDrnsim(cmd + " --threads 65537");
    EXPECT_EQ(t.exit_code, 2) << cmd << ": " << t.out;
    EXPECT_THAT(t.out, HasSubstr("--threads")) << cmd;
    EXPECT_THAT(t.out, HasSubstr("got 65537, expected N in 1..1024")) << cmd;
  }
  Result k = RunDrnsim("run paper-single --set threads=100000");
  EXPECT_EQ(k.exit_code, 2) << k.out;
  EXPECT_THAT(k.out, HasSubstr("key 'threads': got 100000, expected 0 (all cores) to 1024"));
}

const char* kRoomScene = R"(name: room
geometry:
  plans:
    - ascii: |
        ##########
        #A......S#
        #........#
        #B.......#
        ##########
uavs:
  - {mark: A}
  - {mark: B}
targets:
  - {mark: S}
)";

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

TEST(Cli, RunWritesEveryOutput) {
  std::string dir = drnsim::test::TempDir();
  WriteText(dir + "/room.yaml", kRoomScene);
  Result r = RunDrnsim("run " + dir + "/room.yaml --mc 3 --set episodes=5 --set steps=20 --out " +
                       dir + "/out --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("SR cumulative"));
  for (const char* f :
       {"config.yaml", "sr.csv", "is.csv", "summary.json", "trajectories.csv", "q_shared.npy",
        "belief_uav0.pgm", "belief_uav0.yaml", "belief_uav1.png", "belief_team.png",
        "ground_truth.pgm", "octomap_team.bt", "octomap_uav1.bt", "runs/run_00002.json"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/out/" + f)) << f;
  auto j = nlohmann::json::parse(Slurp(dir + "/out/summary.json"));
  ASSERT_EQ(j["sr_by_episode"].size(), 5u);
  for (double v : j["sr_by_episode"]) {
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 1.0);
  }
  EXPECT_GT(j["uav_steps_per_s"].get<double>(), 0);
  EXPECT_EQ(j["uav_steps"], 3 * 5 * 20 * 2);
  // sr.csv: a header and one row per episode.
  std::string csv = Slurp(dir + "/out/sr.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 6);
}

// docs/performance.md, "World build": the last line reports the build and the radar cache; a
// second run reads the entries the first traced from the disk cache ($DRNSIM_CACHE_DIR) and
// traces none; --no-cache neither reads nor writes it. The results are the same.
TEST(Cli, RunKeepsTheRadarCacheOnDisk) {
  std::string dir = drnsim::test::TempDir();
  WriteText(dir + "/room.yaml", kRoomScene);
  const std::string env = "DRNSIM_CACHE_DIR=" + dir + "/cache ";
  const std::string args =
      " run " + dir + "/room.yaml --mc 2 --set episodes=3 --set steps=20 --out ";
  Result a = RunShell(env + DRNSIM_EXE + args + dir + "/a --quiet");
  ASSERT_EQ(a.exit_code, 0) << a.out;
  EXPECT_THAT(a.out, HasSubstr("world built in "));
  EXPECT_THAT(a.out, HasSubstr("during the runs), 0 from disk)"));
  int files = 0;
  for (const auto& f : std::filesystem::directory_iterator(dir + "/cache"))
    files += f.path().extension() == ".drc";
  EXPECT_EQ(files, 1);
  Result b = RunShell(env + DRNSIM_EXE + args + dir + "/b --quiet");
  ASSERT_EQ(b.exit_code, 0) << b.out;
  EXPECT_THAT(b.out, HasSubstr("radar cache 0 of "));
  auto ja = nlohmann::json::parse(Slurp(dir + "/a/summary.json"));
  auto jb = nlohmann::json::parse(Slurp(dir + "/b/summary.json"));
  EXPECT_EQ(ja["sr_by_episode"], jb["sr_by_episode"]);
  EXPECT_GT(ja["radar_cache"]["traced"].get<int>(), 0);
  EXPECT_EQ(jb["radar_cache"]["traced"].get<int>(), 0);
  EXPECT_EQ(jb["radar_cache"]["from_disk"], ja["radar_cache"]["ready"]);
  EXPECT_GE(jb["world_build_cpu_s"].get<double>(), 0.0);
  EXPECT_EQ(jb["world_build_wall_s"], jb["world_build_s"]);
  Result c = RunShell(env + DRNSIM_EXE + args + dir + "/c --quiet --no-cache");
  ASSERT_EQ(c.exit_code, 0) << c.out;
  EXPECT_THAT(c.out, Not(HasSubstr("from disk")));
  auto jc = nlohmann::json::parse(Slurp(dir + "/c/summary.json"));
  EXPECT_EQ(jc["sr_by_episode"], ja["sr_by_episode"]);
  EXPECT_GT(jc["radar_cache"]["traced"].get<int>(), 0);
  EXPECT_EQ(jc["radar_cache"]["file"], "");
}

// A run started with a relative scene path can be viewed and resumed from another folder:
// config.yaml stores the scene as an absolute path (built-in names stay names).
TEST(Cli, RunDirectoryResolvesItsSceneFromAnyFolder) {
  const std::string dir = drnsim::test::TempDir();
  std::filesystem::create_directories(dir + "/a");
  std::filesystem::create_directories(dir + "/b");
  WriteText(dir + "/a/room.yaml", kRoomScene);
  const std::string exe = DRNSIM_EXE;
  Result r = RunShell("cd " + dir + "/a && " + exe +
                      " run room.yaml --mc 2 --set episodes=2 --set steps=5 --threads 1 --quiet"
                      " --out ../run");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string config = Slurp(dir + "/run/config.yaml");
  EXPECT_THAT(config,
              HasSubstr("scene: " + std::filesystem::canonical(dir + "/a/room.yaml").string()));
  // From another folder: the room file is not reachable by the path as typed.
  Result v = RunShell("cd " + dir + "/b && " + exe + " view ../run --out site");
  EXPECT_EQ(v.exit_code, 0) << v.out;
  Result res = RunShell("cd " + dir + "/b && " + exe + " run --resume ../run --quiet");
  EXPECT_EQ(res.exit_code, 0) << res.out;
  // A built-in name stays a name.
  Result n = RunDrnsim(
      "run paper-single --mc 1 --set episodes=1 --set steps=2 --threads 1 "
      "--set is_episodes=none --quiet --out " +
      dir + "/named");
  ASSERT_EQ(n.exit_code, 0) << n.out;
  EXPECT_THAT(Slurp(dir + "/named/config.yaml"), HasSubstr("scene: paper-single\n"));
}

TEST(Cli, RunRejectsBadConfigValuesWithCode2) {
  Result r = RunDrnsim("run --set cooperation=tcp --quiet --out /tmp/never");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("cooperation"));
  EXPECT_THAT(r.out, HasSubstr("dc_bestabs"));
  r = RunDrnsim("run --set episodes=0 --quiet --out /tmp/never");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out, HasSubstr("key 'episodes': got 0"));
}

// Kill a run midway (SIGKILL: no chance to clean up), resume it, and compare with an
// uninterrupted run: every result file is identical.
TEST(Cli, KilledRunResumesToTheSameResult) {
  std::string dir = drnsim::test::TempDir();
  WriteText(dir + "/room.yaml", kRoomScene);
  const std::string common =
      dir + "/room.yaml --mc 8 --set episodes=12 --set steps=40 --threads 1 --quiet";
  Result full = RunDrnsim("run " + common + " --out " + dir + "/full");
  ASSERT_EQ(full.exit_code, 0) << full.out;

  pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    std::string out = dir + "/part";
    execl(DRNSIM_EXE, DRNSIM_EXE, "run", (dir + "/room.yaml").c_str(), "--mc", "8", "--set",
          "episodes=12", "--set", "steps=40", "--threads", "1", "--quiet", "--out", out.c_str(),
          static_cast<char*>(nullptr));
    _exit(127);
  }
  // Wait for the second run record, then kill the process mid-sweep.
  for (int i = 0; i < 2000 && !std::filesystem::exists(dir + "/part/runs/run_00001.json"); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  int records = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/part/runs"))
    records += e.path().extension() == ".json";
  EXPECT_LT(records, 8) << "the run finished before it was killed; the test proves nothing";

  Result resumed = RunDrnsim("run --resume " + dir + "/part --quiet");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  for (const char* f : {"sr.csv", "is.csv", "trajectories.csv", "q_shared.npy", "belief_team.pgm"})
    EXPECT_EQ(Slurp(dir + "/full/" + f), Slurp(dir + "/part/" + f)) << f;
  auto a = nlohmann::json::parse(Slurp(dir + "/full/summary.json"));
  auto b = nlohmann::json::parse(Slurp(dir + "/part/summary.json"));
  EXPECT_EQ(a["sr_by_episode"], b["sr_by_episode"]);
  EXPECT_EQ(a["mean_khat"], b["mean_khat"]);
  EXPECT_GT(b["runs_resumed"].get<int>(), 0);
}

TEST(Cli, BenchQuickJsonListsEveryFigure) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "timings under the address sanitizer mean nothing";
#endif
  Result r = RunDrnsim("bench --quick --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out.substr(r.out.find('[')));
  ASSERT_GE(j.size(), 9u);
  for (const auto& e : j) {
    for (const char* k : {"name", "value", "unit", "reference", "ratio"})
      EXPECT_TRUE(e.contains(k)) << k;
    EXPECT_GT(e["value"].get<double>(), 0) << e["name"];
    EXPECT_NEAR(e["ratio"].get<double>(), e["value"].get<double>() / e["reference"].get<double>(),
                1e-9);
  }
}

}  // namespace
