// The radar cache over the grid (cached entries = direct tracing, thread-count independence,
// on-demand headings, noisy scans), allocation-free hot paths, and the NPY writer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <numeric>
#include <random>
#include <thread>
#include <vector>

#include "allocation_counter.h"
#include "drnsim/core/npy.h"
#include "drnsim/core/random.h"
#include "drnsim/sensing/radar.h"
#include "drnsim/sensing/radar_cache.h"
#include "drnsim/sensing/radar_noise.h"
#include "radar_test_support.h"
#include "test_support.h"

namespace drnsim::sensing {
namespace {

const RadarModel& RoomModel() {
  static const RadarModel model = RadarModel::ForGrid(*test::SmallRoom(), test::DefaultFan());
  return model;
}
const RadarCache& RoomCache() {
  static const RadarCache cache = RadarCache::Build(RoomModel(), test::SmallRoom()->grid());
  return cache;
}

TEST(RadarCache, AxisHeadings) {
  EXPECT_EQ(AxisHeadingIndex(0), 0);
  EXPECT_EQ(AxisHeadingIndex(90), 1);
  EXPECT_EQ(AxisHeadingIndex(180), 2);
  EXPECT_EQ(AxisHeadingIndex(270), 3);
  EXPECT_EQ(AxisHeadingIndex(360), 0);
  EXPECT_EQ(AxisHeadingIndex(-90), 3);
  EXPECT_EQ(AxisHeadingIndex(45), -1);
  EXPECT_EQ(AxisHeadingIndex(90.001), -1);
  EXPECT_EQ(AxisHeadingOfAction(grid::Action::kRight), 0);
  EXPECT_EQ(AxisHeadingOfAction(grid::Action::kUp), 1);
  EXPECT_EQ(AxisHeadingOfAction(grid::Action::kLeft), 2);
  EXPECT_EQ(AxisHeadingOfAction(grid::Action::kDown), 3);
}

TEST(RadarCache, EntriesEqualDirectTracing) {
  const auto& grid = test::SmallRoom()->grid();
  const RadarCache& cache = RoomCache();
  ASSERT_GT(grid.free_cells().size(), 10u);
  EXPECT_EQ(cache.num_entries(), grid.free_cells().size() * 4);
  EXPECT_EQ(cache.memory_bytes(), cache.num_entries() * 1250 * sizeof(double));
  const auto& free = grid.free_cells();
  for (size_t i : {size_t{0}, free.size() / 2, free.size() - 1})
    for (int k = 0; k < 4; ++k) {
      const RangeAngleMatrix direct = RoomModel().Scan(grid.Centre_m(free[i]), 90.0 * k);
      const auto cached = cache.Noiseless(free[i], k);
      ASSERT_EQ(cached.size(), direct.energy_j.size());
      EXPECT_TRUE(std::equal(cached.begin(), cached.end(), direct.energy_j.begin()))
          << "cell " << free[i] << " heading " << k;
    }
  // The walls are there: every entry has echoes, and occupied cells have none.
  EXPECT_GT(
      *std::max_element(cache.Noiseless(free[0], 0).begin(), cache.Noiseless(free[0], 0).end()),
      DetectionThresholdJ(RoomModel().params()));
  EXPECT_FALSE(cache.cached(0));  // the corner is a wall
}

TEST(RadarCache, IndependentOfThreadCount) {
  const auto& grid = test::SmallRoom()->grid();
  const RadarCache one = RadarCache::Build(RoomModel(), grid, 1);
  const RadarCache& many = RoomCache();
  for (grid::CellId c : grid.free_cells())
    for (int k = 0; k < 4; ++k) {
      const auto a = one.Noiseless(c, k), b = many.Noiseless(c, k);
      ASSERT_TRUE(std::equal(a.begin(), a.end(), b.begin())) << c << " " << k;
    }
}

// A lazy cache traced by several threads, each reading every entry in its own random order
// (so that threads race for the same entries), equals the eager cache byte for byte; entries
// are traced once each, whoever comes first.
TEST(RadarCache, LazyEqualsEagerForAnyThreadsAndOrder) {
  const auto& grid = test::SmallRoom()->grid();
  const RadarCache& eager = RoomCache();
  const RadarCache lazy = RadarCache::Build(RoomModel(), grid, 0, RadarCacheFill::kLazy);
  ASSERT_EQ(lazy.num_entries(), eager.num_entries());
  EXPECT_EQ(lazy.num_ready(), 0u);
  EXPECT_EQ(lazy.num_traced(), 0);
  const size_t n = lazy.num_entries(), bytes = lazy.matrix_size() * sizeof(double);
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      std::vector<size_t> order(n);
      std::iota(order.begin(), order.end(), size_t{0});
      std::shuffle(order.begin(), order.end(), std::mt19937(t));
      for (size_t e : order) lazy.Entry(e);
    });
  for (auto& th : threads) th.join();
  EXPECT_EQ(lazy.num_ready(), n);
  EXPECT_EQ(lazy.num_traced(), static_cast<int64_t>(n));  // each entry traced exactly once
  for (size_t e = 0; e < n; ++e)
    ASSERT_EQ(std::memcmp(lazy.Entry(e).data(), eager.Entry(e).data(), bytes), 0) << e;
  // By cell and heading too.
  for (grid::CellId c : grid.free_cells())
    for (int k = 0; k < 4; ++k)
      ASSERT_EQ(std::memcmp(lazy.Noiseless(c, k).data(), eager.Noiseless(c, k).data(), bytes), 0);
  // Negative control: memcmp sees a one-bit difference in one entry.
  std::vector<double> changed(eager.Entry(7).begin(), eager.Entry(7).end());
  uint64_t bits;
  std::memcpy(&bits, &changed[100], sizeof bits);
  bits ^= 1;
  std::memcpy(&changed[100], &bits, sizeof bits);
  EXPECT_NE(std::memcmp(changed.data(), eager.Entry(7).data(), bytes), 0);
}

