// Mutation test of every input reader, through the real executable: a seeded (deterministic)
// generator makes a few hundred broken variants of the shipped scenes (scenes/*.yaml), of the
// files they name (ROS map YAML and PGM, ASCII plan, OBJ and COLLADA meshes) and of a mission
// config (deleted and duplicated keys and lines, wrong types, NaN / inf / huge / negative
// numbers, junk bytes, truncation, special files such as /dev/zero for file-valued keys), and
// runs each one: `drnsim scene info MUTANT` for scenes, `drnsim run ROOM --config MUTANT` with
// one short run for configs. Every mutant must end with exit code 0 (still valid) or 2 (one
// line "drnsim: error: ...", after any "drnsim: warning: ..." lines), never a signal, never
// "internal error", within a time cap and under an address-space cap. A failure prints the mutant
// and its command.
//
// Under the address sanitizer (CI's asan preset) half of the mutants run, without the
// address-space cap (ASan reserves terabytes of shadow memory) and with a longer time cap.
// DRNSIM_MUTANTS=F scales the number of mutants by F (e.g. 4 for a long local run).
#include <fmt/format.h>
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <string_view>
#include <thread>

#include "drnsim/core/random.h"
#include "run_process.h"
#include "test_support.h"

namespace {

namespace fs = std::filesystem;
using drnsim::RandomStream;

constexpr uint64_t kSeed = 0x5EED'2821C5D;
#if defined(__SANITIZE_ADDRESS__)
constexpr bool kSanitizer = true;
#else
constexpr bool kSanitizer = false;
#endif
// A normal `scene info` of the biggest shipped scene or a short run needs < 256 MiB of address
// space (measured with ulimit -v; Embree and TBB reserve some): 4 GiB is 16 times that.
constexpr uint64_t kAddressSpaceCap = kSanitizer ? 0 : uint64_t{4} << 30;
constexpr double kTimeCap_s = kSanitizer ? 90 : 20;
constexpr int kWorkers = 2;  // the machine's two cores

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}
void Write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary | std::ios::trunc) << text;
}
std::string ReplaceAll(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = s.find(from); p != std::string::npos; p = s.find(from, p + to.size()))
    s.replace(p, from.size(), to);
  return s;
}

// ---- mutation operators -------------------------------------------------------------------

struct Rng {
  RandomStream s;
  size_t Below(size_t n) { return n == 0 ? 0 : s.UniformInt(static_cast<uint32_t>(n)); }
  template <typename T>
  const T& Pick(const std::vector<T>& v) {
    return v[Below(v.size())];
  }
};

// Values that break types, ranges and conversions.
const std::vector<std::string>& WeirdValues() {
  static const std::vector<std::string> v = {".nan",
                                             "nan",
                                             ".inf",
                                             "-.inf",
                                             "inf",
                                             "1e308",
                                             "-1e308",
                                             "1e999",
                                             "1e-320",
                                             "0",
                                             "-0",
                                             "-1",
                                             "-1e9",
                                             "2147483647",
                                             "2147483648",
                                             "-2147483649",
                                             "9223372036854775808",
                                             "1e6",
                                             "1e9",
                                             "0.000001",
                                             "abc",
                                             "''",
                                             "~",
                                             "[]",
                                             "{}",
                                             "[1, 2, 3]",
                                             "[nan, 1]",
                                             "{a: 1}",
                                             "true",
                                             "0x10",
                                             "1_000",
                                             "\"\\xff\"",
                                             "!!binary aGVsbG8=",
                                             "*undefined",
                                             "&a 1",
                                             "/dev/zero",
                                             "/dev/urandom",
                                             "/dev/null",
                                             "/",
                                             std::string(5000, 'x'),
                                             "\"a\\tb\"",
                                             "- 1",
                                             "? x",
                                             "1e-9",
                                             "100000",
                                             "-100000",
                                             "65",
                                             "4097",
                                             "0.5"};
  return v;
}

// Numbers that stress bounds (in place of a numeric token).
const std::vector<std::string>& WeirdNumbers() {
  static const std::vector<std::string> v = {
      "nan",  "-nan", "inf",   "-inf", "1e39",       "-1e39", "1e308",      "1e-300", "0",
      "-0",   "-1",   "1e6",   "1e12", "2147483648", "-7",    "4294967296", "0.0001", "123456789",
      "1e-5", "1e5",  "99999", "-1e6", "3.4e38",     "1e+2",  "0x1p3"};
  return v;
}

