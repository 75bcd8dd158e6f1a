// Physics benchmarks (docs/performance.md, "Physics and traversability"): Bullet sphere sweeps
// per second on willowgarage, and the traversability cache build (grid::Traversability, one
// sweep per pair of neighbouring free cells) for each real scene.
//
// Sweeps: random moves between neighbouring free-cell centres at the flight altitude (the
// moves the cache sweeps, UAV radius 0.2 m; all open on the real scenes), and, beside them,
// moves from a free-cell centre into an occupied neighbour (most end in a contact), cycled in a
// fixed shuffled order. Scenes come from scenes/*.yaml through GridModel::Load.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "drnsim/grid/grid_model.h"
#include "drnsim/grid/navigation_grid.h"
#include "drnsim/grid/traversability.h"
#include "drnsim/physics/collision_world.h"

namespace {

using namespace drnsim;

const char* const kScenes[] = {"willowgarage", "cpr_office", "hector_small_indoor",
                               "willow_laser_map"};

struct SceneSetup {
  std::shared_ptr<const grid::GridModel> model;
  std::unique_ptr<physics::CollisionWorld> world;
  std::vector<std::pair<Eigen::Vector3d, Eigen::Vector3d>> open_moves, wall_moves;
  int64_t num_sweeps = 0;  ///< pairs of neighbouring free cells (one sweep each in the cache)
};

const SceneSetup& Scene(const std::string& name) {
  static std::map<std::string, SceneSetup> cache;
  auto it = cache.find(name);
  if (it != cache.end()) return it->second;
  SceneSetup s;
  s.model = grid::GridModel::Load(std::string(DRNSIM_SOURCE_DIR) + "/scenes/" + name + ".yaml");
  s.world = std::make_unique<physics::CollisionWorld>(s.model->soup());
  const grid::NavigationGrid& g = s.model->grid();
  for (grid::CellId c : g.free_cells())
    for (int a = 0; a < grid::kNumActions; ++a) {
      const grid::CellId n = g.Neighbour(c, static_cast<grid::Action>(a));
      if (n == grid::kNoCell) continue;
      (g.occupied(n) ? s.wall_moves : s.open_moves).push_back({g.Centre_m(c), g.Centre_m(n)});
      if (!g.occupied(n) && (a == 0 || a == 2)) ++s.num_sweeps;  // +x, +y as the cache
    }
  std::mt19937_64 rng(7);
  for (auto* moves : {&s.open_moves, &s.wall_moves})
    for (size_t i = moves->size(); i > 1; --i) std::swap((*moves)[i - 1], (*moves)[rng() % i]);
  return cache.emplace(name, std::move(s)).first->second;
}

// One Sweep() per iteration; state.range(0): 0 = between free cells, 1 = into occupied cells.
void BM_Sweep(benchmark::State& state) {
  const SceneSetup& s = Scene("willowgarage");
  const auto& moves = state.range(0) ? s.wall_moves : s.open_moves;
  const double r = s.model->grid().uav_radius_m();
  size_t i = 0;
  int64_t hits = 0;
  for (auto _ : state) {
    const auto& m = moves[i];
    const physics::SweepHit h = s.world->Sweep(m.first, m.second, r);
    benchmark::DoNotOptimize(h.fraction);
    hits += h.hit;
    if (++i == moves.size()) i = 0;
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["hit_fraction"] =
      static_cast<double>(hits) / static_cast<double>(state.iterations());
  state.SetLabel(std::string("willowgarage, ") +
                 (state.range(0) ? "into occupied cells" : "free → free") + ", items = sweeps");
}
BENCHMARK(BM_Sweep)->ArgName("into_wall")->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// The whole traversability cache of a scene (on the calling thread), wall time.
void BM_TraversabilityBuild(benchmark::State& state) {
  const SceneSetup& s = Scene(kScenes[state.range(0)]);
  const grid::NavigationGrid& g = s.model->grid();
  int blocked = 0;
  for (auto _ : state) {
    grid::Traversability t(g, *s.world, g.uav_radius_m());
    blocked = t.NumBlockedBetweenFreeCells();
    benchmark::DoNotOptimize(blocked);
  }
  state.SetItemsProcessed(state.iterations() * s.num_sweeps);
  state.counters["free_cells"] = static_cast<double>(g.free_cells().size());
  state.counters["sweeps"] = static_cast<double>(s.num_sweeps);
  state.counters["blocked"] = blocked;
  state.SetLabel(std::string(kScenes[state.range(0)]) + ", items = sweeps");
}
BENCHMARK(BM_TraversabilityBuild)
    ->ArgName("scene")
    ->DenseRange(0, 3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The Bullet world itself (BVH triangle mesh over the soup), built before the cache.
void BM_CollisionWorldBuild(benchmark::State& state) {
  const SceneSetup& s = Scene(kScenes[state.range(0)]);
  for (auto _ : state) {
    physics::CollisionWorld w(s.model->soup());
    benchmark::DoNotOptimize(w.num_triangles());
  }
  state.counters["triangles"] = static_cast<double>(s.model->soup().num_triangles());
  state.SetLabel(kScenes[state.range(0)]);
}
BENCHMARK(BM_CollisionWorldBuild)
    ->ArgName("scene")
    ->DenseRange(0, 3)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