TEST(RadarCache, LazyTracesOnFirstUseOnlyAndFillKeepsTracedEntries) {
  const auto& grid = test::SmallRoom()->grid();
  const RadarCache lazy = RadarCache::Build(RoomModel(), grid, 1, RadarCacheFill::kLazy);
  const grid::CellId c = grid.free_cells()[4];
  EXPECT_FALSE(lazy.ready(4 * 4 + 2));
  const auto m = lazy.Noiseless(c, 2);
  EXPECT_TRUE(lazy.ready(4 * 4 + 2));
  EXPECT_EQ(lazy.num_ready(), 1u);
  EXPECT_TRUE(std::equal(m.begin(), m.end(), RoomCache().Noiseless(c, 2).begin()));
  lazy.Noiseless(c, 2);
  EXPECT_EQ(lazy.num_traced(), 1);
  // Fill only fills entries not there: a traced entry keeps its values.
  const std::vector<double> zeros(lazy.matrix_size(), 0.0);
  EXPECT_FALSE(lazy.Fill(4 * 4 + 2, zeros));
  EXPECT_TRUE(std::equal(m.begin(), m.end(), RoomCache().Noiseless(c, 2).begin()));
  EXPECT_TRUE(lazy.Fill(0, zeros));
  EXPECT_EQ(lazy.num_filled(), 1);
  EXPECT_EQ(lazy.Entry(0)[0], 0.0);
  EXPECT_EQ(lazy.num_traced(), 1);
}

TEST(RadarCache, LazyReadsOfTracedEntriesDoNotAllocate) {
  const auto& grid = test::SmallRoom()->grid();
  const RadarCache lazy = RadarCache::Build(RoomModel(), grid, 1, RadarCacheFill::kLazy);
  lazy.Noiseless(grid.free_cells()[0], 0);  // sizes this thread's trace scratch
  long n = 0;
  {
    drnsim::test::AllocationCounter counter;
    lazy.Noiseless(grid.free_cells()[1], 1);  // traced now
    lazy.Noiseless(grid.free_cells()[1], 1);  // read
    n = counter.count();
  }
  EXPECT_EQ(n, 0);
}

TEST(RadarCache, OtherHeadingsAreTracedOnDemand) {
  const auto& grid = test::SmallRoom()->grid();
  const grid::CellId c = grid.free_cells()[3];
  RadarScratch scratch;
  std::vector<double> out(RoomCache().matrix_size());
  RoomCache().NoiselessScan(c, 45.0, scratch, out);
  EXPECT_EQ(out, RoomModel().Scan(grid.Centre_m(c), 45.0).energy_j);
  // Noisy: the same as noise added to the direct trace with the same stream.
  RandomStream a(5, {1, 2, 3}), b(5, {1, 2, 3});
  RoomCache().NoisyScan(c, 45.0, a, scratch, out);
  std::vector<double> expected = RoomModel().Scan(grid.Centre_m(c), 45.0).energy_j;
  AddRadarNoise(RoomModel().params(), expected, b, expected);
  EXPECT_EQ(out, expected);
}

