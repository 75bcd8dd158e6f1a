// "Strict input means strict", end to end through the drnsim executable: bad input ends with
// exit code 2 and a message naming the file, line, key, value and expectation, never with a
// crash, a hang, "internal error" or std::bad_alloc; a refusal by the operating system ends
// with exit code 3 and the OS's reason (README.md, "Exit codes").
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/mount.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "run_process.h"
#include "test_support.h"

namespace {

using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

// Each command under a time cap and, except under the address sanitizer (whose shadow memory
// needs terabytes of address space), a 4 GiB address-space cap: what read /dev/zero without end
// must fail alone, not take the machine's memory.
drnsim::test::ProcessResult Drnsim(std::vector<std::string> args,
                                   drnsim::test::ProcessLimits limits = {}) {
  args.insert(args.begin(), DRNSIM_EXE);
  limits.timeout_s = 30;
#if !defined(__SANITIZE_ADDRESS__)
  limits.address_space = uint64_t{4} << 30;
#endif
  return drnsim::test::RunProcess(args, limits);
}

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

const char* kRoom = R"(name: room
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
)";

// What a COLLADA file with a given <unit meter> says; one triangle.
std::string Collada(const std::string& meter) {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="u" meter=")" +
         meter + R"("/><up_axis>Z_UP</up_axis></asset>
  <library_geometries><geometry id="g" name="g"><mesh>
    <source id="p"><float_array id="pa" count="9">0 0 0 4 0 0 0 4 0</float_array>
      <technique_common><accessor source="#pa" count="3" stride="3">
        <param name="X" type="float"/><param name="Y" type="float"/><param name="Z" type="float"/>
      </accessor></technique_common></source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)";
}

