// NavigationGrid (docs/model.md §1) on soups built by hand: the paper-single plan (docs/model.md
// §2), walls on and off cell boundaries, the altitude band, footprints and bounds, the neighbour
// table, input errors, and the fast build against a brute-force reference.
#include "drnsim/grid/navigation_grid.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "drnsim/core/error.h"
#include "drnsim/grid/box_triangle.h"

#include "test_support.h"

namespace drnsim::grid {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3f;

const std::vector<std::string>& kPaperSingle = test::PaperSinglePlan();

char PlanAt(const std::vector<std::string>& plan, int x, int y) {
  return plan[plan.size() - 1 - static_cast<size_t>(y)][static_cast<size_t>(x)];
}

/// Floor and ceiling quads over [x0, x1] × [y0, y1] at z = 0 and z = height.
void AddFloorAndCeiling(scene::TriangleSoup& soup, float x0, float y0, float x1, float y1,
                        float height) {
  const scene::MaterialId m = soup.InternMaterial("floor");
  soup.AddQuad({x0, y0, 0}, {x1, y0, 0}, {x1, y1, 0}, {x0, y1, 0}, m);
  soup.AddQuad({x0, y0, height}, {x0, y1, height}, {x1, y1, height}, {x1, y0, height}, m);
}

/// The plan as a mesh: one box of cell × cell × 3 m per '#', floor and ceiling planes.
scene::TriangleSoup PlanSoup(const std::vector<std::string>& plan, float cell) {
  scene::TriangleSoup soup;
  const scene::MaterialId wall = soup.InternMaterial("wall");
  const int h = static_cast<int>(plan.size()), w = static_cast<int>(plan[0].size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (PlanAt(plan, x, y) == '#')
        soup.AddBox({x * cell, y * cell, 0}, {(x + 1) * cell, (y + 1) * cell, 3}, wall);
  AddFloorAndCeiling(soup, 0, 0, w * cell, h * cell, 3);
  return soup;
}

/// A 5 m × 5 m room without walls (floor and ceiling only), for placing single walls.
scene::TriangleSoup EmptyRoom() {
  scene::TriangleSoup soup;
  AddFloorAndCeiling(soup, 0, 0, 5, 5, 3);
  return soup;
}

std::vector<CellId> OccupiedCells(const NavigationGrid& g) {
  std::vector<CellId> out;
  for (CellId c = 0; c < g.num_cells(); ++c)
    if (g.occupied(c)) out.push_back(c);
  return out;
}

TEST(NavigationGrid, PaperSinglePlanMatchesCellByCell) {
  const NavigationGrid g = NavigationGrid::Build(PlanSoup(kPaperSingle, 0.5f), {}, 0.2);
  ASSERT_EQ(g.width(), 20);
  ASSERT_EQ(g.height(), 20);
  EXPECT_EQ(g.num_cells(), 400);
  EXPECT_EQ(g.cell_m(), 0.5);
  EXPECT_EQ(g.altitude_m(), 1.5);
  EXPECT_EQ(g.origin_m(), Vector2d(0, 0));
  EXPECT_EQ(g.free_cells().size(), 293u);
  EXPECT_TRUE(std::is_sorted(g.free_cells().begin(), g.free_cells().end()));
  std::vector<CellId> expected_free;
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 20; ++x) {
      const bool wall = PlanAt(kPaperSingle, x, y) == '#';
      EXPECT_EQ(g.occupied(g.Id(x, y)), wall) << "cell (" << x << ", " << y << ")";
      EXPECT_EQ(g.occupancy()[static_cast<size_t>(g.Id(x, y))], wall ? 1 : 0);
      if (!wall) expected_free.push_back(g.Id(x, y));
    }
  }
  std::sort(expected_free.begin(), expected_free.end());
  EXPECT_EQ(g.free_cells(), expected_free);
  // The named cells of docs/model.md §2 are where the plan shows them, and free.
  const std::vector<std::pair<char, Eigen::Vector2i>> named = {
      {'S', {14, 16}}, {'A', {3, 2}}, {'B', {15, 2}}, {'C', {3, 8}}, {'D', {16, 9}}};
  for (const auto& [ch, xy] : named) {
    EXPECT_EQ(PlanAt(kPaperSingle, xy.x(), xy.y()), ch);
    EXPECT_FALSE(g.occupied(g.Id(xy.x(), xy.y()))) << ch;
  }
}

