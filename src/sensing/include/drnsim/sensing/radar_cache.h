// The radar half of the SensingCache (docs/architecture.md): the noiseless range–angle matrix of
// every free cell of the grid for the four axis headings of the grid's moves (docs/model.md §1),
// traced at the cell centres and stored contiguously. Grid mode reads scans from here;
// other headings (a scene's initial 45°, flight mode) are traced on demand with the same
// model, so a cached entry is by construction the traced value.
//
// Lazy or eager (docs/performance.md, "World build"): every entry is a pure function of its
// inputs (the model, the cell centre, the heading), so it may be traced at any moment, on any
// thread, and is bit-identical to the eagerly traced one. A lazy cache traces an entry on its
// first read; an eager one traces them all at Build. Entries may also be filled from a file
// of the same inputs (radar_cache_file.h).
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "drnsim/core/random.h"
#include "drnsim/grid/navigation_grid.h"
#include "drnsim/sensing/radar.h"
#include "drnsim/sensing/radar_noise.h"

namespace drnsim::sensing {

/// Headings cached per cell: index k ↔ k·90° (0° = +x, 90° = +y, 180° = −x, 270° = −y).
inline constexpr int kNumAxisHeadings = 4;
inline double AxisHeadingDeg(int k) { return 90.0 * k; }
/// k for a heading of k·90° (any multiple of 360° added, within 1e-9°), else −1.
int AxisHeadingIndex(double heading_deg);
/// The heading index after a move (docs/model.md §1: heading = direction of the last move).
int AxisHeadingOfAction(grid::Action a);

/// When the entries are traced: all at Build (eager), or each on its first read (lazy).
enum class RadarCacheFill { kLazy, kEager };

/// Logically immutable after Build: every method is const and thread-safe. A lazy entry is
/// traced once, by the first thread that reads it; others reading it meanwhile wait for it.
class RadarCache {
 public:
  /// A cache of every (free cell, axis heading) entry at the cell centre, traced with `model`:
  /// eager = all of them now, in parallel with TBB (`max_threads` > 0 limits the threads; 0 =
  /// TBB's default); lazy = none yet. Each entry is computed on its own from its own inputs, so
  /// the cache is bit-identical for any thread count and order. `model` and `grid` must outlive
  /// the cache.
  static RadarCache Build(const RadarModel& model, const grid::NavigationGrid& grid,
                          int max_threads = 0, RadarCacheFill fill = RadarCacheFill::kEager);

  RadarCache() = default;
  RadarCache(RadarCache&&) noexcept = default;
  RadarCache& operator=(RadarCache&&) noexcept = default;

  const RadarModel& model() const { return *model_; }
  const grid::NavigationGrid& grid() const { return *grid_; }
  size_t matrix_size() const { return matrix_size_; }
  size_t num_entries() const { return num_entries_; }
  /// The storage of every entry, traced or not (it is reserved at Build; the operating system
  /// commits a page when an entry in it is first written).
  size_t memory_bytes() const { return num_entries_ * matrix_size_ * sizeof(double); }
  /// Whether `c` is a free cell of the grid (i.e. has entries).
  bool cached(grid::CellId c) const {
    return grid_->valid(c) && slot_[static_cast<size_t>(c)] >= 0;
  }

  /// The cached noiseless matrix (J, over N_p pulses; row-major by beam) of free cell `c`
  /// looking along axis heading `heading_index`; traced first if the cache is lazy and the
  /// entry is new (allocation-free once the calling thread has traced one entry).
  std::span<const double> Noiseless(grid::CellId c, int heading_index) const;
  /// The noiseless matrix at the centre of free cell `c` for any heading: the cached entry
  /// for an axis heading, else traced (RadarModel::Scan). `out` holds matrix_size() values.
  void NoiselessScan(grid::CellId c, double heading_deg, RadarScratch& scratch,
                     std::span<double> out) const;
  /// A noisy scan (AddRadarNoise of the noiseless matrix, docs/model.md §4 eq. 29, with the noise
  /// constants kept by the cache). Allocation-free for axis headings; others trace first
  /// (allocation-free once `scratch` is sized).
  void NoisyScan(grid::CellId c, double heading_deg, RandomStream& rng, RadarScratch& scratch,
                 std::span<double> out) const;

  // Entries by index e = slot · kNumAxisHeadings + heading index, slot = the cell's index among
  // grid.free_cells(): what the cache file (radar_cache_file.h) reads and writes.

  /// Traces every entry not yet there, in parallel (as Build's eager fill).
  void TraceAll(int max_threads = 0) const;
  /// Whether entry e is there (traced or filled).
  bool ready(size_t e) const { return state_[e].load(std::memory_order_acquire) == kReady; }
  /// Entry e, traced first if it is not there.
  std::span<const double> Entry(size_t e) const;
  /// Fills entry e with `energy_j` (matrix_size() values: the entry as traced before, read
  /// from a file) unless it is there already. Returns whether it was filled.
  bool Fill(size_t e, std::span<const double> energy_j) const;
  /// Entries present now; traced by this cache so far; filled by Fill so far.
  size_t num_ready() const;
  int64_t num_traced() const { return counts_->traced.load(std::memory_order_relaxed); }
  int64_t num_filled() const { return counts_->filled.load(std::memory_order_relaxed); }

 private:
  static constexpr uint8_t kEmpty = 0, kBusy = 1, kReady = 2;
  struct Counts {
    std::atomic<int64_t> traced{0}, filled{0};
  };
  double* data(size_t e) const { return energy_j_.get() + e * matrix_size_; }
  /// Entry e once it is there: traces it (or waits for the thread that does).
  void Ensure(size_t e) const;

  const RadarModel* model_ = nullptr;
  const grid::NavigationGrid* grid_ = nullptr;
  RadarNoise noise_;  ///< the noise draw of model_->params()
  size_t matrix_size_ = 0;
  size_t num_entries_ = 0;
  std::vector<int32_t> slot_;  ///< per CellId: index among free cells, or −1
  /// [slot][heading][beam][bin], written once per entry (under its state) and then read only.
  std::unique_ptr<double[]> energy_j_;
  /// Per entry: kEmpty → kBusy (one thread traces or fills it) → kReady (release: its values
  /// are visible to every thread that sees kReady with acquire).
  std::unique_ptr<std::atomic<uint8_t>[]> state_;
  std::unique_ptr<Counts> counts_;
};

}  // namespace drnsim::sensing