// Each case of the task, reproduced on 2821c5d: exit 2 with the named file, line and key,
// within the time limit (the /dev/zero cases read without end before).
TEST(StrictInput, BadInputExitsWithCode2AndNamesTheKey) {
  const std::string dir = drnsim::test::TempDir();
  WriteText(dir + "/room.yaml", kRoom);
  WriteText(dir + "/dup.yaml", std::string(kRoom) + "radar:\n  frame_s: 5e-8\n  frame_s: 2.5e-8\n");
  WriteText(dir + "/zero_plan.yaml", "geometry:\n  plans:\n    - ascii_file: /dev/zero\n");
  WriteText(dir + "/map.yaml", "image: /dev/urandom\nresolution: 0.1\norigin: [0, 0, 0]\n");
  WriteText(dir + "/zero_image.yaml", "geometry:\n  plans:\n    - ros_map: map.yaml\n");
  WriteText(dir + "/huge.pgm", "P5\n100000 100000\n255\n\x01\x02");
  WriteText(dir + "/huge_map.yaml", "image: huge.pgm\nresolution: 0.1\norigin: [0, 0, 0]\n");
  WriteText(dir + "/huge_image.yaml", "geometry:\n  plans:\n    - ros_map: huge_map.yaml\n");
  WriteText(dir + "/flipped.dae", Collada("-1"));
  WriteText(dir + "/flipped.yaml", "geometry:\n  meshes:\n    - file: flipped.dae\n");
  WriteText(dir + "/inf.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n");
  WriteText(dir + "/inf.yaml", "geometry:\n  meshes:\n    - file: inf.obj\n");
  WriteText(dir + "/flight.yaml", std::string(kRoom) + "flight:\n  mass_kg: -1\n");
  WriteText(dir + "/misspelt.yaml", "geometry:\n  mehses:\n    - file: a.obj\n");
  // The room's plan keeps its 0.5 m cells; only the grid's get finer.
  std::string room_half_metre = kRoom;
  room_half_metre.insert(room_half_metre.find("uavs:"), "      cell_m: 0.5\n");
  WriteText(dir + "/fine_cells.yaml", room_half_metre + "grid: {cell_m: 0.001}\n");
  WriteText(dir + "/finer_cells.yaml", room_half_metre + "grid: {cell_m: 0.0005}\n");
  struct Case {
    std::string name;
    std::vector<std::string> args;
    std::string expect;
  } cases[] = {
      {"duplicate key",
       {"scene", "info", dir + "/dup.yaml"},
       "dup.yaml:17: key 'radar.frame_s': got a duplicate of the key at line 16, expected each "
       "key once"},
      {"ascii_file /dev/zero",
       {"scene", "info", dir + "/zero_plan.yaml"},
       "zero_plan.yaml:3: key 'geometry.plans[0].ascii_file': got '/dev/zero' (a character "
       "device), expected a readable regular file of at most 64 MiB"},
      {"ROS map image /dev/urandom",
       {"scene", "info", dir + "/zero_image.yaml"},
       "map.yaml:1: key 'image': got '/dev/urandom' (a character device)"},
      {"PGM header of 100000 x 100000",
       {"scene", "info", dir + "/huge_image.yaml"},
       "huge.pgm: got a 100000x100000 image (10000000000 pixels)"},
      {"COLLADA unit -1",
       {"scene", "info", dir + "/flipped.yaml"},
       "flipped.yaml:3: key 'geometry.meshes[0].file': got '" + dir +
           "/flipped.dae' whose root transform (the file's unit, e.g. COLLADA's <unit meter>) "
           "has determinant -1"},
      {"non-finite vertex",
       {"scene", "info", dir + "/inf.yaml"},
       "inf.yaml:3: key 'geometry.meshes[0].file': got '" + dir + "/inf.obj' whose vertex 1"},
      {"flight error with its line",
       {"scene", "info", dir + "/flight.yaml"},
       "flight.yaml:16: key 'flight.mass_kg': got -1, expected a finite value > 0 kg"},
      {"misspelt geometry key",
       {"scene", "info", dir + "/misspelt.yaml"},
       "misspelt.yaml:2: key 'geometry.mehses': got an unknown key, expected one of: "
       "geometry_source, materials_by_name, meshes, model_paths, plans, sdf_mesh_up_axis, "
       "sdf_world"},
      {"--set names the override",
       {"run", dir + "/room.yaml", "--set", "radar.range_m=abc", "--out", dir + "/o1"},
       "--set radar.range_m=abc: key 'radar.range_m': got 'abc', expected a finite number"},
      {"radar range that would not fit in memory",
       {"run", dir + "/room.yaml", "--set", "radar.range_m=1e6", "--out", dir + "/o2"},
       "--set radar.range_m=1e6: key 'radar.range_m': got 1000000, expected a positive range "
       "in metres, at most 100"},
      {"sweep --set names the override",
       {"sweep", dir + "/sweep.yaml", "--set", "alpha=7", "--out", dir + "/o3"},
       "--set alpha=7: key 'alpha': got 7, expected a learning rate in (0, 1]"},
      {"cells too small for the radar's footprints and scan cache",
       {"run", dir + "/fine_cells.yaml", "--set", "episodes=1", "--set", "steps=2", "--mc", "1",
        "--out", dir + "/o5"},
       "fine_cells.yaml:16: key 'grid.cell_m': got 0.001 m, 7500 cells along the config's "
       "radar.range_m = 7.5 m, expected cells of at least radar.range_m / 1000 = 0.0075 m"},
      {"a grid of 35 million cells",
       {"scene", "info", dir + "/finer_cells.yaml"},
       "finer_cells.yaml:16: key 'grid.cell_m': got 0.0005 m, which makes a grid of 7000 x 5000 "
       "cells, expected a cell size giving at most 16777216 cells"},
      {"config file /dev/zero",
       {"run", dir + "/room.yaml", "--config", "/dev/zero", "--out", dir + "/o4"},
       "/dev/zero: got a character device, expected a readable regular file of at most 16 MiB"},
  };
  WriteText(dir + "/sweep.yaml", "scene: room.yaml\nmc_runs: 1\ngrid:\n  xi: [0, 1]\n");
  for (const auto& c : cases) {
    auto r = Drnsim(c.args);
    EXPECT_FALSE(r.timed_out) << c.name << ": killed after " << r.wall_s << " s";
    EXPECT_EQ(r.signal, 0) << c.name;
    EXPECT_EQ(r.exit_code, 2) << c.name << ": " << r.out;
    EXPECT_THAT(r.out, HasSubstr(c.expect)) << c.name;
    EXPECT_THAT(r.out, Not(HasSubstr("internal error"))) << c.name;
  }
}