TEST(NavigationGrid, WallBoxOnCellBoundariesOccupiesExactlyItsCells) {
  scene::TriangleSoup soup = EmptyRoom();
  soup.AddBox({1.0f, 1.5f, 0}, {2.0f, 2.0f, 3}, soup.InternMaterial("wall"));
  const NavigationGrid g = NavigationGrid::Build(soup, {}, 0.2);
  ASSERT_EQ(g.width(), 10);
  ASSERT_EQ(g.height(), 10);
  EXPECT_EQ(OccupiedCells(g), (std::vector<CellId>{g.Id(2, 3), g.Id(3, 3)}));
}

TEST(NavigationGrid, ThinWallInsideACellOccupiesIt) {
  scene::TriangleSoup soup = EmptyRoom();
  soup.AddBox({1.2f, 0, 0}, {1.22f, 5, 3}, soup.InternMaterial("wall"));
  const NavigationGrid g = NavigationGrid::Build(soup, {}, 0.2);
  for (CellId c = 0; c < g.num_cells(); ++c)
    EXPECT_EQ(g.occupied(c), g.Coords(c).x() == 2) << "cell " << g.Coords(c).transpose();
}

TEST(NavigationGrid, ZeroThicknessWallOnACellBoundaryOccupiesNeither) {
  // Spec §1: m_j = 1 iff geometry meets the cell's box; a wall plane lying exactly on the
  // boundary x = 1.0 between columns 1 and 2 only touches both boxes, so both stay free.
  scene::TriangleSoup on = EmptyRoom();
  const scene::MaterialId m = on.InternMaterial("wall");
  on.AddQuad({1.0f, 0, 0}, {1.0f, 5, 0}, {1.0f, 5, 3}, {1.0f, 0, 3}, m);
  EXPECT_TRUE(OccupiedCells(NavigationGrid::Build(on, {}, 0.2)).empty());
  // Control: the same plane 0.1 m into column 2 occupies that column only.
  scene::TriangleSoup off = EmptyRoom();
  off.AddQuad({1.1f, 0, 0}, {1.1f, 5, 0}, {1.1f, 5, 3}, {1.1f, 0, 3}, off.InternMaterial("wall"));
  const NavigationGrid g = NavigationGrid::Build(off, {}, 0.2);
  for (CellId c = 0; c < g.num_cells(); ++c) EXPECT_EQ(g.occupied(c), g.Coords(c).x() == 2);
}

TEST(NavigationGrid, OpenSurfacesDoNotFillCells) {
  // Zero-thickness planes enclose no solid. Cells are filled only when the probe lines along
  // x AND along y cross surfaces an odd number of times on BOTH sides of the cell.
  const auto quad_x = [](scene::TriangleSoup& s, float x) {  // plane x = const, full room
    s.AddQuad({x, 0, 0}, {x, 5, 0}, {x, 5, 3}, {x, 0, 3}, s.InternMaterial("wall"));
  };
  const auto quad_y = [](scene::TriangleSoup& s, float y) {  // plane y = const, full room
    s.AddQuad({0, y, 0}, {0, y, 3}, {5, y, 3}, {5, y, 0}, s.InternMaterial("wall"));
  };
  {  // A corridor between two planes on cell boundaries: odd on both sides along x only.
    scene::TriangleSoup soup = EmptyRoom();
    quad_x(soup, 1.0f);
    quad_x(soup, 2.0f);
    EXPECT_TRUE(OccupiedCells(NavigationGrid::Build(soup, {}, 0.2)).empty());
  }
  {  // An L of two planes: odd along +x and +y from the corner cells, even along −x and −y.
    scene::TriangleSoup soup = EmptyRoom();
    quad_x(soup, 1.0f);
    quad_y(soup, 1.0f);
    EXPECT_TRUE(OccupiedCells(NavigationGrid::Build(soup, {}, 0.2)).empty());
  }
  {  // The L reversed (planes facing −x and −y): odd and back-facing along −x and −y only.
    scene::TriangleSoup soup = EmptyRoom();
    quad_x(soup, 1.0f);
    quad_y(soup, 1.0f);
    for (size_t t = 4; t < soup.triangles.size(); ++t)  // after the floor and ceiling
      std::swap(soup.triangles[t][1], soup.triangles[t][2]);
    EXPECT_TRUE(OccupiedCells(NavigationGrid::Build(soup, {}, 0.2)).empty());
  }
  {  // A slab without end faces (planes at x = 1 facing −x and x = 2 facing +x): winding 1
     // along ±x between them, 0 along ±y, since the slab is not closed.
    scene::TriangleSoup soup = EmptyRoom();
    quad_x(soup, 1.0f);
    quad_x(soup, 2.0f);
    std::swap(soup.triangles[4][1], soup.triangles[4][2]);
    std::swap(soup.triangles[5][1], soup.triangles[5][2]);
    EXPECT_TRUE(OccupiedCells(NavigationGrid::Build(soup, {}, 0.2)).empty());
  }
  {  // The same corridor off the boundaries: only the columns the planes run through.
    scene::TriangleSoup soup = EmptyRoom();
    quad_x(soup, 1.1f);
    quad_x(soup, 2.1f);
    const NavigationGrid g = NavigationGrid::Build(soup, {}, 0.2);
    for (CellId c = 0; c < g.num_cells(); ++c)
      EXPECT_EQ(g.occupied(c), g.Coords(c).x() == 2 || g.Coords(c).x() == 4);
  }
}