// The files a file-valued key may be made to name (some are created in `dir`).
std::vector<std::string> SpecialPaths(const std::string& dir) {
  return {"/dev/zero",      "/dev/urandom",      "/dev/null",         "/",
          dir + "/fifo",    dir + "/loop_a",     dir + "/sparse_big", dir + "/junk.bin",
          dir + "/no/such", dir + "/empty.file", "/proc/self/status", dir};
}

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> out;
  size_t start = 0;
  while (start < text.size()) {
    size_t nl = text.find('\n', start);
    if (nl == std::string::npos) nl = text.size();
    out.push_back(text.substr(start, nl - start));
    start = nl + 1;
  }
  return out;
}
std::string Join(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// Positions [begin, end) of numeric tokens in `s`.
std::vector<std::pair<size_t, size_t>> NumberTokens(const std::string& s) {
  std::vector<std::pair<size_t, size_t>> out;
  for (size_t i = 0; i < s.size();) {
    const bool start =
        (std::isdigit(static_cast<unsigned char>(s[i])) ||
         (s[i] == '-' && i + 1 < s.size() && std::isdigit(static_cast<unsigned char>(s[i + 1])))) &&
        (i == 0 || !std::isalnum(static_cast<unsigned char>(s[i - 1])));
    if (!start) {
      ++i;
      continue;
    }
    size_t j = i + 1;
    while (j < s.size() && (std::isalnum(static_cast<unsigned char>(s[j])) || s[j] == '.' ||
                            s[j] == '+' || s[j] == '-'))
      ++j;
    out.emplace_back(i, j);
    i = j;
  }
  return out;
}

struct Mutation {
  std::string text;
  std::string what;  // which operator, where
};

// One mutation of a YAML text. `file_keys` are the keys whose values name files.
Mutation MutateYaml(const std::string& text, Rng& rng, const std::string& dir) {
  std::vector<std::string> lines = Lines(text);
  if (lines.empty()) lines.push_back("");
  const size_t li = rng.Below(lines.size());
  std::string& line = lines[li];
  const std::string at = fmt::format("line {}", li + 1);
  switch (rng.Below(12)) {
    case 0: {
      lines.erase(lines.begin() + static_cast<long>(li));
      return {Join(lines), "delete " + at};
    }
    case 1: {
      lines.insert(lines.begin() + static_cast<long>(li), line);
      return {Join(lines), "duplicate " + at};
    }
    case 2:
    case 3: {  // a value after "key:"
      const size_t colon = line.find(": ");
      if (colon == std::string::npos) break;
      const std::string& v = rng.Pick(WeirdValues());
      line = line.substr(0, colon + 2) + v;
      return {Join(lines), fmt::format("value of {} := '{}'", at, v.substr(0, 40))};
    }
    case 4:
    case 5: {  // a number anywhere in the line (flow mappings and lists too)
      auto tokens = NumberTokens(line);
      if (tokens.empty()) break;
      const auto [b, e] = tokens[rng.Below(tokens.size())];
      const std::string& v = rng.Pick(WeirdNumbers());
      line.replace(b, e - b, v);
      return {Join(lines), fmt::format("number in {} := {}", at, v)};
    }
    case 6: {  // junk bytes
      std::string s = Join(lines);
      const size_t pos = rng.Below(s.size() + 1);
      std::string junk;
      const size_t n = 1 + rng.Below(8);
      for (size_t k = 0; k < n; ++k) junk += static_cast<char>(rng.Below(256));
      s.insert(pos, junk);
      return {s, fmt::format("{} junk bytes at offset {}", n, pos)};
    }
    case 7: {  // truncation
      std::string s = Join(lines);
      const size_t pos = rng.Below(s.size());
      return {s.substr(0, pos), fmt::format("truncated at offset {}", pos)};
    }
    case 8: {  // a file-valued key names a special file
      for (size_t k = 0; k < lines.size(); ++k) {
        std::string& l = lines[(li + k) % lines.size()];
        for (const char* key : {"file: ", "ascii_file: ", "ros_map: ", "image: ", "config: "}) {
          const size_t p = l.find(key);
          if (p == std::string::npos) continue;
          const std::string path = rng.Pick(SpecialPaths(dir));
          l = l.substr(0, p + std::string(key).size()) + path;
          return {Join(lines),
                  fmt::format("{}at line {} := {}", key, (li + k) % lines.size() + 1, path)};
        }
      }
      break;
    }
    case 9: {  // indentation
      if (rng.Below(2) && line.rfind("  ", 0) == 0)
        line = line.substr(2);
      else
        line = "  " + line;
      return {Join(lines), "re-indent " + at};
    }
    case 10: {  // swap with the next line
      if (li + 1 >= lines.size()) break;
      std::swap(lines[li], lines[li + 1]);
      return {Join(lines), "swap " + at + " with the next"};
    }
    case 11: {  // a key given twice inside a flow mapping, or a new unknown key
      const size_t open = line.find('{');
      const size_t comma = line.find(',', open == std::string::npos ? 0 : open);
      if (open != std::string::npos && comma != std::string::npos) {
        const std::string pair = line.substr(open + 1, comma - open - 1);
        line.insert(comma + 1, " " + pair + ",");
        return {Join(lines), "duplicate the first pair of the flow mapping at " + at};
      }
      lines.insert(lines.begin() + static_cast<long>(li),
                   std::string(rng.Below(3) * 2, ' ') + "surprise: " + rng.Pick(WeirdValues()));
      return {Join(lines), "insert an unknown key before " + at};
    }
  }
  // The chosen operator did not apply to this line: delete it instead.
  lines.erase(lines.begin() + static_cast<long>(li));
  return {Join(lines), "delete " + at};
}

// One mutation of a binary or free-text file (PGM, OBJ, COLLADA, ASCII plan).
Mutation MutateBytes(const std::string& bytes, Rng& rng) {
  std::string s = bytes;
  switch (rng.Below(5)) {
    case 0: {
      const size_t pos = rng.Below(s.size());
      return {s.substr(0, pos), fmt::format("truncated at offset {}", pos)};
    }
    case 1: {
      const size_t pos = rng.Below(std::min<size_t>(s.size(), 200));
      const size_t n = 1 + rng.Below(16);
      std::string junk;
      for (size_t k = 0; k < n; ++k) junk += static_cast<char>(rng.Below(256));
      s.replace(pos, std::min(n, s.size() - pos), junk);
      return {s, fmt::format("{} junk bytes at offset {}", n, pos)};
    }
    default: {  // a number in the first 4 KiB (headers, vertices, units, indices)
      const std::string head = s.substr(0, 4096);
      auto tokens = NumberTokens(head);
      if (tokens.empty()) return {s.substr(0, s.size() / 2), "truncated to half"};
      const auto [b, e] = tokens[rng.Below(tokens.size())];
      const std::string& v = rng.Pick(WeirdNumbers());
      s.replace(b, e - b, v);
      return {s, fmt::format("number at offset {} := {}", b, v)};
    }
  }
}

// The small room of the mission mutants with every section a scene may have.
const char* kFullRoom = R"(name: room
geometry:
  plans:
    - ascii: |
        #######
        #A...S#
        #.....#
        #B....#
        #######
      cell_m: 0.5
      origin_m: [0, 0]
      wall_height_m: 3
      floor: true
      ceiling: true
      wall_material: wall
grid:
  cell_m: 0.5
  altitude_m: 1.5
uav:
  radius_m: 0.2
uavs:
  - {mark: A, heading_deg: 0}
  - {mark: B, heading_deg: 90}
targets:
  - {mark: S, power_dbm: 10, name: S}
materials:
  wall: {reflectivity: 0.3, wall_loss_db: 10}
scatterers:
  - {position_m: [1.2, 1.2, 1.5], rcs_m2: 1}
radio:
  carrier_hz: 2.4e9
  bandwidth_hz: 120e6
  uav_gain_dbi: 5
  target_gain_dbi: 0
  pathloss_exponent: 2
  reference_distance_m: 1
  shadowing_los_db: 1.7
  shadowing_nlos_db: 3
  nlos_loss_db: 30
  noise_dbm: -90
  decode_snr_db: 10
  success_distance_m: 2
  per_wall_attenuation: false
radar:
  carrier_hz: 140e9
  array_rows: 10
  array_cols: 10
  element_spacing_wavelengths: 0.5
  peak_gain_dbi: 26
  num_beams: 25
  beam_step_deg: 5
  tx_power_dbm: 5
  noise_dbm: -80
  bandwidth_hz: 1e9
  frame_s: 50e-9
  pulses: 4
  gamma: 0.5
  detection_margin_db: 10
  fan_step_deg: 0.25
flight:
  mass_kg: 1
  linear_drag_ns_per_m: 0.1
  max_accel_mps2: 4
  max_speed_mps: 1.5
  braking_accel_mps2: 2
  position_gain_per_s: 3
  velocity_gain_per_s: 12
  physics_rate_hz: 240
  arrival_tolerance_m: 0.05
  arrival_speed_mps: 0.05
  step_timeout_s: 5
  max_yaw_rate_dps: 360
  yaw_hold_distance_m: 0.1
  gravity_mps2: 9.81
  friction: 0.3
  restitution: 0
)";

