#include "drnsim/sensing/radar_cache.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>

#include "drnsim/core/error.h"
#include "drnsim/sensing/radar_noise.h"

namespace drnsim::sensing {

int AxisHeadingIndex(double heading_deg) {
  for (int k = 0; k < kNumAxisHeadings; ++k)  // the usual case, without fmod
    if (heading_deg == 90.0 * k) return k;
  double h = std::fmod(heading_deg, 360.0);
  if (h < 0) h += 360.0;
  for (int k = 0; k <= kNumAxisHeadings; ++k)
    if (std::abs(h - 90.0 * k) <= 1e-9) return k % kNumAxisHeadings;
  return -1;
}

int AxisHeadingOfAction(grid::Action a) {
  switch (a) {
    case grid::Action::kRight:
      return 0;
    case grid::Action::kUp:
      return 1;
    case grid::Action::kLeft:
      return 2;
    case grid::Action::kDown:
      return 3;
  }
  DRNSIM_DEMAND(false);
  return -1;
}

RadarCache RadarCache::Build(const RadarModel& model, const grid::NavigationGrid& grid,
                             int max_threads) {
  RadarCache cache;
  cache.model_ = &model;
  cache.grid_ = &grid;
  cache.noise_ = RadarNoise(model.params());
  cache.matrix_size_ = model.matrix_size();
  cache.slot_.assign(static_cast<size_t>(grid.num_cells()), -1);
  const auto& free = grid.free_cells();
  for (size_t i = 0; i < free.size(); ++i)
    cache.slot_[static_cast<size_t>(free[i])] = static_cast<int32_t>(i);
  const size_t n_entries = free.size() * kNumAxisHeadings;
  cache.energy_j_.assign(n_entries * cache.matrix_size_, 0.0);

  tbb::enumerable_thread_specific<RadarScratch> scratch;
  auto body = [&](const tbb::blocked_range<size_t>& range) {
    RadarScratch& s = scratch.local();
    for (size_t e = range.begin(); e != range.end(); ++e) {
      const grid::CellId c = free[e / kNumAxisHeadings];
      const int k = static_cast<int>(e % kNumAxisHeadings);
      std::span<double> out(cache.energy_j_.data() + e * cache.matrix_size_, cache.matrix_size_);
      model.Scan(grid.Centre_m(c), AxisHeadingDeg(k), s, out);
    }
  };
  const tbb::blocked_range<size_t> all(0, n_entries, 4);
  if (max_threads > 0) {
    tbb::task_arena arena(max_threads);
    arena.execute([&] { tbb::parallel_for(all, body); });
  } else {
    tbb::parallel_for(all, body);
  }
  return cache;
}

std::span<const double> RadarCache::Noiseless(grid::CellId c, int heading_index) const {
  DRNSIM_DEMAND(cached(c) && heading_index >= 0 && heading_index < kNumAxisHeadings);
  const size_t e = static_cast<size_t>(slot_[static_cast<size_t>(c)]) * kNumAxisHeadings +
                   static_cast<size_t>(heading_index);
  return {energy_j_.data() + e * matrix_size_, matrix_size_};
}

void RadarCache::NoiselessScan(grid::CellId c, double heading_deg, RadarScratch& scratch,
                               std::span<double> out) const {
  DRNSIM_DEMAND(out.size() == matrix_size_);
  const int k = AxisHeadingIndex(heading_deg);
  if (k >= 0 && cached(c)) {
    const auto m = Noiseless(c, k);
    std::copy(m.begin(), m.end(), out.begin());
  } else {
    DRNSIM_DEMAND(grid_->valid(c));
    model_->Scan(grid_->Centre_m(c), heading_deg, scratch, out);
  }
}

void RadarCache::NoisyScan(grid::CellId c, double heading_deg, RandomStream& rng,
                           RadarScratch& scratch, std::span<double> out) const {
  DRNSIM_DEMAND(out.size() == matrix_size_);
  const int k = AxisHeadingIndex(heading_deg);
  if (k >= 0 && cached(c)) {
    noise_.Add(Noiseless(c, k), rng, out);
  } else {
    NoiselessScan(c, heading_deg, scratch, out);
    noise_.Add(out, rng, out);
  }
}

}  // namespace drnsim::sensing