TEST(NavigationGrid, OnlyOutwardFacingClosedSurfacesAreSolid) {
  // A closed box whose faces lie on cell boundaries: outward-facing it is a solid block and
  // fills its cells; inward-facing (TriangleSoup::AddBox with its faces reversed) it is a
  // room modelled by its inside faces, and stays free.
  for (bool outward : {true, false}) {
    scene::TriangleSoup box;
    box.AddBox({1.0f, 1.0f, 0}, {2.5f, 2.0f, 3}, box.InternMaterial("wall"));
    if (!outward)
      for (auto& t : box.triangles) std::swap(t[1], t[2]);
    scene::TriangleSoup soup = EmptyRoom();
    soup.Append(box);
    const NavigationGrid g = NavigationGrid::Build(soup, {}, 0.2);
    std::vector<CellId> expected;
    if (outward)
      for (int y = 2; y < 4; ++y)
        for (int x = 2; x < 5; ++x) expected.push_back(g.Id(x, y));
    EXPECT_EQ(OccupiedCells(g), expected) << (outward ? "outward" : "inward");
  }
}

TEST(NavigationGrid, AltitudeBandIsOpen) {
  // h = 1.5, r = 0.25: the band is (1.25, 1.75), all values exact in float and double.
  auto occupied_with = [](float z0, float z1) {
    scene::TriangleSoup soup = EmptyRoom();
    soup.AddBox({2.0f, 2.0f, z0}, {2.5f, 2.5f, z1}, soup.InternMaterial("box"));
    const NavigationGrid g = NavigationGrid::Build(soup, {}, 0.25);
    const std::vector<CellId> occ = OccupiedCells(g);
    EXPECT_TRUE(occ.empty() || occ == std::vector<CellId>{g.Id(4, 4)});
    return !occ.empty();
  };
  EXPECT_FALSE(occupied_with(0.0f, 1.25f));  // top face on h − r: touching
  EXPECT_TRUE(occupied_with(0.0f, 1.3125f));
  EXPECT_FALSE(occupied_with(1.75f, 3.0f));  // bottom face on h + r: touching
  EXPECT_TRUE(occupied_with(1.6875f, 3.0f));
  EXPECT_TRUE(occupied_with(1.375f, 1.625f));  // inside the band
  // The box spans the band with its side faces only (no face at the band's height).
  EXPECT_TRUE(occupied_with(0.0f, 3.0f));
}

