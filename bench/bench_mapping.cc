// Mapping benchmarks (docs/performance.md, "Mapping"): one scan into an OccupancyBelief through
// the footprint cache (grid mode) and through the uncached footprints (flight mode), Reset, the
// team fusion, IS, the footprint cache build, and an OctoMap scan insertion, on the paper-single
// plan (spec §2: 20 × 20 cells of 0.5 m) and on a large empty hall.
//
// Scans are made without the radar: each beam returns at the entry range of the first truly
// occupied cell its axis crosses (no return past the max range), so footprints are as long as
// the building makes them.
#include <benchmark/benchmark.h>

#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "drnsim/grid/navigation_grid.h"
#include "drnsim/mapping/beam_footprint.h"
#include "drnsim/mapping/image_similarity.h"
#include "drnsim/mapping/occupancy_belief.h"
#include "drnsim/mapping/octo_map.h"
#include "drnsim/scene/triangle_soup.h"

namespace {

using namespace drnsim;
using mapping::BeamFootprintCache;
using mapping::BeamFootprints;
using mapping::MappingParams;
using mapping::OccupancyBelief;

const std::vector<std::string> kPaperSingle = {
    "####################", "#.......#..........#", "#.......#..........#", "#.......#.....S....#",
    "#.......#..........#", "#.......#..........#", "#.......######..####", "#..................#",
    "#..................#", "#####..#####.......#", "#..........#....D..#", "#..C.......#.......#",
    "#..........#...#####", "#..........#.......#", "#..................#", "#..................#",
    "#..................#", "#..A...........B...#", "#..................#", "####################"};

/// The paper-single plan (walls as 0.5 m boxes) or, for n > 0, an empty n × n hall walled round.
grid::NavigationGrid MakeGrid(int n) {
  const bool paper = n == 0;
  if (paper) n = 20;
  scene::TriangleSoup soup;
  const auto wall = soup.InternMaterial("wall");
  const float side = 0.5f * static_cast<float>(n);
  soup.AddQuad({0, 0, 0}, {side, 0, 0}, {side, side, 0}, {0, side, 0}, wall);
  for (int y = 0; y < n; ++y)
    for (int x = 0; x < n; ++x) {
      const bool w = paper
                         ? kPaperSingle[static_cast<size_t>(19 - y)][static_cast<size_t>(x)] == '#'
                         : (x == 0 || y == 0 || x == n - 1 || y == n - 1);
      if (w) soup.AddBox({0.5f * x, 0.5f * y, 0}, {0.5f * (x + 1), 0.5f * (y + 1), 3}, wall);
    }
  return grid::NavigationGrid::Build(soup, {}, 0.2);
}

/// The scan from `cell` looking along `heading`: per beam, the entry range of the first
/// occupied cell on the axis.
sensing::ScanVector GridScan(const grid::NavigationGrid& g, const BeamFootprintCache& cache,
                             grid::CellId cell, grid::Action heading, int num_beams) {
  sensing::ScanVector s;
  s.range_m.assign(static_cast<size_t>(num_beams), sensing::ScanVector::kNoReturn);
  const Eigen::Vector2i xy = g.Coords(cell);
  for (int b = 0; b < num_beams; ++b) {
    double best = 1e300;
    for (const auto& e : cache.heading(heading).beam(b)) {
      const grid::CellId c = g.Id(xy.x() + e.dx, xy.y() + e.dy);
      if (e.on_axis() && (c == grid::kNoCell || g.occupied(c)) && e.axis_in_m < best)
        best = e.axis_in_m;
    }
    if (best < 1e299) s.range_m[static_cast<size_t>(b)] = best;
  }
  return s;
}

struct Fixture {
  explicit Fixture(int n) : grid(MakeGrid(n)), cache(grid, radar, params) {
    std::mt19937 rng(1);
    for (int i = 0; i < 256; ++i) {
      const grid::CellId c = grid.free_cells()[rng() % grid.free_cells().size()];
      const auto a = static_cast<grid::Action>(rng() % 4);
      cells.push_back(c);
      headings.push_back(a);
      scans.push_back(GridScan(grid, cache, c, a, radar.num_beams));
    }
  }
  scene::RadarParams radar;
  MappingParams params;
  grid::NavigationGrid grid;
  BeamFootprintCache cache;
  std::vector<grid::CellId> cells;
  std::vector<grid::Action> headings;
  std::vector<sensing::ScanVector> scans;
};

Fixture& Get(int n) {
  static Fixture paper(0), hall(200);
  return n == 0 ? paper : hall;
}

void SetLabel(benchmark::State& state, const Fixture& f) {
  state.SetLabel(std::to_string(f.grid.width()) + "x" + std::to_string(f.grid.height()));
}

// One scan, grid mode (cache). Scans cycle over 256 random (free cell, heading) poses; the
// belief is reset every 150 scans (an episode of K = 150 steps).
void BM_UpdateCached(benchmark::State& state) {
  Fixture& f = Get(static_cast<int>(state.range(0)));
  OccupancyBelief b(f.grid, f.radar, f.params);
  size_t k = 0, updated = 0;
  for (auto _ : state) {
    const auto u = b.Update(f.cache, f.cells[k % 256], f.headings[k % 256], f.scans[k % 256]);
    updated += static_cast<size_t>(u.num_updated);
    benchmark::DoNotOptimize(u.mapping_reward);
    if (++k % 150 == 0) b.Reset();
  }
  state.counters["cells_per_scan"] =
      benchmark::Counter(static_cast<double>(updated) / static_cast<double>(state.iterations()));
  SetLabel(state, f);
}
BENCHMARK(BM_UpdateCached)->Arg(0)->Arg(200);

// One scan, flight mode: footprints at an arbitrary pose (the cell centre, yaw + 1°) + update.
void BM_UpdateUncached(benchmark::State& state) {
  Fixture& f = Get(static_cast<int>(state.range(0)));
  OccupancyBelief b(f.grid, f.radar, f.params);
  BeamFootprints fp;
  size_t k = 0;
  for (auto _ : state) {
    const size_t i = k % 256;
    mapping::UavPose pose = mapping::PoseAtCell(f.grid, f.cells[i], f.headings[i]);
    pose.yaw_rad += std::numbers::pi / 180.0;
    const grid::CellId at = mapping::ComputeBeamFootprints(f.grid, pose, f.radar, f.params, fp);
    benchmark::DoNotOptimize(b.Update(fp, at, f.scans[i]).mapping_reward);
    if (++k % 150 == 0) b.Reset();
  }
  SetLabel(state, f);
}
BENCHMARK(BM_UpdateUncached)->Arg(0);

void BM_Reset(benchmark::State& state) {
  Fixture& f = Get(static_cast<int>(state.range(0)));
  OccupancyBelief b(f.grid, f.radar, f.params);
  for (auto _ : state) {
    b.Reset();
    benchmark::DoNotOptimize(b.log_odds().data());
  }
  SetLabel(state, f);
}
BENCHMARK(BM_Reset)->Arg(0)->Arg(200);

// Team fusion of M = 2 beliefs + IS of the team map (the per-step IS-vs-time figure).
void BM_FuseAndIs(benchmark::State& state) {
  Fixture& f = Get(static_cast<int>(state.range(0)));
  OccupancyBelief a(f.grid, f.radar, f.params), b(f.grid, f.radar, f.params);
  for (int i = 0; i < 100; ++i) {
    a.Update(f.cache, f.cells[static_cast<size_t>(i)], f.headings[static_cast<size_t>(i)],
             f.scans[static_cast<size_t>(i)]);
    b.Update(f.cache, f.cells[static_cast<size_t>(i + 100)],
             f.headings[static_cast<size_t>(i + 100)], f.scans[static_cast<size_t>(i + 100)]);
  }
  const std::vector<const OccupancyBelief*> team = {&a, &b};
  std::vector<double> fused(static_cast<size_t>(f.grid.num_cells()));
  mapping::ImageSimilarityEvaluator eval(f.grid);
  for (auto _ : state) {
    mapping::FuseTeamLogOdds(team, fused);
    benchmark::DoNotOptimize(eval.EvaluateLogOdds(fused).total());
  }
  SetLabel(state, f);
}
BENCHMARK(BM_FuseAndIs)->Arg(0)->Arg(200);

void BM_CacheBuild(benchmark::State& state) {
  Fixture& f = Get(0);
  for (auto _ : state) {
    BeamFootprintCache c(f.grid, f.radar, f.params);
    benchmark::DoNotOptimize(&c);
  }
  size_t entries = 0;
  for (int a = 0; a < grid::kNumActions; ++a)
    entries += f.cache.heading(static_cast<grid::Action>(a)).entries().size();
  state.counters["entries"] = static_cast<double>(entries);
  state.counters["bytes"] = static_cast<double>(entries * sizeof(mapping::FootprintEntry));
}
BENCHMARK(BM_CacheBuild)->Unit(benchmark::kMicrosecond);

// One scan into an OctoMap at 0.1 m (the UAV's tree and the team tree), trees reset every 150.
void BM_OctoMapInsert(benchmark::State& state) {
  Fixture& f = Get(0);
  mapping::OctoMapper om(f.grid, f.radar, f.params, 1);
  size_t k = 0;
  for (auto _ : state) {
    const size_t i = k % 256;
    om.Insert(0, mapping::PoseAtCell(f.grid, f.cells[i], f.headings[i]), f.scans[i]);
    if (++k % 150 == 0) om.Reset();
  }
  state.counters["team_nodes"] = static_cast<double>(om.team_tree().size());
}
BENCHMARK(BM_OctoMapInsert)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