// ---- the mutants --------------------------------------------------------------------------

struct Mutant {
  std::string name;
  std::string what;
  std::vector<std::string> args;  // after the executable
  std::string file;               // the mutated file
};

struct Outcome {
  drnsim::test::ProcessResult result;
  std::string problem;  // empty = fine
};

class MutationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = drnsim::test::TempDir();
    // Special files for file-valued keys.
    ::mkfifo((dir_ + "/fifo").c_str(), 0644);
    fs::create_symlink(dir_ + "/loop_b", dir_ + "/loop_a");
    fs::create_symlink(dir_ + "/loop_a", dir_ + "/loop_b");
    Write(dir_ + "/empty.file", "");
    std::string junk;
    Rng rng{RandomStream(kSeed, {1})};
    for (int i = 0; i < 4096; ++i) junk += static_cast<char>(rng.Below(256));
    Write(dir_ + "/junk.bin", junk);
    {  // larger than every cap, without the disk space (sparse)
      std::ofstream(dir_ + "/sparse_big").close();
      fs::resize_file(dir_ + "/sparse_big", uint64_t{1200} << 20);
    }
    Write(dir_ + "/room.yaml", R"(name: room
geometry:
  plans:
    - ascii: |
        #######
        #A...S#
        #.....#
        #B....#
        #######
uavs:
  - {mark: A}
  - {mark: B}
targets:
  - {mark: S}
)");
  }
  void TearDown() override {
    std::error_code ec;
    if (!HasFailure()) fs::remove_all(dir_, ec);
  }

  // The shipped files with paths made absolute (the mutants live in the temporary folder).
  std::string Shipped(const std::string& relative) const {
    return ReplaceAll(Slurp(drnsim::test::SourceDir() + "/" + relative), "../assets/",
                      drnsim::test::SourceDir() + "/assets/");
  }

  void AddScene(const std::string& name, const std::string& what, const std::string& text) {
    const std::string path = fmt::format("{}/m{:04d}.yaml", dir_, mutants_.size());
    Write(path, text);
    mutants_.push_back({name, what, {"scene", "info", path}, path});
  }

  std::vector<Mutant> Generate(double scale) {
    const fs::path scenes = fs::path(drnsim::test::SourceDir()) / "scenes";
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(scenes))
      if (e.path().extension() == ".yaml") names.push_back(e.path().stem().string());
    std::sort(names.begin(), names.end());
    auto count = [&](int n) { return std::max(1, static_cast<int>(n * scale)); };

    // Scene files.
    for (size_t s = 0; s < names.size(); ++s) {
      Rng rng{RandomStream(kSeed, {2, s})};
      const std::string base = Shipped("scenes/" + names[s] + ".yaml");
      for (int i = 0; i < count(24); ++i) {
        Mutation m = MutateYaml(base, rng, dir_);
        // Every third mutant mutates twice: errors that only a combination reaches.
        if (i % 3 == 2) {
          Mutation again = MutateYaml(m.text, rng, dir_);
          m = {again.text, m.what + "; " + again.what};
        }
        AddScene("scene " + names[s], m.what, m.text);
      }
    }
    // Files named by scenes: a ROS map's YAML and PGM, an ASCII plan, OBJ and COLLADA meshes.
    const std::string src = drnsim::test::SourceDir();
    const std::string map_dir = src + "/assets/willow_laser_map";
    const std::string map_yaml = ReplaceAll(Slurp(map_dir + "/willow-2010-02-18-0.10.yaml"),
                                            "image: ", "image: " + map_dir + "/");
    const std::string pgm = Slurp(map_dir + "/willow-2010-02-18-0.10.pgm");
    const std::string willow = Shipped("scenes/willow_laser_map.yaml");
    const std::string plan_scene = Shipped("scenes/paper-single-plan.yaml");
    const std::string mesh_scene = Shipped("scenes/paper-single.yaml");
    const std::string office_scene = Shipped("scenes/cpr_office.yaml");
    struct Derived {
      const char* kind;
      std::string base;
      std::string scene;
      std::string shipped_path;  // the path in the scene that the mutant replaces
      bool yaml;
      int n;
    } derived[] = {
        {"ROS map yaml", map_yaml, willow, map_dir + "/willow-2010-02-18-0.10.yaml", true, 14},
        {"ROS map pgm", pgm, willow, "", false, 14},
        {"ASCII plan", Slurp(src + "/assets/paper/paper-building.txt"), plan_scene,
         src + "/assets/paper/paper-building.txt", false, 14},
        {"OBJ mesh", Slurp(src + "/assets/paper/paper-building.obj"), mesh_scene,
         src + "/assets/paper/paper-building.obj", false, 16},
        {"COLLADA mesh", Slurp(src + "/assets/cpr_office/office.dae"), office_scene,
         src + "/assets/cpr_office/office.dae", false, 8},
    };
    for (size_t d = 0; d < std::size(derived); ++d) {
      Rng rng{RandomStream(kSeed, {3, d})};
      for (int i = 0; i < count(derived[d].n); ++i) {
        Mutation m = derived[d].yaml ? MutateYaml(derived[d].base, rng, dir_)
                                     : MutateBytes(derived[d].base, rng);
        const std::string file =
            fmt::format("{}/d{:04d}_{}", dir_, mutants_.size(),
                        fs::path(derived[d].shipped_path.empty() ? std::string("map.pgm")
                                                                 : derived[d].shipped_path)
                            .filename()
                            .string());
        Write(file, m.text);
        std::string scene = derived[d].scene;
        if (derived[d].shipped_path.empty()) {  // the PGM: a map YAML that names it
          const std::string yaml = file + ".yaml";
          Write(yaml, ReplaceAll(map_yaml, map_dir + "/willow-2010-02-18-0.10.pgm", file));
          scene = ReplaceAll(scene, map_dir + "/willow-2010-02-18-0.10.yaml", yaml);
        } else {
          scene = ReplaceAll(scene, derived[d].shipped_path, file);
        }
        AddScene(derived[d].kind, m.what + " (in " + file + ")", scene);
      }
    }
    // Missions on mutated scenes: the room with every section spelt out, so that the radio,
    // radar, grid and flight values a mutant breaks reach a short run (half in flight mode).
    {
      Rng rng{RandomStream(kSeed, {5})};
      for (int i = 0; i < count(60); ++i) {
        Mutation m = MutateYaml(kFullRoom, rng, dir_);
        const std::string path = fmt::format("{}/r{:04d}.yaml", dir_, mutants_.size());
        Write(path, m.text);
        mutants_.push_back(
            {"mission on the room",
             m.what,
             {"run", path, "--set", "episodes=1", "--set", "steps=3", "--set", "mc_runs=1", "--set",
              i % 2 ? "mode=flight" : "mode=grid", "--threads", "1", "--quiet", "--out",
              fmt::format("{}/out{:04d}", dir_, mutants_.size())},
             path});
      }
    }
    // Mission configs, each run once on the small room.
    const std::string config = R"(mc_runs: 1