TEST(NavigationGrid, NeighbourTable) {
  scene::TriangleSoup soup;
  AddFloorAndCeiling(soup, 0, 0, 3.5f, 2.5f, 3);  // 7 × 5 cells
  const NavigationGrid g = NavigationGrid::Build(soup, {}, 0.2);
  ASSERT_EQ(g.width(), 7);
  ASSERT_EQ(g.height(), 5);
  const std::pair<Action, Eigen::Vector2i> moves[] = {{Action::kRight, {1, 0}},
                                                      {Action::kLeft, {-1, 0}},
                                                      {Action::kUp, {0, 1}},
                                                      {Action::kDown, {0, -1}}};
  const Action opposite[] = {Action::kLeft, Action::kRight, Action::kDown, Action::kUp};
  for (CellId c = 0; c < g.num_cells(); ++c) {
    const Eigen::Vector2i xy = g.Coords(c);
    EXPECT_EQ(g.Id(xy.x(), xy.y()), c);
    for (const auto& [a, d] : moves) {
      const Eigen::Vector2i to = xy + d;
      const bool inside = to.x() >= 0 && to.x() < 7 && to.y() >= 0 && to.y() < 5;
      const CellId n = g.Neighbour(c, a);
      if (!inside) {
        EXPECT_EQ(n, kNoCell) << xy.transpose() << " action " << static_cast<int>(a);
        continue;
      }
      ASSERT_NE(n, kNoCell);
      EXPECT_EQ(g.Coords(n), to);
      EXPECT_EQ(g.Neighbour(n, opposite[static_cast<int>(a)]), c);
    }
  }
  EXPECT_EQ(g.Neighbour(g.Id(6, 2), Action::kRight), kNoCell);
  EXPECT_EQ(g.Neighbour(g.Id(0, 2), Action::kLeft), kNoCell);
  EXPECT_EQ(g.Neighbour(g.Id(3, 4), Action::kUp), kNoCell);
  EXPECT_EQ(g.Neighbour(g.Id(3, 0), Action::kDown), kNoCell);
  EXPECT_EQ(g.Neighbour(g.Neighbour(g.Id(3, 2), Action::kRight), Action::kLeft), g.Id(3, 2));
  EXPECT_EQ(g.Id(-1, 0), kNoCell);
  EXPECT_EQ(g.Id(7, 0), kNoCell);
  EXPECT_EQ(g.Id(0, 5), kNoCell);
}

TEST(NavigationGrid, CellAtCentreAndBoxAgree) {
  // An origin that is not a multiple of Δ, to exercise rounding.
  scene::TriangleSoup soup;
  AddFloorAndCeiling(soup, -3.3f, 7.1f, 2.9f, 11.0f, 3);
  scene::GridSpec spec;
  spec.cell_m = 0.3;
  spec.altitude_m = 1.2;
  spec.bounds_snap_m = 0;  // the float origin as it is
  const NavigationGrid g = NavigationGrid::Build(soup, spec, 0.15);
  EXPECT_EQ(g.origin_m(), Vector2d(double(-3.3f), double(7.1f)));
  EXPECT_EQ(g.width(), 21);   // 6.2 / 0.3 = 20.67
  EXPECT_EQ(g.height(), 13);  // 3.9 / 0.3 = 13 (float: 12.99999…)
  for (CellId c = 0; c < g.num_cells(); ++c) {
    const Eigen::Vector3d p = g.Centre_m(c);
    EXPECT_EQ(g.CellAt(p.x(), p.y()), c);
    EXPECT_EQ(p.z(), 1.2);
    const scene::Aabb box = g.CellBox(c);
    const Eigen::Vector2i xy = g.Coords(c);
    EXPECT_DOUBLE_EQ(box.min.x(), g.origin_m().x() + 0.3 * xy.x());
    EXPECT_DOUBLE_EQ(box.max.y(), g.origin_m().y() + 0.3 * (xy.y() + 1));
    EXPECT_DOUBLE_EQ(box.min.z(), 1.05);
    EXPECT_DOUBLE_EQ(box.max.z(), 1.35);
    EXPECT_NEAR(p.x(), 0.5 * (box.min.x() + box.max.x()), 1e-12);
    EXPECT_NEAR(p.y(), 0.5 * (box.min.y() + box.max.y()), 1e-12);
    // Cells are half-open: the lower-left corner belongs to the cell.
    EXPECT_EQ(g.CellAt(box.min.x(), box.min.y()), c);
  }
  const Vector2d o = g.origin_m();
  const double x_end = o.x() + 0.3 * g.width(), y_end = o.y() + 0.3 * g.height();
  EXPECT_EQ(g.CellAt(o.x() - 1e-9, o.y()), kNoCell);
  EXPECT_EQ(g.CellAt(o.x(), o.y() - 1e-9), kNoCell);
  EXPECT_EQ(g.CellAt(x_end, o.y()), kNoCell);
  EXPECT_EQ(g.CellAt(x_end - 1e-9, o.y()), g.Id(g.width() - 1, 0));
  EXPECT_EQ(g.CellAt(o.x(), y_end), kNoCell);
  EXPECT_EQ(g.CellAt(1e30, 0), kNoCell);
  EXPECT_EQ(g.CellAt(-1e30, 0), kNoCell);
  EXPECT_EQ(g.CellAt(std::numeric_limits<double>::quiet_NaN(), o.y()), kNoCell);
}

