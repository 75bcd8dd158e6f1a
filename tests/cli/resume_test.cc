// End-to-end tests of what `drnsim run`, `experiment` and `sweep` do to their result
// directories (docs/config.md, "result directories", "run records", "interrupting and
// resuming"): a refused command leaves the directory byte for byte as it was, a damaged record
// is refused by name, a damaged artifact is repaired by a resume, and SIGINT / SIGTERM stop
// cleanly with the command that continues, which then gives the uninterrupted result.
#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "test_support.h"

namespace {
namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

struct Result {
  int exit_code = -1;
  std::string out;  // stdout and stderr together
};

// `args` through the shell, with the executable's path for the word "drnsim" in front.
Result Drnsim(const std::string& args) {
  const std::string cmd = std::string(DRNSIM_EXE) + " " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// Every regular file under `dir`, by relative path, with its bytes.
std::map<std::string, std::string> Tree(const std::string& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) files[fs::relative(e.path(), dir).string()] = Slurp(e.path().string());
  return files;
}

void ExpectSameTree(const std::map<std::string, std::string>& before, const std::string& dir) {
  const auto after = Tree(dir);
  std::vector<std::string> a, b;
  for (const auto& [k, v] : before) a.push_back(k);
  for (const auto& [k, v] : after) b.push_back(k);
  ASSERT_EQ(a, b) << "files were added or removed in " << dir;
  for (const auto& [k, v] : before) EXPECT_TRUE(v == after.at(k)) << k << " was changed";
}

// The summary.json and experiment.json keys that measure time or this invocation's history
// (docs/scale-out.md, "files"), and timing.json as a whole: everything else must be identical.
void ExpectSameResults(const std::string& ref, const std::string& dir) {
  auto ra = Tree(ref), rb = Tree(dir);
  std::vector<std::string> a, b;
  for (const auto& [k, v] : ra) a.push_back(k);
  for (const auto& [k, v] : rb) b.push_back(k);
  ASSERT_EQ(a, b);
  for (const auto& [k, v] : ra) {
    const std::string name = fs::path(k).filename().string();
    if (name == "timing.json") continue;
    if (name == "summary.json" || name == "experiment.json") {
      auto ja = nlohmann::json::parse(v), jb = nlohmann::json::parse(rb[k]);
      for (auto* j : {&ja, &jb}) {
        for (const char* t :
             {"wall_s", "cpu_s", "world_build_s", "uav_steps_per_s", "uav_steps_per_cpu_s",
              "runs_resumed", "world_build_wall_s", "world_build_cpu_s", "radar_cache"})
          j->erase(t);
        if (j->contains("curves"))
          for (auto& c : (*j)["curves"])
            for (const char* t : {"wall_s", "runs_resumed", "status"}) c.erase(t);
      }
      EXPECT_EQ(ja, jb) << k;
      continue;
    }
    EXPECT_TRUE(v == rb[k]) << k << " differs";
  }
}

// The small room of the other CLI tests: runs of a few milliseconds.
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

std::string RoomRun(const std::string& dir, int mc, const std::string& extra = "") {
  return "run " + dir + "/room.yaml --mc " + std::to_string(mc) +
         " --set episodes=6 --set steps=30 --threads 1 --quiet " + extra;
}

// A run directory refused by run, experiment and sweep alike: exit 2, and not a byte of it
// changed (before the fix, the refused run had already rewritten config.yaml, and experiment
// and sweep wrote their files beside the run's); the original still resumes.
TEST(CliResultDirs, RefusedCommandsLeaveTheRunDirectoryByteIdentical) {
  const std::string dir = drnsim::test::TempDir();
  WriteText(dir + "/room.yaml", kRoomScene);
  ASSERT_EQ(Drnsim(RoomRun(dir, 3, "--out " + dir + "/ref")).exit_code, 0);
  ASSERT_EQ(Drnsim(RoomRun(dir, 3, "--out " + dir + "/out")).exit_code, 0);
  fs::remove(dir + "/out/runs/run_00002.json");  // an interrupted run
  const auto before = Tree(dir + "/out");
  WriteText(dir + "/sweep.yaml", "scene: " + dir +
                                     "/room.yaml\nset: {episodes: 2, steps: 10}\nmc_runs: 1\n"
                                     "grid:\n  xi: [0, 0.3]\n");
  const std::vector<std::string> refused = {
      RoomRun(dir, 3, "--set seed=9 --out " + dir + "/out"),  // another config, no --resume
      RoomRun(dir, 3, "--out " + dir + "/out"),               // the same config, no --resume
      "run --resume " + dir + "/out --set seed=9 --quiet",    // a resume with another config
      "run --resume " + dir + "/out --mc 5 --quiet",
      "experiment fig11 --mc 1 --set episodes=2 --set steps=10 --set radar.noise=off --out " + dir +
          "/out --quiet",
      "sweep " + dir + "/sweep.yaml --out " + dir + "/out --quiet",
      "sweep " + dir + "/sweep.yaml --out " + dir + "/out --resume --quiet",
  };
  for (const auto& cmd : refused) {
    const Result r = Drnsim(cmd);
    EXPECT_EQ(r.exit_code, 2) << cmd << ": " << r.out;
    EXPECT_THAT(r.out, HasSubstr(dir + "/out")) << cmd;
    ExpectSameTree(before, dir + "/out");
  }
  // The original resumes to the uninterrupted result.
  const Result resumed = Drnsim("run --resume " + dir + "/out --quiet");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.out;
  ExpectSameResults(dir + "/ref", dir + "/out");
}

// An edited record and a truncated one: --resume refuses each, naming it, with the directory
// untouched; deleting it recomputes that run.
TEST(CliResultDirs, ResumeRefusesAnEditedOrTruncatedRecord) {
  const std::string dir = drnsim::test::TempDir();
  WriteText(dir + "/room.yaml", kRoomScene);
  ASSERT_EQ(Drnsim(RoomRun(dir, 4, "--out " + dir + "/ref")).exit_code, 0);
  fs::copy(dir + "/ref", dir + "/out", fs::copy_options::recursive);
  fs::remove(dir + "/out/runs/run_00003.json");

  const std::string record = dir + "/out/runs/run_00001.json";
  const std::string original = Slurp(record);
  auto j = nlohmann::json::parse(original);
  j["khat"][0] = j["khat"][0].get<int>() == 3 ? 4 : 3;  // one success step changed
  const std::string edited = j.dump() + "\n";
  const std::string truncated = original.substr(0, original.size() / 2);
  for (const std::string& damaged : {edited, truncated}) {
    WriteText(record, damaged);
    const auto before = Tree(dir + "/out");
    const Result r = Drnsim("run --resume " + dir + "/out --quiet");
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_THAT(r.out, HasSubstr(record + ": key 'checksum'"));
    EXPECT_THAT(r.out, HasSubstr("checksum mismatch: the record was edited or truncated; delete "
                                 "it to recompute that run"));
    ExpectSameTree(before, dir + "/out");
  }
  fs::remove(record);
  const Result r = Drnsim("run --resume " + dir + "/out --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  ExpectSameResults(dir + "/ref", dir + "/out");
}

// A truncated q_shared.npy (and a lost belief map) in a finished directory: the resume checks
// run 0's artifacts against its record, recomputes run 0 and rewrites them, byte for byte.
TEST(CliResultDirs, ResumeRepairsATruncatedArtifact) {
  const std::string dir = drnsim::test::TempDir();
  WriteText(dir + "/room.yaml", kRoomScene);
  ASSERT_EQ(Drnsim(RoomRun(dir, 3, "--out " + dir + "/ref")).exit_code, 0);
  fs::copy(dir + "/ref", dir + "/out", fs::copy_options::recursive);
  const std::string q = Slurp(dir + "/out/q_shared.npy");
  ASSERT_GT(q.size(), 200u);
  WriteText(dir + "/out/q_shared.npy", q.substr(0, q.size() / 3));
  fs::remove(dir + "/out/belief_team.pgm");
  const Result r = Drnsim("run --resume " + dir + "/out --quiet");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(Slurp(dir + "/out/q_shared.npy") == Slurp(dir + "/ref/q_shared.npy"));
  EXPECT_TRUE(Slurp(dir + "/out/belief_team.pgm") == Slurp(dir + "/ref/belief_team.pgm"));
  ExpectSameResults(dir + "/ref", dir + "/out");
}

// Records of a drnsim before checksums (no `checksum`, no `artifacts`) are kept as they are,
// with a note; run 0 is recomputed because its record does not list its artifacts.
TEST(CliResultDirs, RecordsWithoutAChecksumAreKeptWithANote) {
  const std::string dir = drnsim::test::TempDir();
  WriteText(dir + "/room.yaml", kRoomScene);
  ASSERT_EQ(Drnsim(RoomRun(dir, 4, "--out " + dir + "/ref")).exit_code, 0);
  fs::copy(dir + "/ref", dir + "/out", fs::copy_options::recursive);
  for (int r = 0; r < 4; ++r) {
    const std::string path = dir + "/out/runs/run_0000" + std::to_string(r) + ".json";
    auto j = nlohmann::json::parse(Slurp(path));
    j.erase("checksum");
    j.erase("artifacts");
    WriteText(path, j.dump() + "\n");  // the format of the older drnsim
  }
  fs::remove(dir + "/out/runs/run_00002.json");
  fs::remove(dir + "/out/sr.csv");
  const std::string legacy = Slurp(dir + "/out/runs/run_00001.json");
  const Result r = Drnsim("run --resume " + dir + "/out");  // not --quiet: the note
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_THAT(r.out, HasSubstr("2 run records without a checksum (written by an older drnsim) "
                               "kept unverified"));
  EXPECT_EQ(Slurp(dir + "/out/runs/run_00001.json"), legacy);  // kept as it was
  for (const char* f : {"sr.csv", "is.csv", "q_shared.npy", "runs/run_00000.json",
                        "runs/run_00002.json", "trajectories.csv"})
    EXPECT_TRUE(Slurp(dir + "/ref/" + f) == Slurp(dir + "/out/" + f)) << f;
}

// ---- SIGINT and SIGTERM ----------------------------------------------------------------

// drnsim with `args` in the background, stdout and stderr into files.
pid_t Spawn(const std::vector<std::string>& args, const std::string& out, const std::string& err) {
  std::vector<std::string> words{DRNSIM_EXE};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const int o = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(o, STDOUT_FILENO);
    ::dup2(e, STDERR_FILENO);
    ::execv(DRNSIM_EXE, argv.data());
    _exit(127);
  }
  return pid;
}

bool WaitForFile(const std::string& path, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  while (!fs::exists(path)) {
    if (std::chrono::steady_clock::now() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

// The exit code, or -1 (after SIGKILL) when the process does not end within `seconds`, or
// 1000 + the signal that killed it.
int WaitExit(pid_t pid, double seconds) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int status = 0;
  while (::waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > end) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      return -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1000 + WTERMSIG(status);
}

int CountFiles(const std::string& dir, const std::string& part) {
  int n = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    n += e.is_regular_file() && e.path().filename().string().find(part) != std::string::npos;
  return n;
}

// What every stop test checks: started with `args`, stopped by `sig` (twice when `twice`) once
// `first_record` exists, the process exits with 128 + sig, says how to continue with a command
// that begins with `resume_prefix`, leaves no temporary file and not every record; that command
// then gives the files of the uninterrupted `reference`.
void StopAndResume(const std::string& dir, const std::vector<std::string>& args, int sig,
                   bool twice, const std::string& first_record, const std::string& out_dir,
                   int total_records, const std::string& resume_prefix,
                   const std::string& reference) {
  const pid_t pid = Spawn(args, dir + "/stop.out", dir + "/stop.err");
  ASSERT_GT(pid, 0);
  const bool started = WaitForFile(first_record, 60);
  ::kill(pid, sig);
  if (twice) ::kill(pid, sig);
  const int code = WaitExit(pid, 60);
  ASSERT_TRUE(started) << "no record within 60 s: " << Slurp(dir + "/stop.err");
  const std::string err = Slurp(dir + "/stop.err");
  EXPECT_EQ(code, 128 + sig) << err;
  EXPECT_EQ(CountFiles(out_dir, ".tmp."), 0) << "a temporary file was left behind";
  EXPECT_LT(CountFiles(out_dir, "run_0"), total_records)
      << "everything finished before the signal; the test proves nothing";
  const std::string marker = "drnsim: continue with: ";
  const size_t at = err.find(marker);
  ASSERT_NE(at, std::string::npos) << err;
  const std::string command =
      err.substr(at + marker.size(), err.find('\n', at) - at - marker.size());
  EXPECT_THAT(command, testing::StartsWith(resume_prefix));
  // The printed command itself, with this build's executable for "drnsim".
  ASSERT_EQ(command.rfind("drnsim ", 0), 0u) << command;
  const Result r = Drnsim(command.substr(7) + " --quiet");
  ASSERT_EQ(r.exit_code, 0) << command << ": " << r.out;
  ExpectSameResults(reference, out_dir);
}

TEST(CliStop, RunStopsOnSigtermAndSigintAndResumesToTheSameResult) {
  const std::string dir = drnsim::test::TempDir();
  WriteText(dir + "/room.yaml", kRoomScene);
  const std::vector<std::string> args = {
      "run",   dir + "/room.yaml", "--mc",      "60", "--set",  "episodes=12",
      "--set", "steps=40",         "--threads", "2",  "--quiet"};
  auto with_out = [&](const std::string& out) {
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--out", out});
    return a;
  };
  const Result ref =
      Drnsim("run " + dir + "/room.yaml --mc 60 --set episodes=12 --set steps=40 --quiet --out " +
             dir + "/ref");
  ASSERT_EQ(ref.exit_code, 0) << ref.out;
  struct Case {
    const char* name;
    int sig;
    bool twice;
  };
  for (const Case c :
       {Case{"term", SIGTERM, false}, Case{"int", SIGINT, false}, Case{"int2", SIGINT, true}}) {
    SCOPED_TRACE(c.name);
    const std::string out = dir + "/" + c.name;
    StopAndResume(dir, with_out(out), c.sig, c.twice, out + "/runs/run_00001.json", out, 60,
                  "drnsim run --resume " + out, dir + "/ref");
    if (!c.twice) {
      EXPECT_THAT(Slurp(dir + "/stop.err"),
                  HasSubstr(std::string("drnsim: stopped by ") +
                            (c.sig == SIGINT ? "SIGINT" : "SIGTERM") + ": "));
      EXPECT_THAT(Slurp(dir + "/stop.err"), HasSubstr(" of 60 runs are stored in " + out));
    }
  }
}

TEST(CliStop, SweepStopsOnSigtermAndResumesToTheSameResult) {
  const std::string dir = drnsim::test::TempDir();
  WriteText(dir + "/room.yaml", kRoomScene);
  WriteText(dir + "/sweep.yaml", "scene: " + dir +
                                     "/room.yaml\nset: {episodes: 12, steps: 40}\nmc_runs: 15\n"
                                     "grid:\n  cooperation: [il, cc]\n  xi: [0, 0.3]\n");
  const Result ref =
      Drnsim("sweep " + dir + "/sweep.yaml --set seed=3 --out " + dir + "/ref --threads 2 --quiet");
  ASSERT_EQ(ref.exit_code, 0) << ref.out;
  const std::string out = dir + "/out";
  StopAndResume(
      dir,
      {"sweep", dir + "/sweep.yaml", "--set", "seed=3", "--out", out, "--threads", "2", "--quiet"},
      SIGTERM, false, out + "/points/p0000/runs/run_00001.json", out, 60,
      "drnsim sweep " + dir + "/sweep.yaml --out " + out + " --set seed=3 --resume", dir + "/ref");
  EXPECT_THAT(Slurp(dir + "/stop.err"), HasSubstr(" of 60 units are stored in " + out));
}

TEST(CliStop, ExperimentStopsOnSigintAndResumesToTheSameResult) {
  if (drnsim::test::UnderSanitizer()) GTEST_SKIP() << "two paper-single worlds: release only";
  const std::string dir = drnsim::test::TempDir();
  const std::vector<std::string> sets = {"--set",    "episodes=10", "--set",
                                         "steps=40", "--set",       "radar.noise=off"};
  std::string ref_cmd = "experiment fig11 --mc 30 --threads 2 --quiet --out " + dir + "/ref";
  for (const auto& s : sets) ref_cmd += " " + s;
  const Result ref = Drnsim(ref_cmd);
  ASSERT_EQ(ref.exit_code, 0) << ref.out;
  const std::string out = dir + "/out";
  // One thread: runs in order, so the signal comes while curve il runs.
  std::vector<std::string> args = {"experiment", "fig11",   "--mc",  "30", "--threads",
                                   "1",          "--quiet", "--out", out};
  args.insert(args.end(), sets.begin(), sets.end());
  StopAndResume(dir, args, SIGINT, false, out + "/il/runs/run_00001.json", out, 90,
                "drnsim experiment fig11 --out " + out +
                    " --mc 30 --set episodes=10 --set steps=40 --set radar.noise=off --resume",
                dir + "/ref");
  EXPECT_THAT(Slurp(dir + "/stop.err"), HasSubstr("experiment fig11, curve il: "));
}

}  // namespace