TEST(RadarCache, NoisyScansAreDeterministicAndNoisy) {
  const auto& grid = test::SmallRoom()->grid();
  const grid::CellId c = grid.free_cells()[5];
  RadarScratch scratch;
  std::vector<double> x(1250), y(1250), z(1250);
  RandomStream a(9, {0, 1}), b(9, {0, 1}), d(9, {0, 2});
  RoomCache().NoisyScan(c, 90.0, a, scratch, x);
  RoomCache().NoisyScan(c, 90.0, b, scratch, y);
  RoomCache().NoisyScan(c, 90.0, d, scratch, z);
  EXPECT_EQ(x, y);
  EXPECT_NE(x, z);
  const auto clean = RoomCache().Noiseless(c, 1);
  int differ = 0;
  for (size_t i = 0; i < x.size(); ++i) differ += x[i] != clean[i];
  EXPECT_EQ(differ, 1250);
}

TEST(RadarCache, HotPathsDoNotAllocate) {
  const auto& grid = test::SmallRoom()->grid();
  const grid::CellId c = grid.free_cells()[2];
  RadarScratch scratch;
  std::vector<double> out(RoomCache().matrix_size());
  RandomStream rng(1, {2});
  RoomModel().Scan(grid.Centre_m(c), 0.0, scratch, out);  // sizes the scratch
  ScanVector v;
  ComputeScanVector(RoomModel().params(), out, v);
  long n = 0;
  {
    drnsim::test::AllocationCounter counter;
    RoomCache().NoisyScan(c, 270.0, rng, scratch, out);
    ComputeScanVector(RoomModel().params(), out, v);
    RoomModel().Scan(grid.Centre_m(c), 45.0, scratch, out);  // traced: warmed scratch
    RoomCache().NoisyScan(c, 30.0, rng, scratch, out);
    n = counter.count();
  }
  EXPECT_EQ(n, 0);
  // The counter counts: a vector allocates.
  drnsim::test::AllocationCounter counter;
  std::vector<double> probe(10);
  drnsim::test::Escape(probe.data());
  EXPECT_GE(counter.count(), 1);
}

TEST(Npy, HeaderAndDataFollowTheFormat) {
  std::vector<double> data(25 * 50);
  for (size_t i = 0; i < data.size(); ++i) data[i] = 0.5 * i - 3.0;
  const std::string bytes = NpyBytes(data, {25, 50});
  ASSERT_GE(bytes.size(), 10u);
  EXPECT_EQ(bytes.substr(0, 6), std::string("\x93NUMPY"));
  EXPECT_EQ(bytes[6], 1);
  EXPECT_EQ(bytes[7], 0);
  const size_t header_len =
      static_cast<uint8_t>(bytes[8]) | (static_cast<size_t>(static_cast<uint8_t>(bytes[9])) << 8);
  const size_t offset = 10 + header_len;
  EXPECT_EQ(offset % 16, 0u);
  const std::string header = bytes.substr(10, header_len);
  EXPECT_EQ(header.back(), '\n');
  EXPECT_NE(header.find("{'descr': '<f8', 'fortran_order': False, 'shape': (25, 50), }"),
            std::string::npos);
  ASSERT_EQ(bytes.size(), offset + data.size() * 8);
  std::vector<double> back(data.size());
  std::memcpy(back.data(), bytes.data() + offset, back.size() * 8);
  EXPECT_EQ(back, data);
  EXPECT_NE(NpyBytes(std::vector<double>(3), {3}).find("'shape': (3,)"), std::string::npos);
  EXPECT_THROW(NpyBytes(data, {7, 7}), std::logic_error);
}

TEST(Npy, NumpyReadsIt) {
  if (std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") != 0)
    GTEST_SKIP() << "no numpy";
  const std::string dir = drnsim::test::TempDir();
  std::vector<double> data = {1.5, -2.0, 3.25, 1e-20, 0.0, 7.0};
  WriteNpy(dir + "/m.npy", data, {2, 3});
  const std::string cmd = "/usr/bin/python3 -c \"import numpy as n; a = n.load('" + dir +
                          "/m.npy'); assert a.shape == (2, 3) and a.dtype == n.float64; "
                          "assert (a.ravel() == [1.5, -2.0, 3.25, 1e-20, 0.0, 7.0]).all()\"";
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}

}  // namespace
}  // namespace drnsim::sensing