TEST(NavigationGrid, DefaultFootprintIsTheSoupsBoundsInWholeCells) {
  {  // 10.0 / 0.5 = 20 exactly: 20 cells, not 21.
    scene::TriangleSoup soup;
    AddFloorAndCeiling(soup, -3.25f, 2.0f, 6.75f, 12.0f, 3);
    const NavigationGrid g = NavigationGrid::Build(soup, {}, 0.2);
    EXPECT_EQ(g.origin_m(), Vector2d(-3.25, 2.0));
    EXPECT_EQ(g.width(), 20);
    EXPECT_EQ(g.height(), 20);
    EXPECT_TRUE(g.free_cells().size() == 400u);
  }
  {  // 1.1f / 0.1 = 11.0000002: 11 cells (float rounding), 0.7 / 0.1 = 6.999…: 7.
    scene::TriangleSoup soup;
    AddFloorAndCeiling(soup, 0, 0, 1.1f, 0.7f, 3);
    scene::GridSpec spec;
    spec.cell_m = 0.1;
    const NavigationGrid g = NavigationGrid::Build(soup, spec, 0.2);
    EXPECT_EQ(g.width(), 11);
    EXPECT_EQ(g.height(), 7);
  }
  {  // 10.2 / 0.5 = 20.4: 21 columns; the last one is partly inside the soup, hence free.
    scene::TriangleSoup soup;
    AddFloorAndCeiling(soup, 0, 0, 10.2f, 5, 3);
    const NavigationGrid g = NavigationGrid::Build(soup, {}, 0.2);
    EXPECT_EQ(g.width(), 21);
    EXPECT_EQ(g.height(), 10);
    EXPECT_TRUE(OccupiedCells(g).empty());
  }
}

// The same walls with a floor whose west edge moves by float noise (δ of a few µm, as when a
// building is loaded two ways): the automatic origin is rounded to bounds_snap_m, so the cells
// do not change; without rounding (bounds_snap_m = 0), a 4 µm shift pushes the wall's faces
// 4 µm into the neighbouring columns, which then count as occupied (the negative control).
TEST(NavigationGrid, SnappedAutomaticBoundsAbsorbFloatNoise) {
  auto build = [](float dx, double snap_m) {
    scene::TriangleSoup soup;
    AddFloorAndCeiling(soup, dx, 0, 5, 5, 3);
    soup.AddBox({2.0f, 0, 0}, {2.5f, 5, 3}, soup.InternMaterial("wall"));
    scene::GridSpec spec;
    spec.bounds_snap_m = snap_m;
    return NavigationGrid::Build(soup, spec, 0.2);
  };
  const NavigationGrid reference = build(0, 1e-3);
  ASSERT_EQ(reference.width(), 10);
  ASSERT_EQ(reference.free_cells().size(), 90u);  // column 4 is the wall
  for (float dx : {-4e-6f, 4e-6f, -4e-4f, 4e-4f, -3e-7f}) {
    const NavigationGrid g = build(dx, 1e-3);
    EXPECT_EQ(g.origin_m(), Vector2d(0, 0)) << dx;
    EXPECT_EQ(g.width(), 10) << dx;
    EXPECT_EQ(g.occupancy(), reference.occupancy()) << dx;
  }
  const NavigationGrid unsnapped = build(-4e-6f, 0);
  EXPECT_NE(unsnapped.origin_m(), Vector2d(0, 0));
  EXPECT_EQ(unsnapped.free_cells().size(), 80u) << "the wall's east face now enters column 5";
  // Explicit bounds are never rounded.
  scene::TriangleSoup soup;
  AddFloorAndCeiling(soup, 0, 0, 5, 5, 3);
  scene::GridSpec spec;
  spec.bounds_min_m = Vector2d(-4e-6, 0);
  spec.bounds_max_m = Vector2d(5, 5);
  EXPECT_EQ(NavigationGrid::Build(soup, spec, 0.2).origin_m(), Vector2d(-4e-6, 0));
}

