// Reachability (docs/grid.md, "Reachability"): components of the free cells under the moves the
// geometry leaves open, counted by hand on small plans, and split by a wall that occupies no cell
// (so a flood fill over occupancy alone, the natural wrong implementation, would fail).
#include "drnsim/grid/reachability.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "drnsim/physics/collision_world.h"

namespace drnsim::grid {
namespace {

constexpr double kRadius = 0.2;
constexpr float kCell = 0.5f;

// Rows top to bottom, '#' = a 0.5 m wall box 3 m tall, '.' = free.
scene::TriangleSoup PlanSoup(const std::vector<std::string>& rows) {
  scene::TriangleSoup soup;
  const scene::MaterialId wall = soup.InternMaterial("wall");
  const int h = static_cast<int>(rows.size());
  for (int r = 0; r < h; ++r)
    for (int x = 0; x < static_cast<int>(rows[static_cast<size_t>(r)].size()); ++x)
      if (rows[static_cast<size_t>(r)][static_cast<size_t>(x)] == '#') {
        const int y = h - 1 - r;
        soup.AddBox({x * kCell, y * kCell, 0}, {(x + 1) * kCell, (y + 1) * kCell, 3}, wall);
      }
  return soup;
}

// Three regions by hand: room A (2 × 3 = 6 cells), room B (4 + 2 + 1 = 7 cells), pocket (1 cell).
const std::vector<std::string> kRooms = {
    "#########",  //
    "#..#....#",  //
    "#..#.##.#",  //
    "#..#.#.##",  //
    "#########",
};

struct Built {
  scene::TriangleSoup soup;
  NavigationGrid grid;
  physics::CollisionWorld world;
  Traversability moves;
  explicit Built(scene::TriangleSoup s)
      : soup(std::move(s)),
        grid(NavigationGrid::Build(soup, scene::GridSpec{}, kRadius)),
        world(soup),
        moves(grid, world, kRadius) {}
};

TEST(Reachability, ComponentsOfThreeRegionsCountedByHand) {
  const Built b(PlanSoup(kRooms));
  ASSERT_EQ(b.grid.width(), 9);
  ASSERT_EQ(b.grid.height(), 5);
  ASSERT_EQ(b.grid.free_cells().size(), 14u);
  const CellId in_a = b.grid.Id(1, 3), in_b = b.grid.Id(4, 1), pocket = b.grid.Id(6, 1);
  const CellId starts[] = {in_a};
  const Reachability r = ComputeReachability(b.grid, b.moves, starts);
  ASSERT_EQ(r.num_components(), 3);
  EXPECT_EQ(r.num_reachable, 6);
  EXPECT_EQ(r.num_unreachable, 8);
  EXPECT_TRUE(r.reachable(in_a));
  EXPECT_TRUE(r.reachable(b.grid.Id(2, 1)));
  EXPECT_FALSE(r.reachable(in_b));
  EXPECT_FALSE(r.reachable(pocket));
  EXPECT_FALSE(r.reachable(b.grid.Id(3, 2))) << "a wall cell";
  EXPECT_EQ(r.component[static_cast<size_t>(b.grid.Id(3, 2))], Reachability::kNoComponent);
  EXPECT_TRUE(r.Connected(in_b, b.grid.Id(7, 2)));
  EXPECT_FALSE(r.Connected(in_b, pocket));
  EXPECT_FALSE(r.Connected(in_a, in_b));
  // Sizes by hand, whatever the component numbering.
  EXPECT_EQ(r.component_size[static_cast<size_t>(r.component[static_cast<size_t>(in_a)])], 6);
  EXPECT_EQ(r.component_size[static_cast<size_t>(r.component[static_cast<size_t>(in_b)])], 7);
  EXPECT_EQ(r.component_size[static_cast<size_t>(r.component[static_cast<size_t>(pocket)])], 1);

  // Starts in A and B: only the pocket is left out.
  const CellId two[] = {in_a, in_b};
  const Reachability r2 = ComputeReachability(b.grid, b.moves, two);
  EXPECT_EQ(r2.num_reachable, 13);
  EXPECT_EQ(r2.num_unreachable, 1);
}

// Property on any plan: every open move joins cells of one component, every free cell has one.
TEST(Reachability, OpenMovesNeverCrossComponents) {
  const Built b(PlanSoup(kRooms));
  const CellId starts[] = {b.grid.Id(1, 3)};
  const Reachability r = ComputeReachability(b.grid, b.moves, starts);
  int total = 0;
  for (int s : r.component_size) total += s;
  EXPECT_EQ(total, static_cast<int>(b.grid.free_cells().size()));
  for (const CellId c : b.grid.free_cells())
    for (int a = 0; a < kNumActions; ++a)
      if (!b.moves.IsBlocked(c, static_cast<Action>(a))) {
        EXPECT_TRUE(r.Connected(c, b.grid.Neighbour(c, static_cast<Action>(a))));
      }
}

// A 3 m × 2 m room split at x = 1.5 m by a zero-thickness wall on a cell boundary: every cell
// is free (touching is not occupying), yet no move crosses, so there are two components — an
// occupancy flood fill would say one.
TEST(Reachability, AWallOnACellBoundarySplitsFreeCells) {
  scene::TriangleSoup soup;
  const scene::MaterialId m = soup.InternMaterial("wall");
  soup.AddQuad({0, 0, 0}, {3, 0, 0}, {3, 2, 0}, {0, 2, 0}, m);
  soup.AddQuad({0, 0, 3}, {0, 2, 3}, {3, 2, 3}, {3, 0, 3}, m);
  soup.AddQuad({1.5f, 0, 0}, {1.5f, 2, 0}, {1.5f, 2, 3}, {1.5f, 0, 3}, m);
  const Built b(std::move(soup));
  ASSERT_EQ(b.grid.free_cells().size(), 24u);
  const CellId starts[] = {b.grid.Id(0, 0)};
  const Reachability r = ComputeReachability(b.grid, b.moves, starts);
  EXPECT_EQ(r.num_components(), 2);
  EXPECT_EQ(r.num_reachable, 12);
  EXPECT_EQ(r.num_unreachable, 12);
  EXPECT_TRUE(r.reachable(b.grid.Id(2, 3)));
  EXPECT_FALSE(r.reachable(b.grid.Id(3, 0)));
}

// Distances by hand in room B of kRooms: from (4, 1) up the west column, along the top row and
// down the east column; the pocket and room A are never reached.
TEST(Reachability, MoveDistancesCountedByHand) {
  const Built b(PlanSoup(kRooms));
  const CellId sources[] = {b.grid.Id(4, 1)};
  const std::vector<int32_t> d = MoveDistances(b.grid, b.moves, sources);
  EXPECT_EQ(d[static_cast<size_t>(b.grid.Id(4, 1))], 0);
  EXPECT_EQ(d[static_cast<size_t>(b.grid.Id(4, 3))], 2);
  EXPECT_EQ(d[static_cast<size_t>(b.grid.Id(7, 3))], 5);
  EXPECT_EQ(d[static_cast<size_t>(b.grid.Id(7, 2))], 6);
  EXPECT_EQ(d[static_cast<size_t>(b.grid.Id(6, 1))], -1) << "the pocket";
  EXPECT_EQ(d[static_cast<size_t>(b.grid.Id(1, 1))], -1) << "room A";
  EXPECT_EQ(d[static_cast<size_t>(b.grid.Id(3, 2))], -1) << "a wall";
  // Two sources: each cell takes the nearer one.
  const CellId two[] = {b.grid.Id(4, 1), b.grid.Id(7, 2)};
  const std::vector<int32_t> d2 = MoveDistances(b.grid, b.moves, two);
  EXPECT_EQ(d2[static_cast<size_t>(b.grid.Id(7, 3))], 1);
  EXPECT_EQ(d2[static_cast<size_t>(b.grid.Id(5, 3))], 3);
}

TEST(Reachability, AStartInAWallIsAnInternalError) {
  const Built b(PlanSoup(kRooms));
  const CellId starts[] = {b.grid.Id(0, 0)};
  EXPECT_THROW(ComputeReachability(b.grid, b.moves, starts), std::logic_error);
}

}  // namespace
}  // namespace drnsim::grid
