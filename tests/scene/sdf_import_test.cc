// Gazebo SDF worlds (geometry.sdf_world, docs/scene-format.md): poses composed world ← model ←
// link ← collision against hand-computed ones, primitives against closed forms, per-axis mesh
// scales, model paths and $GAZEBO_MODEL_PATH, unresolved URIs (warnings, never a download),
// materials by name, bad SDF, and the shipped worlds (hector_small_indoor, turtlebot3_house).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>

#include "drnsim/core/error.h"
#include "drnsim/scene/scene_file.h"
#include "drnsim/scene/sdf_import.h"
#include "test_support.h"

namespace drnsim::scene {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

void WriteText(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

// A world of one model holding `body` (SDF 1.8).
std::string World(const std::string& body) {
  return "<?xml version='1.0'?>\n<sdf version='1.8'><world name='w'>" + body + "</world></sdf>\n";
}

struct Loaded {
  TriangleSoup soup;
  GeometryReport report;
};

// Loads a scene whose geometry section is `geometry` (YAML, indented 2), from `dir`.
Loaded LoadGeometry(const std::string& dir, const std::string& geometry, double cell_m = 0.5) {
  const std::string yaml =
      fmt::format("geometry:\n{}\ngrid: {{cell_m: {}, altitude_m: 1.0}}\n", geometry, cell_m);
  SceneSpec spec = ParseSceneString(yaml, dir + "/scene.yaml", dir);
  Loaded l;
  l.soup = BuildGeometry(spec, &l.report);
  l.soup.CheckInvariants();
  return l;
}

Loaded LoadWorld(const std::string& dir, const std::string& world_xml,
                 const std::string& extra = "") {
  WriteText(dir + "/w.world", world_xml);
  return LoadGeometry(dir, "  sdf_world: w.world\n" + extra);
}

std::string ErrorOf(const std::string& dir, const std::string& world_xml,
                    const std::string& extra = "") {
  try {
    LoadWorld(dir, world_xml, extra);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

double SurfaceArea(const TriangleSoup& s) {
  double a = 0;
  for (const auto& t : s.triangles)
    a += 0.5 * TriangleDoubleArea(s.vertices[t[0]], s.vertices[t[1]], s.vertices[t[2]]);
  return a;
}

void ExpectBounds(const Aabb& b, Eigen::Vector3d lo, Eigen::Vector3d hi, double tol = 1e-5) {
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(b.min[k], lo[k], tol) << "min axis " << k;
    EXPECT_NEAR(b.max[k], hi[k], tol) << "max axis " << k;
  }
}

// Nested model pose × nested model pose × link pose × collision pose, by hand: model A at
// (1, 2, 0) turned 90° about z, B at (0.5, 0, 0) in A, link at (0, 1, 0.25) in B, collision at
// (0, 0, 1) in the link. Rz(90°) maps (x, y) to (−y, x): B's origin (1, 2.5, 0), the link's
// (1 − 1, 2.5, 0.25) = (0, 2.5, 0.25), the box centre (0, 2.5, 1.25). The box of 0.4 x 0.2 x
// 0.1 turned 90° spans 0.2 in x and 0.4 in y.
TEST(SdfImport, NestedPosesComposeAsByHand) {
  const std::string dir = test::TempDir();
  Loaded l = LoadWorld(dir, World(R"(
    <model name='A'><static>true</static><pose>1 2 0 0 0 1.5707963267948966</pose>
      <model name='B'><pose>0.5 0 0 0 0 0</pose>
        <link name='L'><pose>0 1 0.25 0 0 0</pose>
          <collision name='c'><pose>0 0 1 0 0 0</pose>
            <geometry><box><size>0.4 0.2 0.1</size></box></geometry></collision>
        </link>
      </model>
    </model>)"));
  EXPECT_EQ(l.soup.num_triangles(), 12u);
  ExpectBounds(l.soup.Bounds(), {-0.1, 2.3, 1.2}, {0.1, 2.7, 1.3});
  EXPECT_TRUE(l.report.warnings.empty());
}

// A box turned 30° about z at (3, 4, 0.25): its 8 corners by hand, (±1, ±0.5, ±0.25) →
// (x cos30 − y sin30 + 3, x sin30 + y cos30 + 4, z + 0.25); area 2(2·1 + 2·0.5 + 1·0.5) = 7 m².
TEST(SdfImport, RotatedBoxHasTheCornersComputedByHand) {
  const std::string dir = test::TempDir();
  Loaded l = LoadWorld(dir, World(R"(
    <model name='m'><static>true</static>
      <link name='l'><pose>3 4 0.25 0 0 0.5235987755982988</pose>
        <collision name='c'><geometry><box><size>2 1 0.5</size></box></geometry></collision>
      </link></model>)"));
  const double c = std::sqrt(3.0) / 2, s = 0.5;
  std::vector<Eigen::Vector3d> expected;
  for (double x : {-1.0, 1.0})
    for (double y : {-0.5, 0.5})
      for (double z : {-0.25, 0.25})
        expected.emplace_back(x * c - y * s + 3, x * s + y * c + 4, z + 0.25);
  std::set<size_t> matched;
  for (const auto& v : l.soup.vertices) {
    bool found = false;
    for (size_t i = 0; i < expected.size(); ++i)
      if ((v.cast<double>() - expected[i]).norm() < 1e-5) {
        matched.insert(i);
        found = true;
      }
    EXPECT_TRUE(found) << "vertex " << v.transpose() << " is no corner";
  }
  EXPECT_EQ(matched.size(), 8u);
  EXPECT_NEAR(SurfaceArea(l.soup), 7.0, 1e-5);
}

// Cylinder: 32 side quads and two 32-gon caps, area by closed form; sphere: every vertex at
// the radius; plane: the finite quad of <size> in the plane of its normal.
TEST(SdfImport, PrimitivesMatchTheirClosedForms) {
  const std::string dir = test::TempDir();
  const double r = 0.3, len = 2.0, n = kSdfRoundSides;
  Loaded cyl = LoadWorld(dir, World(R"(<model name='m'><static>true</static><link name='l'>
      <collision name='c'><geometry><cylinder><radius>0.3</radius><length>2</length></cylinder>
      </geometry></collision></link></model>)"));
  const double side = n * 2 * r * std::sin(M_PI / n) * len;
  const double caps = 2 * (n / 2 * r * r * std::sin(2 * M_PI / n));
  EXPECT_NEAR(SurfaceArea(cyl.soup), side + caps, 1e-4);
  ExpectBounds(cyl.soup.Bounds(), {-r, -r * std::cos(M_PI / n * 0), -1}, {r, r, 1}, 2e-3);

  Loaded sph = LoadWorld(dir, World(R"(<model name='m'><static>true</static><link name='l'>
      <pose>1 1 1 0 0 0</pose><collision name='c'><geometry><sphere><radius>0.5</radius>
      </sphere></geometry></collision></link></model>)"));
  EXPECT_GT(sph.soup.num_triangles(), 100u);
  for (const auto& v : sph.soup.vertices)
    EXPECT_NEAR((v.cast<double>() - Eigen::Vector3d(1, 1, 1)).norm(), 0.5, 1e-6);

  // A wall-like plane: normal +y, 4 m wide (x) and 2.5 m tall (z), at y = 3.
  Loaded pl = LoadWorld(dir, World(R"(<model name='m'><static>true</static><link name='l'>
      <pose>0 3 1.25 0 0 0</pose><collision name='c'><geometry><plane><normal>0 1 0</normal>
      <size>2.5 4</size></plane></geometry></collision></link></model>)"));
  EXPECT_EQ(pl.soup.num_triangles(), 2u);
  EXPECT_NEAR(SurfaceArea(pl.soup), 10.0, 1e-5);
  // The plane's first axis is z projected onto it (2.5 m), the second y × z = x (4 m).
  ExpectBounds(pl.soup.Bounds(), {-2, 3, 0}, {2, 3, 2.5});
  EXPECT_EQ(pl.report.sdf_primitives, 1u);
}

// A unit cube (OBJ, 0..1) scaled per axis by <scale>2 3 0.5</scale> at (10, 0, 0): [10, 12] x
// [0, 3] x [0, 0.5]; the same by a plain mesh's transform.scale [2, 3, 0.5].
const char* kUnitCubeObj =
    "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n"
    "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\n"
    "f 4 1 5\nf 4 5 8\n";

TEST(SdfImport, MeshScaleIsPerAxis) {
  const std::string dir = test::TempDir();
  WriteText(dir + "/models/cube/meshes/cube.obj", kUnitCubeObj);
  Loaded l = LoadWorld(dir, World(R"(<model name='m'><static>true</static><link name='l'>
      <pose>10 0 0 0 0 0</pose><collision name='c'><geometry><mesh>
      <uri>model://cube/meshes/cube.obj</uri><scale>2 3 0.5</scale></mesh></geometry>
      </collision></link></model>)"),
                       "  model_paths: [models]\n");
  ExpectBounds(l.soup.Bounds(), {10, 0, 0}, {12, 3, 0.5});
  ASSERT_EQ(l.report.meshes.size(), 1u);
  EXPECT_EQ(l.report.meshes[0].triangles, 12u);

  Loaded plain = LoadGeometry(dir,
                              "  meshes:\n    - file: models/cube/meshes/cube.obj\n"
                              "      transform: {translation_m: [10, 0, 0], scale: [2, 3, 0.5]}\n");
  ExpectBounds(plain.soup.Bounds(), {10, 0, 0}, {12, 3, 0.5});
  // A scalar still scales all three axes.
  Loaded scalar = LoadGeometry(dir,
                               "  meshes:\n    - file: models/cube/meshes/cube.obj\n"
                               "      transform: {scale: 2}\n");
  ExpectBounds(scalar.soup.Bounds(), {0, 0, 0}, {2, 2, 2});
}

TEST(SdfImport, PerAxisScaleMustBeThreePositiveNumbers) {
  const std::string dir = test::TempDir();
  WriteText(dir + "/cube.obj", kUnitCubeObj);
  for (const char* bad : {"[1, 1, -1]", "[1, 1, 0]", "[1, 1]", "[1, 1, 1, 1]", "-2"}) {
    std::string err = "no error";
    try {
      LoadGeometry(
          dir,
          fmt::format("  meshes:\n    - file: cube.obj\n      transform: {{scale: {}}}\n", bad));
    } catch (const InputError& e) {
      err = e.what();
    }
    EXPECT_THAT(err, HasSubstr("geometry.meshes[0].transform.scale")) << bad;
  }
}

// model:// resolves in model_paths first, then in the env folders ($GAZEBO_MODEL_PATH); an
// include found nowhere is a warning naming it, and a world left without triangles an error.
TEST(SdfImport, ModelUrisResolveInModelPathsThenTheEnvironment) {
  const std::string dir = test::TempDir();
  const std::string model_config =
      "<?xml version='1.0'?><model><name>x</name><sdf version='1.8'>model.sdf</sdf></model>";
  auto model_sdf = [](double size) {
    return fmt::format(
        "<?xml version='1.0'?><sdf version='1.8'><model name='thing'><static>true</static>"
        "<link name='l'><collision name='c'><geometry><box><size>{0} {0} {0}</size></box>"
        "</geometry></collision></link></model></sdf>",
        size);
  };
  WriteText(dir + "/first/thing/model.config", model_config);
  WriteText(dir + "/first/thing/model.sdf", model_sdf(1));
  WriteText(dir + "/second/thing/model.config", model_config);
  WriteText(dir + "/second/thing/model.sdf", model_sdf(2));
  WriteText(dir + "/w.world", World("<include><uri>model://thing</uri></include>"));

  SdfWorldSource src;
  src.path = dir + "/w.world";
  src.ref = {"scene.yaml", 3, "geometry.sdf_world"};
  auto extent = [&](const SdfImportOptions& opt) {
    TriangleSoup soup;
    soup.InternMaterial("default");
    GeometryReport rep;
    ImportSdfWorld(src, soup, rep, opt);
    return soup.Bounds().extent().x();
  };
  SdfImportOptions env_second;
  env_second.env_model_paths = std::vector<std::string>{dir + "/second"};
  src.model_paths = {dir + "/first"};
  EXPECT_NEAR(extent(env_second), 1.0, 1e-6);  // the listed folder comes first
  src.model_paths = {};
  EXPECT_NEAR(extent(env_second), 2.0, 1e-6);  // then the environment's
  EXPECT_EQ(SdfModelPaths(src, env_second), std::vector<std::string>{dir + "/second"});

  // $GAZEBO_MODEL_PATH itself, ':'-separated, empty entries ignored.
  ::setenv("GAZEBO_MODEL_PATH", (":" + dir + "/nowhere::" + dir + "/second").c_str(), 1);
  EXPECT_EQ(SdfModelPaths(src), (std::vector<std::string>{dir + "/nowhere", dir + "/second"}));
  EXPECT_NEAR(extent({}), 2.0, 1e-6);
  ::unsetenv("GAZEBO_MODEL_PATH");

  // Found nowhere: the include is skipped with a warning, and nothing is left.
  std::string err = "no error";
  try {
    extent(SdfImportOptions{true, std::vector<std::string>{}});
  } catch (const InputError& e) {
    err = e.what();
  }
  EXPECT_THAT(err, AllOf(HasSubstr("scene.yaml:3"), HasSubstr("geometry.sdf_world"),
                         HasSubstr("no collision geometry")));
}

// Fuel includes (offline) and unresolvable mesh URIs are warnings that name them; the rest of
// the world loads. The only way libsdformat resolves an include is drnsim's callback, which
// never downloads.
TEST(SdfImport, FuelIncludesAndMissingMeshesAreWarnings) {
  const std::string dir = test::TempDir();
  Loaded l = LoadWorld(dir, World(R"(
    <include><uri>https://fuel.gazebosim.org/1.0/OpenRobotics/models/Ground Plane</uri></include>
    <model name='m'><static>true</static><link name='l'>
      <collision name='box'><geometry><box><size>1 1 1</size></box></geometry></collision>
      <collision name='gone'><geometry><mesh><uri>model://nowhere/x.dae</uri></mesh></geometry>
      </collision>
      <collision name='web'><geometry><mesh><uri>https://example.com/x.dae</uri></mesh>
      </geometry></collision></link></model>)"));
  EXPECT_EQ(l.soup.num_triangles(), 12u);
  ASSERT_EQ(l.report.warnings.size(), 3u);
  EXPECT_THAT(l.report.warnings[0], AllOf(HasSubstr("w.world:3"),
                                          HasSubstr("fuel.gazebosim.org/1.0/OpenRobotics/"
                                                    "models/Ground Plane"),
                                          HasSubstr("never downloads")));
  EXPECT_THAT(l.report.warnings[1], HasSubstr("model://nowhere/x.dae"));
  EXPECT_THAT(l.report.warnings[2], HasSubstr("https://example.com/x.dae"));
}

// collision (default) or visual; materials by glob on "model::link"; unmatched → default.
TEST(SdfImport, GeometrySourceAndMaterialsByName) {
  const std::string dir = test::TempDir();
  const std::string world = World(R"(
    <model name='house'><static>true</static>
      <link name='wall_1'>
        <collision name='c'><geometry><box><size>1 1 1</size></box></geometry></collision>
        <visual name='v'><geometry><box><size>3 3 3</size></box></geometry></visual>
      </link>
      <link name='table'><pose>5 0 0 0 0 0</pose>
        <collision name='c'><geometry><box><size>1 1 1</size></box></geometry></collision>
      </link>
    </model>)");
  const std::string rules =
      "  materials_by_name:\n    - {pattern: 'house::wall*', material: concrete}\n";
  Loaded col = LoadWorld(dir, world, rules);
  EXPECT_NEAR(col.soup.Bounds().extent().y(), 1.0, 1e-6);
  ASSERT_EQ(col.soup.num_triangles(), 24u);
  for (size_t t = 0; t < 24; ++t)
    EXPECT_EQ(col.soup.material_names[col.soup.triangle_material[t]],
              t < 12 ? "concrete" : "default")
        << t;
  Loaded vis = LoadWorld(dir, world, rules + "  geometry_source: visual\n");
  EXPECT_EQ(vis.soup.num_triangles(), 12u);  // the table has no visual
  EXPECT_NEAR(vis.soup.Bounds().extent().y(), 3.0, 1e-6);
}

TEST(SdfImport, BadSdfIsAnErrorNamingTheFile) {
  const std::string dir = test::TempDir();
  EXPECT_THAT(
      ErrorOf(dir, "<sdf version='1.8'><world name='w'><model name='m'>"),
      AllOf(HasSubstr("scene.yaml"), HasSubstr("geometry.sdf_world"), HasSubstr("w.world")));
  EXPECT_THAT(ErrorOf(dir, "not xml at all \x01\x02"),
              AllOf(HasSubstr("geometry.sdf_world"), HasSubstr("w.world")));
  EXPECT_THAT(ErrorOf(dir, World("<model name='m'><link name='l'/></model>")),
              HasSubstr("no collision geometry"));
  EXPECT_THAT(ErrorOf(dir, World(R"(<model name='m'><static>true</static><link name='l'>
      <collision name='c'><geometry><box><size>1 -1 1</size></box></geometry></collision>
      </link></model>)")),
              HasSubstr("box size y -1"));
  // Keys of an SDF world without one, and a model path that is no folder.
  EXPECT_THAT(ErrorOf(dir, World(""), "  model_paths: [no-such-folder]\n"),
              HasSubstr("geometry.model_paths"));
  std::string err = "no error";
  try {
    LoadGeometry(dir, "  plans: [{ascii: \"###\\n#.#\\n###\"}]\n  geometry_source: visual\n");
  } catch (const InputError& e) {
    err = e.what();
  }
  EXPECT_THAT(err, HasSubstr("geometry.geometry_source"));
  EXPECT_THAT(ErrorOf(dir, World(""), "  geometry_source: both\n"),
              HasSubstr("one of: collision, visual"));
}

// Gazebo reads a COLLADA file's data z-up whatever its <up_axis> says; drnsim honours the tag
// unless told otherwise. A Y_UP-tagged triangle (0,0,0), (1,0,0), (0,0,2): by its tag, raw y is
// up (the triangle lies flat, 2 m deep in y); with sdf_mesh_up_axis: z, as Gazebo reads it,
// 2 m tall.
TEST(SdfImport, GazeboYUpColladaNeedsUpAxisZ) {
  const std::string dir = test::TempDir();
  WriteText(dir + "/tri.dae", R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1">
  <asset><unit name="meter" meter="1"/><up_axis>Y_UP</up_axis></asset>
  <library_geometries><geometry id="g"><mesh>
    <source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 0 2</float_array>
      <technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/>
      <param name="Y" type="float"/><param name="Z" type="float"/></accessor></technique_common>
    </source>
    <vertices id="v"><input semantic="POSITION" source="#p"/></vertices>
    <triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles>
  </mesh></geometry></library_geometries>
  <library_visual_scenes><visual_scene id="s"><node id="n"><instance_geometry url="#g"/></node>
  </visual_scene></library_visual_scenes>
  <scene><instance_visual_scene url="#s"/></scene>
</COLLADA>
)");
  const std::string world = World(R"(<model name='m'><static>true</static><link name='l'>
      <collision name='c'><geometry><mesh><uri>tri.dae</uri></mesh></geometry></collision>
      </link></model>)");
  Loaded tagged = LoadWorld(dir, world);
  EXPECT_NEAR(tagged.soup.Bounds().extent().z(), 0.0, 1e-6);
  EXPECT_NEAR(tagged.soup.Bounds().extent().y(), 2.0, 1e-6);
  ASSERT_EQ(tagged.report.meshes.size(), 1u);
  EXPECT_EQ(tagged.report.meshes[0].up_axis, 'y');
  EXPECT_THAT(tagged.report.meshes[0].up_why, HasSubstr("<up_axis>Y_UP"));

  Loaded gazebo = LoadWorld(dir, world, "  sdf_mesh_up_axis: z\n");
  EXPECT_NEAR(gazebo.soup.Bounds().extent().z(), 2.0, 1e-6);
  EXPECT_EQ(gazebo.report.meshes[0].up_axis, 'z');
  EXPECT_THAT(gazebo.report.meshes[0].up_why, HasSubstr("geometry.sdf_mesh_up_axis: z"));
}

// The shipped hector world names the same COLLADA file as scenes/hector_small_indoor.yaml
// with an identity pose and scale 1: the soup is the plain mesh's, vertex for vertex.
TEST(SdfImport, HectorWorldEqualsThePlainMesh) {
  const Scene plain = LoadScene(test::SourceDir() + "/scenes/hector_small_indoor.yaml");
  const std::string dir = test::TempDir();
  Loaded world = LoadGeometry(
      dir, fmt::format("  sdf_world: {}/hector_small_indoor/small_indoor_scenario.world\n"
                       "  materials_by_name: [{{pattern: '*', material: wall}}]\n",
                       test::AssetsDir()));
  ASSERT_EQ(world.soup.num_triangles(), plain.soup.num_triangles());
  EXPECT_EQ(world.soup.vertices, plain.soup.vertices);
  EXPECT_EQ(world.soup.material_names, plain.soup.material_names);
  EXPECT_EQ(world.soup.triangle_material, plain.soup.triangle_material);
}

// The TurtleBot3 house: walls 15.15 x 10.70 x 2.5 m (assets/README.md), its two Fuel includes
// warned about by name, the furniture meshes read in metres (mailbox and cafe table in inches).
TEST(SdfImport, TurtleBot3House) {
  const Scene s = LoadScene("turtlebot3_house");
  ExpectBounds(s.soup.Bounds(), {-7.575, -5.35, 0}, {7.578, 5.35, 2.5}, 2e-3);
  ASSERT_EQ(s.report.warnings.size(), 2u);
  EXPECT_THAT(s.report.warnings[0], HasSubstr("models/Ground Plane"));
  EXPECT_THAT(s.report.warnings[1], HasSubstr("models/Sun"));
  EXPECT_EQ(s.report.meshes.size(), 4u);  // mailbox, 2 trash cans, marble table (collisions)
  for (const auto& m : s.report.meshes) {
    EXPECT_EQ(m.up_axis, 'z') << m.path;
    EXPECT_THAT(m.up_why, HasSubstr("Z_UP")) << m.path;
  }
  EXPECT_NEAR(s.report.meshes[0].unit_m, 0.0254, 1e-7);  // the mailbox, in inches
  EXPECT_GT(s.report.sdf_primitives, 54u);               // walls and furniture boxes
  bool wall = false;
  for (const auto& n : s.soup.material_names) wall |= n == "wall";
  EXPECT_TRUE(wall);
}

}  // namespace
}  // namespace drnsim::scene
