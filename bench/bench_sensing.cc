// Radar benchmarks (docs/performance.md, "Sensing (radar)"): traced scans of the full ray fan
// beside the bare Embree rate of the very same rays (RayScene::ClosestHits alone), cached
// noisy scans beside the scalar one-bin-at-a-time draw (alone and interleaved in one
// benchmark), the noise kernels, the noise draw alone, and the cache build.
//
// Scene: scenes/willowgarage.yaml when it exists, else paper-single. Cached scans always use
// paper-single (a willowgarage cache is ≈ 8 k cells × 4 headings × 10 KB).
#include <benchmark/benchmark.h>

#include <ctime>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "bench_timing.h"
#include "drnsim/core/random.h"
#include "drnsim/grid/grid_model.h"
#include "drnsim/sensing/radar.h"
#include "drnsim/sensing/radar_cache.h"
#include "drnsim/sensing/radar_noise.h"

namespace {

using namespace drnsim;
using namespace drnsim::sensing;

const std::string kWillowgarage = std::string(DRNSIM_SOURCE_DIR) + "/scenes/willowgarage.yaml";

struct TracedSetup {
  std::shared_ptr<const grid::GridModel> model;
  std::unique_ptr<RadarModel> radar;
  std::vector<Eigen::Vector3d> poses;  // up to 64 free-cell centres spread over the grid
};

const TracedSetup& Traced() {
  static const TracedSetup s = [] {
    TracedSetup t;
    t.model = grid::GridModel::Load(std::filesystem::exists(kWillowgarage) ? kWillowgarage
                                                                           : "paper-single");
    t.radar = std::make_unique<RadarModel>(RadarModel::ForGrid(*t.model));
    const auto& free = t.model->grid().free_cells();
    const size_t step = std::max<size_t>(1, free.size() / 64);
    for (size_t i = 0; i < free.size() && t.poses.size() < 64; i += step)
      t.poses.push_back(t.model->grid().Centre_m(free[i]));
    return t;
  }();
  return s;
}

struct CachedSetup {
  std::shared_ptr<const grid::GridModel> model;
  std::unique_ptr<RadarModel> radar;
  std::unique_ptr<RadarCache> cache;
};

const CachedSetup& Cached() {
  static const CachedSetup s = [] {
    CachedSetup c;
    c.model = grid::GridModel::Load("paper-single");
    c.radar = std::make_unique<RadarModel>(RadarModel::ForGrid(*c.model));
    c.cache = std::make_unique<RadarCache>(RadarCache::Build(*c.radar, c.model->grid()));
    return c;
  }();
  return s;
}

// A traced scan (fill the fan, ClosestHits, deposit into the 25 × 50 matrix), cycling over
// poses and the four headings.
void BM_RadarTracedScan(benchmark::State& state) {
  const TracedSetup& t = Traced();
  RadarScratch scratch;
  std::vector<double> out(t.radar->matrix_size());
  size_t i = 0;
  for (auto _ : state) {
    t.radar->Scan(t.poses[i % t.poses.size()], 90.0 * (i % 4), scratch, out);
    benchmark::DoNotOptimize(out.data());
    ++i;
  }
  state.SetItemsProcessed(state.iterations() * t.radar->fan().num_rays());
  state.SetLabel(t.model->spec().name + ", items = rays");
}
BENCHMARK(BM_RadarTracedScan)->Unit(benchmark::kMillisecond);

// The same rays as BM_RadarTracedScan (pre-built for every pose and heading), through
// RayScene::ClosestHits alone: the bare Embree rate the tracer is compared with.
void BM_RadarBareRays(benchmark::State& state) {
  const TracedSetup& t = Traced();
  const size_t n_sets = t.poses.size() * 4;
  std::vector<std::vector<geometry::Ray>> sets(n_sets);
  for (size_t k = 0; k < n_sets; ++k) {
    sets[k].resize(static_cast<size_t>(t.radar->fan().num_rays()));
    t.radar->FanRays(t.poses[k % t.poses.size()], 90.0 * (k % 4), sets[k]);
  }
  std::vector<geometry::Hit> hits(sets[0].size());
  size_t i = 0;
  for (auto _ : state) {
    t.model->rays().ClosestHits(sets[i % n_sets], hits);
    benchmark::DoNotOptimize(hits.data());
    ++i;
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(hits.size()));
  state.SetLabel(t.model->spec().name + ", items = rays");
}
BENCHMARK(BM_RadarBareRays)->Unit(benchmark::kMillisecond);

// A cached noisy scan: the cached noiseless matrix + the exact noise draw of every bin (the
// whole 25 × 50 matrix, kAuto kernel), cycling over free cells and the four headings.
void BM_RadarCachedNoisyScan(benchmark::State& state) {
  const CachedSetup& c = Cached();
  const auto& free = c.model->grid().free_cells();
  RadarScratch scratch;
  std::vector<double> out(c.cache->matrix_size());
  RandomStream rng(1, {0, 0, static_cast<uint64_t>(StreamPurpose::kRadarNoise)});
  size_t i = 0;
  for (auto _ : state) {
    c.cache->NoisyScan(free[i % free.size()], 90.0 * (i % 4), rng, scratch, out);
    benchmark::DoNotOptimize(out.data());
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(std::string("paper-single, items = scans, kernel ") +
                 (NoiseKernelAvailable(NoiseKernel::kAvx2) ? "avx2" : "portable"));
}
BENCHMARK(BM_RadarCachedNoisyScan)->Unit(benchmark::kMicrosecond);

// The reference: the same cached matrices drawn one bin at a time (NoiseKernel::kScalar: a
// ziggurat normal, Marsaglia–Tsang and a square root per bin, in bin order, the stream in
// registers), i.e. how AddRadarNoise drew before the block kernels.
void ScalarNoisyScan(const RadarNoise& noise, std::span<const double> clean, RandomStream& rng,
                     std::span<double> out) {
  noise.Add(clean, rng, out, NoiseKernel::kScalar);
}

// The noise draw of the cached matrices through one kernel (range(0): 0 avx2, 1 portable,
// 2 the scalar reference above); the same cells and headings as BM_RadarCachedNoisyScan.
void BM_NoiseKernel(benchmark::State& state) {
  const CachedSetup& c = Cached();
  const int which = static_cast<int>(state.range(0));
  if (which == 0 && !NoiseKernelAvailable(NoiseKernel::kAvx2)) {
    state.SkipWithError("no AVX2 on this CPU");
    return;
  }
  const RadarNoise noise(c.radar->params());
  const auto& free = c.model->grid().free_cells();
  std::vector<double> out(c.cache->matrix_size());
  RandomStream rng(3, {0, 0, static_cast<uint64_t>(StreamPurpose::kRadarNoise)});
  size_t i = 0;
  for (auto _ : state) {
    const auto clean = c.cache->Noiseless(free[i % free.size()], static_cast<int>(i % 4));
    if (which == 2)
      ScalarNoisyScan(noise, clean, rng, out);
    else
      noise.Add(clean, rng, out, which == 0 ? NoiseKernel::kAvx2 : NoiseKernel::kPortable);
    benchmark::DoNotOptimize(out.data());
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel(which == 0   ? "avx2, items = scans"
                 : which == 1 ? "portable, items = scans"
                              : "scalar reference, items = scans");
}
BENCHMARK(BM_NoiseKernel)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// This thread's CPU time (s).
// BM_RadarCachedNoisyScan and the scalar reference alternated inside one benchmark (batches of
// 16 scans, each timed in thread CPU time), so that the host's drift cancels out of the ratio.
// Counters: scan_us and reference_us per scan, and speedup = reference / scan.
void BM_NoisyScanPaired(benchmark::State& state) {
  const CachedSetup& c = Cached();
  const RadarNoise noise(c.radar->params());
  const auto& free = c.model->grid().free_cells();
  RadarScratch scratch;
  std::vector<double> out(c.cache->matrix_size());
  RandomStream rng(4, {0, 0, static_cast<uint64_t>(StreamPurpose::kRadarNoise)});
  size_t i = 0, j = 0;
  constexpr int kBatch = 16;
  auto run_fast = [&] {
    for (int b = 0; b < kBatch; ++b, ++i) {
      c.cache->NoisyScan(free[i % free.size()], 90.0 * (i % 4), rng, scratch, out);
      benchmark::DoNotOptimize(out.data());
    }
  };
  auto run_ref = [&] {
    for (int b = 0; b < kBatch; ++b, ++j) {
      ScalarNoisyScan(noise, c.cache->Noiseless(free[j % free.size()], static_cast<int>(j % 4)),
                      rng, out);
      benchmark::DoNotOptimize(out.data());
    }
  };
  const auto [fast_s, ref_s] = bench::RunPaired(state, run_fast, run_ref);
  const double scans = static_cast<double>(state.iterations()) * kBatch;
  state.counters["scan_us"] = 1e6 * fast_s / scans;
  state.counters["reference_us"] = 1e6 * ref_s / scans;
  state.counters["speedup"] = ref_s / fast_s;
  state.SetLabel("paper-single, 16 + 16 scans per iteration");
}
BENCHMARK(BM_NoisyScanPaired)->Unit(benchmark::kMicrosecond);

// What a noisy grid-mode step spends in the radar: the cached noisy scan + its scan vector.
void BM_RadarNoisyScanVector(benchmark::State& state) {
  const CachedSetup& c = Cached();
  const auto& free = c.model->grid().free_cells();
  RadarScratch scratch;
  std::vector<double> out(c.cache->matrix_size());
  ScanVector v;
  RandomStream rng(5, {0, 0, static_cast<uint64_t>(StreamPurpose::kRadarNoise)});
  size_t i = 0;
  for (auto _ : state) {
    c.cache->NoisyScan(free[i % free.size()], 90.0 * (i % 4), rng, scratch, out);
    ComputeScanVector(c.radar->params(), out, v);
    benchmark::DoNotOptimize(v.range_m.data());
    ++i;
  }
  state.SetItemsProcessed(state.iterations());
  state.SetLabel("paper-single, items = scans");
}
BENCHMARK(BM_RadarNoisyScanVector)->Unit(benchmark::kMicrosecond);

// The noise draw alone (AddRadarNoise, including its per-call set-up) on a noise-only matrix
// and on a cached scene matrix.
void BM_AddRadarNoise(benchmark::State& state) {
  const CachedSetup& c = Cached();
  const auto clean = state.range(0) ? c.cache->Noiseless(c.model->grid().free_cells()[100], 0)
                                    : std::span<const double>();
  std::vector<double> zero(c.cache->matrix_size(), 0.0), out(zero.size());
  const std::span<const double> in = state.range(0) ? clean : std::span<const double>(zero);
  RandomStream rng(2, {0, 0, static_cast<uint64_t>(StreamPurpose::kRadarNoise)});
  for (auto _ : state) {
    AddRadarNoise(c.radar->params(), in, rng, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(out.size()));
  state.SetLabel(state.range(0) ? "scene matrix, items = bins" : "noise only, items = bins");
}
BENCHMARK(BM_AddRadarNoise)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// Building paper-single's cache (free cells × 4 headings) on one thread.
void BM_RadarCacheBuild1Thread(benchmark::State& state) {
  const CachedSetup& c = Cached();
  for (auto _ : state) {
    RadarCache cache = RadarCache::Build(*c.radar, c.model->grid(), 1);
    benchmark::DoNotOptimize(cache.memory_bytes());
  }
  state.SetItemsProcessed(state.iterations() *
                          static_cast<int64_t>(c.model->grid().free_cells().size() * 4));
  state.SetLabel("paper-single, items = scans");
}
BENCHMARK(BM_RadarCacheBuild1Thread)->Unit(benchmark::kMillisecond)->Iterations(2);

}  // namespace

BENCHMARK_MAIN();