episodes: 1
steps: 3
uavs: 2
seed: 1
mode: grid
flight:
  trajectory_every: 1
cooperation: cc
best_abs: signed
share: table
share_every: 1
comm_range_m: unlimited
comm_los_only: false
alpha: 0.99
gamma: 0.9
eta: 1
xi1: 0.3
xi2: 0.3
arrival: continue
detection_reward: db
is_episodes: first_two_and_last
assignment: mab
assign_every: 20
assign_until: 0
mab:
  play: per_instant
  persist: true
  tau: 20
  exploration: 2
radar:
  range_m: 7.5
  noise: on
mapping:
  no_return: free_range
  reward_norm: per_cell
  free_range_m: radar
  hit_offset_cells: 0.5
  p_free: 0.3
  p_occupied: 0.7
  p_min: 0.03
  p_max: 0.97
)";
    Rng rng{RandomStream(kSeed, {4})};
    for (int i = 0; i < count(150); ++i) {
      Mutation m = MutateYaml(config, rng, dir_);
      const std::string path = fmt::format("{}/c{:04d}.yaml", dir_, mutants_.size());
      Write(path, m.text);
      // The run's size stays small whatever the mutant says: the overrides win.
      mutants_.push_back({"config",
                          m.what,
                          {"run", dir_ + "/room.yaml", "--config", path, "--set", "episodes=1",
                           "--set", "steps=3", "--set", "mc_runs=1", "--threads", "1", "--quiet",
                           "--out", fmt::format("{}/out{:04d}", dir_, mutants_.size())},
                          path});
    }
    return mutants_;
  }

  static Outcome Check(const Mutant& m) {
    drnsim::test::ProcessLimits lim;
    lim.timeout_s = kTimeCap_s;
    lim.address_space = kAddressSpaceCap;
    std::vector<std::string> argv{DRNSIM_EXE};
    argv.insert(argv.end(), m.args.begin(), m.args.end());
    Outcome o{drnsim::test::RunProcess(argv, lim), ""};
    const auto& r = o.result;
    // The geometry's warnings (an SDF include skipped, a side view: docs/scene-format.md) may
    // come first, one line each; then the one error line.
    std::string_view err(r.out);
    while (err.starts_with("drnsim: warning: ") && err.find('\n') != std::string_view::npos)
      err.remove_prefix(err.find('\n') + 1);
    const size_t lines = std::count(err.begin(), err.end(), '\n');
    if (r.timed_out)
      o.problem = fmt::format("killed at the time cap of {} s", kTimeCap_s);
    else if (r.signal)
      o.problem = fmt::format("killed by signal {} ({})", r.signal, strsignal(r.signal));
    else if (r.exit_code != 0 && r.exit_code != 2)
      o.problem = fmt::format("exit code {}", r.exit_code);
    else if (r.out.find("internal error") != std::string::npos)
      o.problem = "an internal error";
    else if (r.exit_code == 2 && (!err.starts_with("drnsim: error: ") || lines != 1))
      o.problem = "exit code 2 without a one-line 'drnsim: error: ' message";
    return o;
  }

  std::string dir_;
  std::vector<Mutant> mutants_;
};

