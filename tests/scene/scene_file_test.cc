// Scene-file parsing: defaults, and every bad-input message names the file, the line, the
// key, the value and what was expected.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <vector>

#include "drnsim/core/error.h"
#include "drnsim/core/io.h"
#include "drnsim/scene/scene_file.h"
#include "test_plans.h"
#include "test_support.h"

namespace drnsim::scene {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;

using test::kPlan;

std::string ParseError(const std::string& yaml) {
  try {
    SceneSpec s = ParseSceneString(yaml, "bad.yaml", test::SourceDir());
    BuildGeometry(s);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(SceneFile, DefaultsFollowTheSpec) {
  SceneSpec s = ParseSceneString(kPlan, "ok.yaml", ".");
  EXPECT_DOUBLE_EQ(s.grid.cell_m, 0.5);
  EXPECT_DOUBLE_EQ(s.grid.altitude_m, 1.5);
  EXPECT_DOUBLE_EQ(s.uav_radius_m, 0.2);
  EXPECT_DOUBLE_EQ(s.radio.carrier_hz, 2.4e9);
  EXPECT_DOUBLE_EQ(s.radio.nlos_loss_db, 30.0);
  EXPECT_DOUBLE_EQ(s.radar.carrier_hz, 140e9);
  EXPECT_EQ(s.radar.num_beams, 25);
  EXPECT_EQ(s.radar.pulses, 4);
  EXPECT_DOUBLE_EQ(s.radar.frame_s, 50e-9);
  EXPECT_DOUBLE_EQ(s.Material("anything").reflectivity, 0.3);
  ASSERT_EQ(s.plans.size(), 1u);
  EXPECT_DOUBLE_EQ(s.plans[0].wall_height_m, 3.0);
}

TEST(SceneFile, MarksResolveToCellCentres) {
  SceneSpec s = ParseSceneString(
      std::string(kPlan) + "uavs:\n  - {mark: A}\ntargets:\n  - {mark: S}\n", "ok.yaml", ".");
  ASSERT_EQ(s.uavs.size(), 1u);
  // Plan of 3 rows: 'A' is at column 1 of the middle row (y = 1) → centre (0.75, 0.75).
  EXPECT_DOUBLE_EQ(s.uavs[0].at.position_m->x(), 0.75);
  EXPECT_DOUBLE_EQ(s.uavs[0].at.position_m->y(), 0.75);
  EXPECT_DOUBLE_EQ(s.targets[0].at.position_m->x(), 1.75);
  EXPECT_EQ(s.targets[0].name, "target0");
}

TEST(SceneFile, UnknownTopLevelKey) {
  std::string msg = ParseError(std::string(kPlan) + "gird:\n  cell_m: 0.5\n");
  EXPECT_THAT(msg, HasSubstr("bad.yaml:7:"));
  EXPECT_THAT(msg, HasSubstr("key 'gird'"));
  EXPECT_THAT(msg, HasSubstr("unknown key"));
  EXPECT_THAT(msg, HasSubstr("grid"));  // the expected keys are listed
}

TEST(SceneFile, UnknownNestedKey) {
  std::string msg = ParseError(std::string(kPlan) + "radar:\n  pulsess: 4\n");
  EXPECT_THAT(msg, HasSubstr("bad.yaml:8:"));
  EXPECT_THAT(msg, HasSubstr("key 'radar.pulsess'"));
  EXPECT_THAT(msg, HasSubstr("pulses"));
}

TEST(SceneFile, FlightSectionSetsTheBodiesAndIsChecked) {
  SceneSpec d = ParseSceneString(kPlan, "ok.yaml", ".");
  EXPECT_DOUBLE_EQ(d.flight.mass_kg, 1.0);
  EXPECT_DOUBLE_EQ(d.flight.physics_rate_hz, 240.0);
  SceneSpec s = ParseSceneString(std::string(kPlan) +
                                     "uav: {radius_m: 0.15}\nflight: {mass_kg: 2.5, "
                                     "max_speed_mps: 1.0, physics_rate_hz: 300}\n",
                                 "ok.yaml", ".");
  EXPECT_DOUBLE_EQ(s.flight.mass_kg, 2.5);
  EXPECT_DOUBLE_EQ(s.flight.max_speed_mps, 1.0);
  EXPECT_DOUBLE_EQ(s.flight.physics_rate_hz, 300.0);
  EXPECT_DOUBLE_EQ(s.flight.radius_m, 0.15);  // the UAV's radius, one source
  std::string msg = ParseError(std::string(kPlan) + "flight: {mass_kg: -1}\n");
  EXPECT_THAT(msg, HasSubstr("bad.yaml"));
  EXPECT_THAT(msg, HasSubstr("flight.mass_kg"));
  EXPECT_THAT(msg, HasSubstr("> 0"));
  msg = ParseError(std::string(kPlan) + "flight: {radius_m: 0.3}\n");
  EXPECT_THAT(msg, HasSubstr("flight.radius_m"));
  EXPECT_THAT(msg, HasSubstr("unknown key"));
  // A rate too low for the speed: Bullet's contact look-ahead would be outrun.
  msg = ParseError(std::string(kPlan) + "flight: {max_speed_mps: 3, physics_rate_hz: 240}\n");
  EXPECT_THAT(msg, HasSubstr("flight.physics_rate_hz"));
}

// Validate's errors name the key only: the scene file gives them the file and the line.
TEST(SceneFile, FlightErrorsHaveTheLine) {
  EXPECT_EQ(ParseError(std::string(kPlan) + "name: x\nflight:\n  friction: 0.5\n  mass_kg: -1\n"),
            "bad.yaml:10: key 'flight.mass_kg': got -1, expected a finite value > 0 kg");
  // A bound between two keys: the line of the key at fault, the section's if it is absent.
  EXPECT_THAT(ParseError(std::string(kPlan) + "flight:\n  max_speed_mps: 3\n"),
              HasSubstr("bad.yaml:7: key 'flight.physics_rate_hz': got 240"));
}

// yaml-cpp keeps both pairs of a duplicate key (a lookup would take the first, silently).
TEST(SceneFile, DuplicateKeysAreRefused) {
  EXPECT_EQ(ParseError(std::string(kPlan) + "radar:\n  frame_s: 5e-8\n  frame_s: 2.5e-8\n"),
            "bad.yaml:9: key 'radar.frame_s': got a duplicate of the key at line 8, expected each "
            "key once");
  EXPECT_EQ(ParseError(std::string(kPlan) + "uavs:\n  - {mark: A, heading_deg: 0, mark: S}\n"),
            "bad.yaml:8: key 'uavs[0].mark': got a duplicate of the key at line 8, expected each "
            "key once");
}

// A misspelt key is reported as unknown, not as the absence of the key it was meant to be.
TEST(SceneFile, UnknownKeysComeBeforeSemanticChecks) {
  EXPECT_EQ(ParseError("geometry:\n  mehses:\n    - file: a.obj\n"),
            "bad.yaml:2: key 'geometry.mehses': got an unknown key, expected one of: "
            "geometry_source, materials_by_name, meshes, model_paths, plans, "
            "sdf_mesh_up_axis, sdf_world");
  EXPECT_THAT(ParseError("geometry:\n  plans:\n    - {asci: x}\n"),
              HasSubstr("key 'geometry.plans[0].asci': got an unknown key"));
  EXPECT_THAT(ParseError("geometry:\n  meshes:\n    - {fiel: a.obj}\n"),
              HasSubstr("key 'geometry.meshes[0].fiel': got an unknown key"));
  EXPECT_THAT(ParseError(std::string(kPlan) + "uavs:\n  - {cel: [1, 1]}\n"),
              HasSubstr("key 'uavs[0].cel': got an unknown key"));
  EXPECT_THAT(ParseError("geomtry:\n  plans: []\n"),
              HasSubstr("key 'geomtry': got an unknown key"));
}

// Files named by a scene must be regular files under a cap: a device would be read forever.
TEST(SceneFile, SpecialFilesAreRefused) {
  EXPECT_EQ(ParseError("geometry:\n  plans:\n    - ascii_file: /dev/zero\n"),
            "bad.yaml:3: key 'geometry.plans[0].ascii_file': got '/dev/zero' (a character device), "
            "expected a readable regular file of at most 64 MiB");
  EXPECT_THAT(ParseError("geometry:\n  plans:\n    - ros_map: /dev/urandom\n"),
              HasSubstr("bad.yaml:3: key 'geometry.plans[0].ros_map': got '/dev/urandom' (a "
                        "character device)"));
  EXPECT_THAT(ParseError("geometry:\n  meshes:\n    - file: /dev/zero\n"),
              HasSubstr("bad.yaml:3: key 'geometry.meshes[0].file'"));
  // A ROS map whose image is a device: the map's file, the image key, the device.
  std::string dir = test::TempDir();
  WriteFileAtomic(dir + "/m.yaml", "image: /dev/zero\nresolution: 0.1\norigin: [0, 0, 0]\n");
  EXPECT_EQ(ParseError("geometry:\n  plans:\n    - ros_map: " + dir + "/m.yaml\n"),
            dir +
                "/m.yaml:1: key 'image': got '/dev/zero' (a character device), expected a "
                "readable regular file of at most 256 MiB");
}

// Values that would size an allocation or overflow a conversion are bounded.
TEST(SceneFile, SizesAndCoordinatesAreBounded) {
  EXPECT_THAT(
      ParseError(std::string(kPlan) + "radar: {bandwidth_hz: 1e14}\n"),
      HasSubstr(
          "key 'radar.bandwidth_hz': got 5e-08 s with bandwidth_hz 100000000000000 Hz (5000000 "
          "range bins)"));
  EXPECT_THAT(ParseError(std::string(kPlan) + "radar: {num_beams: 100000}\n"),
              HasSubstr("key 'radar.num_beams': got 100000, expected an integer in [1, 256]"));
  EXPECT_THAT(ParseError(std::string(kPlan) + "radar: {fan_step_deg: 1e-300}\n"),
              HasSubstr("key 'radar.fan_step_deg'"));
  EXPECT_THAT(ParseError(std::string(kPlan) + "uavs:\n  - {cell: [1e300, 1]}\n"),
              HasSubstr("key 'uavs[0].cell': got 1e+300"));
  EXPECT_THAT(
      ParseError(std::string(kPlan) + "grid: {bounds_min_m: [-1e300, 0], bounds_max_m: [1, 1]}\n"),
      HasSubstr("key 'grid.bounds_min_m': got -1e+300"));
  EXPECT_THAT(ParseError("geometry:\n  plans:\n    - {ascii: '#', cell_m: 1e300}\n"),
              HasSubstr("key 'geometry.plans[0].cell_m'"));
  EXPECT_THAT(ParseError("geometry:\n  plans:\n    - {ascii: '##########', cell_m: 2e5}\n"),
              HasSubstr("bad.yaml:3: key 'geometry.plans[0].ascii': got a plan of 10 x 1 cells"));
  EXPECT_EQ(ParseError("geometry:\n  plans:\n    - {ascii: '##########', cell_m: 1e5}\n"),
            "no error");
  std::string many = std::string(kPlan) + "targets:\n";
  for (int i = 0; i < 65; ++i) many += "  - {mark: S}\n";
  EXPECT_THAT(ParseError(many), HasSubstr("bad.yaml:7: key 'targets': got a list of 65 entries, "
                                          "expected at most 64"));
}

TEST(SceneFile, WrongType) {
  std::string msg = ParseError(std::string(kPlan) + "grid:\n  cell_m: half\n");
  EXPECT_THAT(msg, HasSubstr("bad.yaml:8:"));
  EXPECT_THAT(msg, HasSubstr("key 'grid.cell_m'"));
  EXPECT_THAT(msg, HasSubstr("got 'half'"));
  EXPECT_THAT(msg, HasSubstr("expected a finite number"));
}

TEST(SceneFile, NonPositiveCellSize) {
  for (const char* v : {"0", "-0.5"}) {
    std::string msg = ParseError(std::string(kPlan) + "grid:\n  cell_m: " + v + "\n");
    EXPECT_THAT(msg, HasSubstr("key 'grid.cell_m'")) << v;
    EXPECT_THAT(msg, HasSubstr(std::string("got ") + (v[0] == '0' ? "0" : "-0.5"))) << msg;
    EXPECT_THAT(msg, HasSubstr("expected a positive cell size in metres"));
  }
}

TEST(SceneFile, MissingMesh) {
  std::string msg = ParseError("geometry:\n  meshes:\n    - file: no/such/mesh.dae\n");
  EXPECT_THAT(msg, HasSubstr("bad.yaml:3:"));
  EXPECT_THAT(msg, HasSubstr("key 'geometry.meshes[0].file'"));
  EXPECT_THAT(msg, HasSubstr("no/such/mesh.dae' (no such file)"));
  EXPECT_THAT(msg, HasSubstr("expected a readable regular file of at most 256 MiB"));
}

TEST(SceneFile, UnreadableMesh) {
  std::string dir = test::TempDir();
  WriteFileAtomic(dir + "/garbage.dae", "this is not COLLADA");
  std::string msg = ParseError("geometry:\n  meshes:\n    - file: " + dir + "/garbage.dae\n");
  EXPECT_THAT(msg, HasSubstr("key 'geometry.meshes[0].file'"));
  EXPECT_THAT(msg, HasSubstr("assimp cannot read"));
}

TEST(SceneFile, EmptyGeometry) {
  std::string msg = ParseError("grid:\n  cell_m: 0.5\n");
  EXPECT_THAT(msg, HasSubstr("key 'geometry'"));
  EXPECT_THAT(msg, HasSubstr("no meshes and no plans"));
  std::string dir = test::TempDir();
  WriteFileAtomic(dir + "/empty.obj", "# nothing\nv 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n");
  msg = ParseError("geometry:\n  meshes:\n    - file: " + dir + "/empty.obj\n");
  EXPECT_THAT(msg, HasSubstr("key 'geometry.meshes[0].file'"));
  EXPECT_THAT(msg, ::testing::AnyOf(HasSubstr("no non-degenerate triangles"),
                                    HasSubstr("assimp cannot read")));
}

TEST(SceneFile, BadUpAxisAndBounds) {
  std::string msg = ParseError("geometry:\n  meshes:\n    - {file: x.obj, up_axis: w}\n");
  EXPECT_THAT(msg, HasSubstr("key 'geometry.meshes[0].up_axis'"));
  EXPECT_THAT(msg, HasSubstr("got 'w'"));
  EXPECT_THAT(msg, HasSubstr("one of: auto, y, z"));
  msg = ParseError(std::string(kPlan) + "grid:\n  bounds_min_m: [0, 0]\n  bounds_max_m: [5, -1]\n");
  EXPECT_THAT(msg, HasSubstr("key 'grid.bounds_max_m'"));
  msg =
      ParseError(std::string(kPlan) + "grid:\n  bounds_min_m: [0, 0, 0]\n  bounds_max_m: [5, 1]\n");
  EXPECT_THAT(msg, HasSubstr("key 'grid.bounds_min_m'"));
  EXPECT_THAT(msg, HasSubstr("a list of 3 items, expected a list of 2 numbers"));
}

TEST(SceneFile, PlacementNeedsExactlyOneForm) {
  std::string msg = ParseError(std::string(kPlan) + "uavs:\n  - {cell: [1, 1], mark: A}\n");
  EXPECT_THAT(msg, HasSubstr("key 'uavs[0]'"));
  EXPECT_THAT(msg, HasSubstr("exactly one of"));
  msg = ParseError(std::string(kPlan) + "uavs:\n  - {cell: [1.5, 1]}\n");
  EXPECT_THAT(msg, HasSubstr("key 'uavs[0].cell'"));
  EXPECT_THAT(msg, HasSubstr("integer cell coordinates"));
  msg = ParseError(std::string(kPlan) + "targets:\n  - {mark: Q}\n");
  EXPECT_THAT(msg, HasSubstr("key 'targets[0].mark'"));
  EXPECT_THAT(msg, HasSubstr("got 'Q'"));
}

TEST(SceneFile, InvalidYamlAndMissingFile) {
  std::string msg = ParseError("grid: [unclosed\n");
  EXPECT_THAT(msg, HasSubstr("bad.yaml"));
  EXPECT_THAT(msg, HasSubstr("invalid YAML"));
  try {
    ParseSceneFile("/no/such/scene.yaml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/no/such/scene.yaml"));
  }
}

TEST(SceneFile, MaterialsAndScatterers) {
  SceneSpec s = ParseSceneString(std::string(kPlan) +
                                     "materials:\n  glass: {reflectivity: 0.1}\n"
                                     "scatterers:\n  - {position_m: [1, 2, 1.5], rcs_m2: 0.5}\n",
                                 "ok.yaml", ".");
  EXPECT_DOUBLE_EQ(s.Material("glass").reflectivity, 0.1);
  EXPECT_DOUBLE_EQ(s.Material("glass").wall_loss_db, 10.0);
  ASSERT_EQ(s.scatterers.size(), 1u);
  EXPECT_DOUBLE_EQ(s.scatterers[0].rcs_m2, 0.5);
  std::string msg = ParseError(std::string(kPlan) + "materials:\n  glass: {reflectivity: 2}\n");
  EXPECT_THAT(msg, HasSubstr("key 'materials.glass.reflectivity'"));
  EXPECT_THAT(msg, HasSubstr("got 2, expected a number in [0, 1]"));
}

TEST(SceneFile, BuiltInNamesResolve) {
  EXPECT_THAT(ResolveScenePath("paper-single"), HasSubstr("scenes/paper-single.yaml"));
  try {
    ResolveScenePath("no-such-scene");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("paper-single"));
  }
}

// Sets $DRNSIM_DATA_DIR for one scope (every test case runs in a process of its own).
struct ScopedDataDir {
  explicit ScopedDataDir(const std::string& dir) {
    if (dir.empty())
      unsetenv("DRNSIM_DATA_DIR");
    else
      setenv("DRNSIM_DATA_DIR", dir.c_str(), 1);
  }
  ~ScopedDataDir() { unsetenv("DRNSIM_DATA_DIR"); }
};

// The build tree's library: the source tree last (compiled in), the install layout relative to
// the test binary before it (which does not exist in the build tree), no $DRNSIM_DATA_DIR.
TEST(SceneFile, DataDirsOfTheBuildTree) {
  ScopedDataDir unset("");
  const std::vector<DataDir> dirs = DataDirs();
  ASSERT_EQ(dirs.size(), 2u);
  EXPECT_EQ(dirs[0].path, std::filesystem::canonical("/proc/self/exe").parent_path().parent_path() /
                              "share" / "drnsim");
  EXPECT_THAT(dirs[0].origin, HasSubstr("the install prefix of /"));
  EXPECT_EQ(dirs[1].path, std::filesystem::path(test::SourceDir()));
  EXPECT_EQ(dirs[1].origin, "the source tree");
  EXPECT_EQ(ResolveScenePath("paper-single"), test::SourceDir() + "/scenes/paper-single.yaml");
}

// $DRNSIM_DATA_DIR is searched first, name by name: its scenes shadow the others, names it lacks
// resolve further on, and an unknown name lists every name and every folder in order.
TEST(SceneFile, DataDirFromTheEnvironmentComesFirst) {
  const std::string dir = test::TempDir();
  std::filesystem::create_directories(dir + "/scenes");
  for (const char* name : {"paper-single", "only-here"})
    WriteFileAtomic(dir + "/scenes/" + name + ".yaml", std::string(kPlan));
  ScopedDataDir set(dir + "/");
  const std::vector<DataDir> dirs = DataDirs();
  ASSERT_EQ(dirs.size(), 3u);
  EXPECT_EQ(dirs[0].path, std::filesystem::path(dir));  // the trailing '/' dropped
  EXPECT_EQ(dirs[0].origin, "$DRNSIM_DATA_DIR");
  EXPECT_EQ(ResolveScenePath("paper-single"), dir + "/scenes/paper-single.yaml");
  EXPECT_EQ(ResolveScenePath("only-here"), dir + "/scenes/only-here.yaml");
  EXPECT_EQ(ResolveScenePath("cpr_office"), test::SourceDir() + "/scenes/cpr_office.yaml");
  try {
    ResolveScenePath("no-such-scene");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("one of: cpr_office, "));
    EXPECT_THAT(e.what(), HasSubstr(", only-here, paper-multi-1, "));
    // The build tree has no share/drnsim beside the test binary.
    EXPECT_THAT(e.what(), HasSubstr("looked for in " + dir + "/scenes ($DRNSIM_DATA_DIR), " +
                                    dirs[1].path.string() + "/scenes (" + dirs[1].origin +
                                    "; no such folder), " + test::SourceDir() +
                                    "/scenes (the source tree))"));
  }
  // Negative control: without the variable the extra name is unknown.
  ScopedDataDir unset("");
  EXPECT_THROW(ResolveScenePath("only-here"), InputError);
}

}  // namespace
}  // namespace drnsim::scene
