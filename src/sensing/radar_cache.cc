#include "drnsim/sensing/radar_cache.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <memory>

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
                             int max_threads, RadarCacheFill fill) {
  RadarCache cache;
  cache.model_ = &model;
  cache.grid_ = &grid;
  cache.noise_ = RadarNoise(model.params());
  cache.matrix_size_ = model.matrix_size();
  cache.slot_.assign(static_cast<size_t>(grid.num_cells()), -1);
  const auto& free = grid.free_cells();
  for (size_t i = 0; i < free.size(); ++i)
    cache.slot_[static_cast<size_t>(free[i])] = static_cast<int32_t>(i);
  cache.num_entries_ = free.size() * kNumAxisHeadings;
  // Not zeroed: an entry is written in full before its state says kReady, and untouched
  // pages of a lazy cache cost no memory (docs/performance.md, "World build").
  cache.energy_j_ = std::make_unique_for_overwrite<double[]>(
      std::max<size_t>(1, cache.num_entries_ * cache.matrix_size_));
  cache.state_ = std::make_unique<std::atomic<uint8_t>[]>(std::max<size_t>(1, cache.num_entries_));
  cache.counts_ = std::make_unique<Counts>();
  if (fill == RadarCacheFill::kEager) cache.TraceAll(max_threads);
  return cache;
}

void RadarCache::TraceAll(int max_threads) const {
  auto body = [&](const tbb::blocked_range<size_t>& range) {
    for (size_t e = range.begin(); e != range.end(); ++e) Ensure(e);
  };
  const tbb::blocked_range<size_t> all(0, num_entries_, 4);
  if (max_threads > 0) {
    tbb::task_arena arena(max_threads);
    arena.execute([&] { tbb::parallel_for(all, body); });
  } else {
    tbb::parallel_for(all, body);
  }
}

void RadarCache::Ensure(size_t e) const {
  std::atomic<uint8_t>& state = state_[e];
  uint8_t s = state.load(std::memory_order_acquire);
  if (s == kReady) return;
  uint8_t expected = kEmpty;
  if (state.compare_exchange_strong(expected, kBusy, std::memory_order_acq_rel)) {
    // This thread traces the entry. RadarModel::Scan uses no TBB, so a thread waiting below
    // never holds up the one tracing (no task of the waiter can be stolen into this one).
    thread_local RadarScratch scratch;  // sized on the thread's first entry, then reused
    try {
      const grid::CellId c = grid_->free_cells()[e / kNumAxisHeadings];
      model_->Scan(grid_->Centre_m(c), AxisHeadingDeg(static_cast<int>(e % kNumAxisHeadings)),
                   scratch, std::span<double>(data(e), matrix_size_));
    } catch (...) {
      state.store(kEmpty, std::memory_order_release);
      state.notify_all();
      throw;
    }
    counts_->traced.fetch_add(1, std::memory_order_relaxed);
    state.store(kReady, std::memory_order_release);
    state.notify_all();
    return;
  }
  // Another thread traces or fills it: wait until it is there (or retry if that one failed).
  for (;;) {
    s = state.load(std::memory_order_acquire);
    if (s == kReady) return;
    if (s == kEmpty) return Ensure(e);
    state.wait(s, std::memory_order_acquire);
  }
}

std::span<const double> RadarCache::Entry(size_t e) const {
  DRNSIM_DEMAND(e < num_entries_);
  Ensure(e);
  return {data(e), matrix_size_};
}

bool RadarCache::Fill(size_t e, std::span<const double> energy_j) const {
  DRNSIM_DEMAND(e < num_entries_ && energy_j.size() == matrix_size_);
  std::atomic<uint8_t>& state = state_[e];
  uint8_t expected = kEmpty;
  if (!state.compare_exchange_strong(expected, kBusy, std::memory_order_acq_rel)) return false;
  std::copy(energy_j.begin(), energy_j.end(), data(e));
  counts_->filled.fetch_add(1, std::memory_order_relaxed);
  state.store(kReady, std::memory_order_release);
  state.notify_all();
  return true;
}

size_t RadarCache::num_ready() const {
  size_t n = 0;
  for (size_t e = 0; e < num_entries_; ++e) n += ready(e);
  return n;
}

std::span<const double> RadarCache::Noiseless(grid::CellId c, int heading_index) const {
  DRNSIM_DEMAND(cached(c) && heading_index >= 0 && heading_index < kNumAxisHeadings);
  const size_t e = static_cast<size_t>(slot_[static_cast<size_t>(c)]) * kNumAxisHeadings +
                   static_cast<size_t>(heading_index);
  Ensure(e);
  return {data(e), matrix_size_};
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