TEST_F(MutationTest, EveryMutantExitsWithZeroOrTwo) {
  double scale = kSanitizer ? 0.5 : 1.0;
  if (const char* env = std::getenv("DRNSIM_MUTANTS")) scale *= std::atof(env);
  const std::vector<Mutant> mutants = Generate(scale);
  std::vector<Outcome> outcomes(mutants.size());
  std::atomic<size_t> next{0};
  std::vector<std::thread> workers;
  for (int w = 0; w < kWorkers; ++w)
    workers.emplace_back([&] {
      for (size_t i = next++; i < mutants.size(); i = next++) outcomes[i] = Check(mutants[i]);
    });
  for (auto& t : workers) t.join();

  // DRNSIM_MUTATION_LOG=FILE: every mutant's outcome, to review the messages.
  if (const char* log = std::getenv("DRNSIM_MUTATION_LOG")) {
    std::ofstream out(log);
    for (size_t i = 0; i < mutants.size(); ++i)
      out << i << " [" << mutants[i].name << ": " << mutants[i].what << "] exit "
          << outcomes[i].result.exit_code << " " << outcomes[i].result.wall_s
          << " s: " << outcomes[i].result.out.substr(0, 400) << "\n";
  }
  int refused = 0, accepted = 0, failed = 0;
  double slowest = 0;
  std::string slowest_name;
  for (size_t i = 0; i < mutants.size(); ++i) {
    const auto& o = outcomes[i];
    if (o.result.wall_s > slowest) {
      slowest = o.result.wall_s;
      slowest_name = mutants[i].name + ": " + mutants[i].what;
    }
    if (o.problem.empty()) {
      (o.result.exit_code == 0 ? accepted : refused)++;
      continue;
    }
    ++failed;
    std::string cmd = DRNSIM_EXE;
    for (const auto& a : mutants[i].args) cmd += " '" + a + "'";
    std::string text = Slurp(mutants[i].file);
    if (text.size() > 3000)
      text = text.substr(0, 3000) + "\n[... " + std::to_string(text.size()) + " bytes]";
    ADD_FAILURE() << "mutant " << i << " (" << mutants[i].name << ": " << mutants[i].what
                  << "): " << o.problem << " after " << o.result.wall_s << " s\n  command: " << cmd
                  << "\n  output: " << o.result.out.substr(0, 2000) << "\n  mutant "
                  << mutants[i].file << ":\n"
                  << text;
  }
  std::printf(
      "%zu mutants: %d refused (exit 2), %d accepted (exit 0), %d failed; slowest %.2f s "
      "(%s)\n",
      mutants.size(), refused, accepted, failed, slowest, slowest_name.c_str());
  // The mutants must mostly be refused, or the test exercises nothing.
  EXPECT_GT(refused, static_cast<int>(mutants.size()) / 2);
}

}  // namespace