TEST(NavigationGrid, CellsOutsideTheSceneAreOccupied) {
  scene::TriangleSoup soup = EmptyRoom();  // [0, 5]²
  soup.AddBox({2.0f, 2.0f, 0}, {2.5f, 2.5f, 3}, soup.InternMaterial("wall"));
  {
    scene::GridSpec spec;
    spec.bounds_min_m = Vector2d(-1, -1);
    spec.bounds_max_m = Vector2d(6, 6);
    const NavigationGrid g = NavigationGrid::Build(soup, spec, 0.2);
    ASSERT_EQ(g.width(), 14);
    ASSERT_EQ(g.height(), 14);
    EXPECT_EQ(g.origin_m(), Vector2d(-1, -1));
    for (CellId c = 0; c < g.num_cells(); ++c) {
      const Eigen::Vector3d p = g.Centre_m(c);
      const bool outside = p.x() < 0 || p.x() > 5 || p.y() < 0 || p.y() > 5;
      const bool wall = g.CellAt(2.25, 2.25) == c;
      EXPECT_EQ(g.occupied(c), outside || wall) << "cell " << g.Coords(c).transpose();
    }
    EXPECT_EQ(g.free_cells().size(), 100u - 1u);
  }
  {  // Cells partly outside (columns 0 and 10 span 0.25 m of the scene) are decided by
     // geometry; the wall box now straddles columns 4 and 5.
    scene::GridSpec spec;
    spec.bounds_min_m = Vector2d(-0.25, 0);
    spec.bounds_max_m = Vector2d(5.25, 5);
    const NavigationGrid g = NavigationGrid::Build(soup, spec, 0.2);
    ASSERT_EQ(g.width(), 11);
    ASSERT_EQ(g.height(), 10);
    EXPECT_EQ(OccupiedCells(g), (std::vector<CellId>{g.Id(4, 4), g.Id(5, 4)}));
  }
  {  // Bounds inside the soup: a sub-grid, no outside cells.
    scene::GridSpec spec;
    spec.bounds_min_m = Vector2d(1, 1);
    spec.bounds_max_m = Vector2d(3, 3);
    const NavigationGrid g = NavigationGrid::Build(soup, spec, 0.2);
    EXPECT_EQ(g.width(), 4);
    EXPECT_EQ(OccupiedCells(g), (std::vector<CellId>{g.Id(2, 2)}));
  }
}

/// Runs `f` and returns the InputError's message ("" if none was thrown).
template <typename F>
std::string InputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(NavigationGrid, InvalidInputIsAnInputErrorNamingTheKey) {
  const scene::TriangleSoup soup = EmptyRoom();
  scene::GridSpec spec;
  spec.ref = scene::SourceRef{"rooms/office.yaml", 12, "grid"};
  for (double bad : {0.0, -0.5, std::numeric_limits<double>::quiet_NaN(),
                     std::numeric_limits<double>::infinity()}) {
    scene::GridSpec s = spec;
    s.cell_m = bad;
    const std::string msg = InputErrorOf([&] { NavigationGrid::Build(soup, s, 0.2); });
    EXPECT_NE(msg.find("rooms/office.yaml:12"), std::string::npos) << msg;
    EXPECT_NE(msg.find("grid.cell_m"), std::string::npos) << msg;
  }
  {  // A cell size far too small for the scene.
    scene::GridSpec s = spec;
    s.cell_m = 1e-5;
    const std::string msg = InputErrorOf([&] { NavigationGrid::Build(soup, s, 0.2); });
    EXPECT_NE(msg.find("grid.cell_m"), std::string::npos) << msg;
  }
  {
    scene::GridSpec s = spec;
    s.bounds_min_m = Vector2d(0, 3);
    s.bounds_max_m = Vector2d(5, 3);
    const std::string msg = InputErrorOf([&] { NavigationGrid::Build(soup, s, 0.2); });
    EXPECT_NE(msg.find("grid.bounds_max_m"), std::string::npos) << msg;
  }
  {
    const std::string msg = InputErrorOf([&] { NavigationGrid::Build(soup, spec, 0.0); });
    EXPECT_NE(msg.find("uav_radius_m"), std::string::npos) << msg;
  }
  {  // No geometry and no bounds: no footprint.
    const std::string msg =
        InputErrorOf([&] { NavigationGrid::Build(scene::TriangleSoup{}, spec, 0.2); });
    EXPECT_NE(msg.find("rooms/office.yaml:12"), std::string::npos) << msg;
  }
  // Valid input does not throw.
  EXPECT_EQ(InputErrorOf([&] { NavigationGrid::Build(soup, spec, 0.2); }), "");
}

