// The validation run end to end (coarse settings): every criterion passes, the report and its
// data files are written, and a broken model is caught.
#include <gtest/gtest.h>

#include <filesystem>

#include "drnsim/core/io.h"
#include "drnsim/sensing/radar_validation.h"
#include "test_support.h"

namespace drnsim::sensing {
namespace {

RadarValidationOptions Coarse() {
  RadarValidationOptions o;
  o.quadrature = {0.25, 0.5};
  o.sweep_step_deg = 0.2;
  o.noise_scans = 100;
  o.detection_map = false;
  return o;
}

TEST(RadarValidation, AllCriteriaPassAndTheReportIsWritten) {
  const RadarValidationReport rep = RunRadarValidation(Coarse());
  for (const auto& c : rep.criteria)
    EXPECT_TRUE(c.pass) << c.name << ": " << c.measured << " vs " << c.expected << " ± "
                        << c.tolerance << " " << c.unit;
  EXPECT_GE(rep.criteria.size(), 30u);
  EXPECT_GT(rep.data.free_range_m, 0.0);
  const std::string dir = test::TempDir();
  WriteRadarValidationReport(rep, dir, "", "no plotting in the test");
  for (const char* f : {"report.md", "criteria.csv", "point_scatterer.csv", "beam_pattern.csv",
                        "wall.csv", "noise_histogram.csv", "detection.csv"})
    EXPECT_TRUE(std::filesystem::exists(dir + "/" + f)) << f;
  const std::string md = ReadFile(dir + "/report.md");
  EXPECT_NE(md.find("**Result: PASS**"), std::string::npos);
  EXPECT_NE(md.find("Plots skipped: no plotting in the test"), std::string::npos);
}

TEST(RadarValidation, TheWallCriterionCatchesATooCoarseFan) {
  // The quadrature does not depend on the fan: a fan much coarser than the beams (4° × 8°)
  // must fail the diffuse-wall rows while the point-target rows (exact directions) still pass.
  RadarValidationOptions o = Coarse();
  o.params.fan_step_deg = 4.0;
  o.fan.elevation_step_deg = 8.0;
  const RadarValidationReport rep = RunRadarValidation(o);
  EXPECT_FALSE(rep.all_pass());
  int wall_failures = 0;
  for (const auto& c : rep.criteria) {
    if (c.name.rfind("diffuse wall", 0) == 0) wall_failures += !c.pass;
    if (c.name.rfind("point target", 0) == 0) {
      EXPECT_TRUE(c.pass) << c.name;
    }
  }
  EXPECT_GT(wall_failures, 0);
}

TEST(RadarValidation, CriterionRule) {
  RadarValidationReport r;
  r.criteria = {{"a", 1.0, 1.05, 0.1, "dB", true}, {"b", 2.0, 2.0, 0.0, "bin", true}};
  EXPECT_TRUE(r.all_pass());
  r.criteria.push_back({"c", 1.0, 1.2, 0.1, "dB", false});
  EXPECT_FALSE(r.all_pass());
}

}  // namespace
}  // namespace drnsim::sensing
