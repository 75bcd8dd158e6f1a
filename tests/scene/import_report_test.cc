// What the import reports per mesh (unit and up axis applied, and why) and the side-view
// warning with its negative controls (docs/scene-format.md, "Up axis and units").
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <filesystem>
#include <fstream>

#include "drnsim/scene/scene_file.h"
#include "test_support.h"

namespace drnsim::scene {
namespace {

namespace fs = std::filesystem;
using ::testing::AllOf;
using ::testing::HasSubstr;

GeometryReport ReportOf(const std::string& dir, const std::string& mesh_entry, double cell_m) {
  const std::string yaml =
      fmt::format("geometry:\n  meshes:\n    - {}\ngrid: {{cell_m: {}, altitude_m: 1.0}}\n",
                  mesh_entry, cell_m);
  SceneSpec spec = ParseSceneString(yaml, dir + "/scene.yaml", dir);
  GeometryReport r;
  BuildGeometry(spec, &r);
  return r;
}

// A closed box of x × y_up × z as an OBJ authored y-up (height along y): 8 corners, 12 faces.
void WriteYUpBox(const std::string& path, double x, double up, double z) {
  std::ofstream o(path);
  for (int i = 0; i < 8; ++i)
    o << fmt::format("v {} {} {}\n", (i & 1) * x, ((i >> 1) & 1) * up, ((i >> 2) & 1) * z);
  o << "f 1 2 4\nf 1 4 3\nf 5 7 8\nf 5 8 6\nf 1 5 6\nf 1 6 2\nf 3 4 8\nf 3 8 7\n"
       "f 1 3 7\nf 1 7 5\nf 2 6 8\nf 2 8 4\n";
}

TEST(ImportReport, ColladaUnitAndUpAxisComeFromTheFile) {
  const std::string dae = test::AssetsDir() + "/willowgarage/willowgarage_collision.dae";
  GeometryReport r = ReportOf(test::TempDir(), "file: " + dae, 0.5);
  ASSERT_EQ(r.meshes.size(), 1u);
  EXPECT_NEAR(r.meshes[0].unit_m, 0.0254, 1e-7);
  EXPECT_THAT(r.meshes[0].unit_why, HasSubstr("<unit meter=\"0.0254\">"));
  EXPECT_EQ(r.meshes[0].up_axis, 'z');
  EXPECT_THAT(r.meshes[0].up_why, AllOf(HasSubstr("the file"), HasSubstr("<up_axis>Z_UP")));
  EXPECT_EQ(r.meshes[0].key, "geometry.meshes[0].file");
  EXPECT_TRUE(r.warnings.empty());

  // The scene's override, and unit_scale on top of the file's unit.
  GeometryReport o =
      ReportOf(test::TempDir(), "{file: " + dae + ", up_axis: z, unit_scale: 2}", 0.5);
  EXPECT_NEAR(o.meshes[0].unit_m, 0.0508, 1e-7);
  EXPECT_THAT(o.meshes[0].unit_why, HasSubstr("unit_scale 2"));
  EXPECT_THAT(o.meshes[0].up_why,
              AllOf(HasSubstr("the scene"), HasSubstr("geometry.meshes[0].up_axis: z")));
}

TEST(ImportReport, ObjHasNoUnitAndDefaultsToZUp) {
  const std::string dir = test::TempDir();
  WriteYUpBox(dir + "/b.obj", 12, 2.5, 8);
  GeometryReport r = ReportOf(dir, "{file: b.obj, up_axis: y, unit_scale: 0.5}", 0.5);
  EXPECT_NEAR(r.meshes[0].unit_m, 0.5, 0);
  EXPECT_THAT(r.meshes[0].unit_why, HasSubstr("obj files carry no unit"));
  EXPECT_EQ(r.meshes[0].up_axis, 'y');
  GeometryReport z = ReportOf(dir, "file: b.obj", 0.5);
  EXPECT_EQ(z.meshes[0].up_axis, 'z');
  EXPECT_THAT(z.meshes[0].up_why, HasSubstr("the default"));
}

// A y-up building read as z-up stands on its side. Taller than wide and deep: 6 x 2.5 (up) x 8
// m read z-up is 6 x 2.5 x 8 with z the largest; read y-up (the right axis) it is 6 x 8 x 2.5.
TEST(ImportReport, SideViewWarningNamesTheUpAxisKey) {
  const std::string dir = test::TempDir();
  WriteYUpBox(dir + "/tall.obj", 6, 2.5, 8);
  GeometryReport wrong = ReportOf(dir, "file: tall.obj", 0.5);
  ASSERT_EQ(wrong.warnings.size(), 1u);
  EXPECT_THAT(wrong.warnings[0], AllOf(HasSubstr("side view"), HasSubstr("taller than"),
                                       HasSubstr("'geometry.meshes[0].up_axis'")));
  EXPECT_TRUE(ReportOf(dir, "{file: tall.obj, up_axis: y}", 0.5).warnings.empty());

  // Wider than tall but under 3 cells deep: 12 x 2.5 (up) x 8 m read z-up is 2.5 m deep, under
  // 3 cells of 1 m; read y-up it is 12 x 8 x 2.5 m.
  WriteYUpBox(dir + "/wide.obj", 12, 2.5, 8);
  GeometryReport thin = ReportOf(dir, "file: wide.obj", 1.0);
  ASSERT_EQ(thin.warnings.size(), 1u);
  EXPECT_THAT(thin.warnings[0],
              AllOf(HasSubstr("under 3 grid cells"), HasSubstr("'geometry.meshes[0].up_axis'")));
  EXPECT_TRUE(ReportOf(dir, "{file: wide.obj, up_axis: y}", 1.0).warnings.empty());
}

// Negative control on real buildings: no shipped scene warns.
TEST(ImportReport, NoShippedSceneLooksLikeASideView) {
  for (const auto& e : fs::directory_iterator(test::SourceDir() + "/scenes")) {
    if (e.path().extension() != ".yaml") continue;
    const Scene s = LoadScene(e.path().string());
    for (const auto& w : s.report.warnings)
      EXPECT_THAT(w, ::testing::Not(HasSubstr("side view"))) << e.path();
  }
}

}  // namespace
}  // namespace drnsim::scene