TEST(NavigationGrid, NoGeometryButBoundsIsAllOccupied) {
  scene::GridSpec spec;
  spec.bounds_min_m = Vector2d(0, 0);
  spec.bounds_max_m = Vector2d(2, 1);
  const NavigationGrid g = NavigationGrid::Build(scene::TriangleSoup{}, spec, 0.2);
  EXPECT_EQ(g.num_cells(), 8);
  EXPECT_TRUE(g.free_cells().empty());
}

/// Möller–Trumbore: the distance t > 0 at which the ray o + t·d crosses triangle (a, b, c),
/// or a negative number.
double RayHit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& a,
              const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, p = d.cross(e2);
  const double det = e1.dot(p);
  if (det == 0) return -1;
  const Eigen::Vector3d s = o - a;
  const double u = s.dot(p) / det;
  if (u < 0 || u > 1) return -1;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = d.dot(q) / det;
  if (v < 0 || u + v > 1) return -1;
  return e2.dot(q) / det;
}

/// Reference inside test for closed, outward-oriented (possibly overlapping) solids: the
/// winding number of one ray in a random 3-D direction, i.e. the faces it leaves through
/// minus those it enters through, is ≥ 1.
bool InsideClosedSolids(const scene::TriangleSoup& soup, const Eigen::Vector3d& o,
                        const Eigen::Vector3d& d) {
  int winding = 0;
  for (const auto& tri : soup.triangles) {
    const Eigen::Vector3d a = soup.vertices[tri[0]].cast<double>(),
                          b = soup.vertices[tri[1]].cast<double>(),
                          c = soup.vertices[tri[2]].cast<double>();
    if (RayHit(o, d, a, b, c) > 0) winding += (b - a).cross(c - a).dot(d) > 0 ? 1 : -1;
  }
  return winding >= 1;
}

/// Adds the tetrahedron's four faces with outward normals.
void AddTetrahedron(scene::TriangleSoup& soup, const std::array<Vector3f, 4>& v,
                    scene::MaterialId m) {
  const int faces[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};
  for (const auto& f : faces) {
    const Vector3f &a = v[f[0]], &b = v[f[1]], &c = v[f[2]], &opposite = v[f[3]];
    if ((b - a).cross(c - a).dot(opposite - a) > 0)
      soup.AddTriangle(a, c, b, m);
    else
      soup.AddTriangle(a, b, c, m);
  }
}