drnsim::test::ProcessLimits StdoutTo(const std::string& path) {
  drnsim::test::ProcessLimits l;
  l.stdout_path = path;
  return l;
}
drnsim::test::ProcessLimits FileSizeLimit(uint64_t bytes) {
  drnsim::test::ProcessLimits l;
  l.file_size = bytes;
  return l;
}

// The OS's refusals: exit code 3, the path and the OS's own words; never "internal error".
TEST(StrictInput, EnvironmentFailuresExitWithCode3AndTheReason) {
  const std::string dir = drnsim::test::TempDir();
  WriteText(dir + "/room.yaml", kRoom);
  WriteText(dir + "/file", "x");
  fs::create_symlink(dir + "/loop_b", dir + "/loop_a");
  fs::create_symlink(dir + "/loop_a", dir + "/loop_b");
  const std::string long_name = dir + "/" + std::string(300, 'n');
  struct Case {
    std::string name;
    std::vector<std::string> args;
    drnsim::test::ProcessLimits limits;
    std::string expect;
  } cases[] = {
      {"a path component that is a file",
       {"scene", "grid", "paper-single", "--out", dir + "/file/sub/gt"},
       {},
       "drnsim: error: " + dir + "/file/sub: Not a directory"},
      {"a name too long",
       {"scene", "mesh", "paper-single", "--out", long_name},
       {},
       "drnsim: error: " + long_name + ": File name too long"},
      {"a symlink loop",
       {"scene", "grid", "paper-single", "--out", dir + "/loop_a/gt"},
       {},
       "Too many levels of symbolic links"},
      {"a run into a path that is a file",
       {"run", dir + "/room.yaml", "--set", "episodes=1", "--set", "steps=2", "--mc", "1", "--out",
        dir + "/file/run"},
       {},
       "Not a directory"},
      {"stdout on a full device",
       {"scene", "info", "paper-single"},
       StdoutTo("/dev/full"),
       "drnsim: error: stdout: No space left on device"},
      {"a file size limit (EFBIG, as a quota)",
       {"scene", "mesh", "paper-single", "--out", dir + "/big.obj"},
       FileSizeLimit(1000),
       "drnsim: error: " + dir + "/big.obj: File too large"},
  };
  for (auto& c : cases) {
    auto r = Drnsim(c.args, c.limits);
    EXPECT_EQ(r.signal, 0) << c.name;
    EXPECT_EQ(r.exit_code, 3) << c.name << ": " << r.out;
    EXPECT_THAT(r.out, HasSubstr(c.expect)) << c.name;
    EXPECT_THAT(r.out, Not(HasSubstr("internal error"))) << c.name;
  }
  // A full disk proper, where a small tmpfs can be mounted (root, outside CI containers).
  const std::string mnt = dir + "/tmpfs";
  fs::create_directories(mnt);
  if (::mount("tmpfs", mnt.c_str(), "tmpfs", 0, "size=16k") == 0) {
    auto r = Drnsim({"scene", "mesh", "cpr_office", "--out", mnt + "/office.obj"});
    ::umount(mnt.c_str());
    EXPECT_EQ(r.exit_code, 3) << r.out;
    EXPECT_THAT(r.out, HasSubstr(mnt + "/office.obj: No space left on device"));
  }
}

// A file name that is not UTF-8 is printed in JSON with replacement characters, not as a
// crash of the JSON writer (nlohmann's type_error 316).
TEST(StrictInput, NonUtf8NamesInJsonAreReplaced) {
  const std::string dir = drnsim::test::TempDir();
  const std::string path = dir + "/caf\xff\xfe.yaml";
  WriteText(path, kRoom);
  auto r = Drnsim({"scene", "info", path, "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["file"].get<std::string>(), dir + "/caf\xEF\xBF\xBD\xEF\xBF\xBD.yaml");
  // A YAML value that is not UTF-8 is bad input.
  std::string room = kRoom;
  room.replace(0, room.find('\n'), "name: caf\xff");
  WriteText(dir + "/name.yaml", room);
  r = Drnsim({"scene", "info", dir + "/name.yaml", "--json"});
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_THAT(r.out, HasSubstr("name.yaml:1: key 'name': got a value that is not valid UTF-8"));
}

}  // namespace