TEST(NavigationGrid, FastBuildMatchesBruteForceReference) {
  // Closed, outward-oriented, often overlapping solids: random boxes (coordinates on a
  // 0.25 m lattice, so faces often lie on cell boundaries and boxes fill cells without any
  // triangle entering them), random tetrahedra, floor and ceiling slabs. The reference tests
  // every triangle against every cell box, and for a cell no triangle enters, casts one ray
  // in a random 3-D direction from a random point of the cell box (InsideClosedSolids).
  std::mt19937_64 rng(42);
  auto U = [&](double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(rng);
  };
  auto Lattice = [&](double lo, double hi) { return 0.25 * std::round(U(lo, hi) / 0.25); };
  int filled_total = 0;
  for (int trial = 0; trial < 24; ++trial) {
    scene::TriangleSoup soup;
    const scene::MaterialId m = soup.InternMaterial("x");
    const float x_max = static_cast<float>(Lattice(4, 9)), y_max = static_cast<float>(U(4, 9));
    soup.AddBox({-0.3f, 0.2f, -0.2f}, {x_max, y_max, 0}, m);
    soup.AddBox({-0.3f, 0.2f, 3}, {x_max, y_max, 3.2f}, m);
    for (int i = 0; i < 12; ++i) {
      const double x = Lattice(-1, x_max), y = Lattice(0, y_max);
      const double z = trial % 2 ? Lattice(0, 1.5) : U(0, 1.5);
      soup.AddBox(Vector3f(float(x), float(y), float(z)),
                  Vector3f(float(x + Lattice(0.25, 2)), float(y + Lattice(0.25, 2)),
                           float(z + Lattice(0.25, 2.5))),
                  m);
    }
    for (int i = 0; i < 12; ++i) {
      const Vector3f c(float(U(-1, x_max + 1)), float(U(0, y_max + 1)), float(U(0, 3)));
      std::array<Vector3f, 4> v;
      do {
        for (auto& p : v)
          p = c + Vector3f(float(U(-1.5, 1.5)), float(U(-1.5, 1.5)), float(U(-1.5, 1.5)));
      } while (std::abs((v[1] - v[0]).cross(v[2] - v[0]).dot(v[3] - v[0])) < 0.1f);
      AddTetrahedron(soup, v, m);
    }
    scene::GridSpec spec;
    spec.cell_m = trial % 3 == 0 ? 0.5 : (trial % 3 == 1 ? 0.25 : U(0.2, 0.7));
    spec.altitude_m = trial % 2 ? 1.5 : U(0.5, 2.5);
    if (trial % 4 == 1) {
      spec.bounds_min_m = Vector2d(-1.5, -0.5);
      spec.bounds_max_m = Vector2d(x_max + 1.0, y_max - 1.0);
    }
    const double r = trial % 2 ? 0.25 : U(0.05, 0.5);
    const NavigationGrid g = NavigationGrid::Build(soup, spec, r);

    const scene::Aabb bounds = soup.Bounds();
    auto vertex = [&](size_t t, int k) {
      return soup.vertices[soup.triangles[t][static_cast<size_t>(k)]].cast<double>().eval();
    };
    int occupied = 0, filled = 0;
    for (int y = 0; y < g.height(); ++y) {
      for (int x = 0; x < g.width(); ++x) {
        const Eigen::Vector3d lo(g.origin_m().x() + x * spec.cell_m,
                                 g.origin_m().y() + y * spec.cell_m, spec.altitude_m - r);
        const Eigen::Vector3d hi(lo.x() + spec.cell_m, lo.y() + spec.cell_m, spec.altitude_m + r);
        bool expected = !(lo.x() < bounds.max.x() && hi.x() > bounds.min.x() &&
                          lo.y() < bounds.max.y() && hi.y() > bounds.min.y());
        for (size_t t = 0; t < soup.num_triangles() && !expected; ++t)
          expected = BoxTriangleOverlap(lo, hi, vertex(t, 0), vertex(t, 1), vertex(t, 2));
        if (!expected) {
          const Eigen::Vector3d size = hi - lo;
          const Eigen::Vector3d o(lo.x() + U(0.1, 0.9) * size.x(), lo.y() + U(0.1, 0.9) * size.y(),
                                  lo.z() + U(0.1, 0.9) * size.z());
          const Eigen::Vector3d d = Eigen::Vector3d(U(-1, 1), U(-1, 1), U(-1, 1)).normalized();
          expected = InsideClosedSolids(soup, o, d);
          filled += expected;
        }
        occupied += expected;
        EXPECT_EQ(g.occupied(g.Id(x, y)), expected)
            << "trial " << trial << " cell (" << x << ", " << y << ")";
      }
    }
    // The scenes are mixed: neither empty nor solid.
    EXPECT_GT(occupied, g.num_cells() / 10) << trial;
    EXPECT_LT(occupied, g.num_cells() * 9 / 10) << trial;
    EXPECT_EQ(g.free_cells().size(), static_cast<size_t>(g.num_cells() - occupied));
    filled_total += filled;
  }
  // Cells inside solids that no triangle enters do occur, so the parity path is exercised.
  EXPECT_GT(filled_total, 20);
}

}  // namespace
}  // namespace drnsim::grid
