// The radar cache on disk (radar_cache_file.h): a round trip is bit for bit; the content key
// changes with one moved vertex or one radar parameter and not otherwise; a truncated or
// damaged file is refused (and a fresh save replaces it); two processes saving the same key
// never leave a torn file; eviction keeps the folder under its bound, least recently used
// first. Every test uses its own temporary folder, never the user's cache.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>

#include "drnsim/sensing/radar.h"
#include "drnsim/sensing/radar_cache.h"
#include "drnsim/sensing/radar_cache_file.h"
#include "radar_test_support.h"

namespace drnsim::sensing {
namespace {
namespace fs = std::filesystem;

const RadarModel& RoomModel() {
  static const RadarModel model = RadarModel::ForGrid(*test::SmallRoom(), test::DefaultFan());
  return model;
}
const RadarCache& Eager() {
  static const RadarCache cache = RadarCache::Build(RoomModel(), test::SmallRoom()->grid());
  return cache;
}
RadarCache Lazy() {
  return RadarCache::Build(RoomModel(), test::SmallRoom()->grid(), 1, RadarCacheFill::kLazy);
}
std::string Key() { return RadarCacheKey(test::SmallRoom()->soup(), Eager()); }

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() /
           ("drnsim-cache-test-" + std::to_string(::getpid()) + "-" +
            std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

bool SameEntries(const RadarCache& a, const RadarCache& b) {
  for (size_t e = 0; e < a.num_entries(); ++e)
    if (a.ready(e) != b.ready(e) ||
        (a.ready(e) &&
         std::memcmp(a.Entry(e).data(), b.Entry(e).data(), a.matrix_size() * sizeof(double)) != 0))
      return false;
  return true;
}

TEST(ContentHash, IsAFunctionOfTheBytesAlone) {
  ContentHash a, b, c;
  const std::string s = "the quick brown fox jumps over the lazy dog, twice over";
  a.AddBytes(s.data(), s.size());
  b.AddBytes(s.data(), 5);  // in pieces that straddle words
  b.AddBytes(s.data() + 5, 13);
  b.AddBytes(s.data() + 18, s.size() - 18);
  std::string t = s;
  t[30] ^= 1;
  c.AddBytes(t.data(), t.size());
  EXPECT_EQ(a.Hex(), b.Hex());
  EXPECT_NE(a.Hex(), c.Hex());
  EXPECT_EQ(a.Hex().size(), 32u);
  ContentHash empty, zero;
  zero.Add(uint8_t{0});  // the length counts: "" and "\0" differ
  EXPECT_NE(empty.Hex(), zero.Hex());
}

TEST(RadarCacheFile, RoundTripIsBitForBit) {
  TempDir dir;
  const fs::path file = RadarCacheFilePath(dir.path, Key());
  // A partly traced lazy cache: only its entries are written, and only they come back.
  const RadarCache partial = Lazy();
  for (size_t e = 0; e < partial.num_entries(); e += 3) partial.Entry(e);
  SaveRadarCacheFile(partial, Key(), file);
  const RadarCache back = Lazy();
  const RadarCacheLoad load = LoadRadarCacheFile(back, Key(), file);
  EXPECT_TRUE(load.found && load.valid) << load.problem;
  EXPECT_EQ(load.filled, partial.num_ready());
  EXPECT_EQ(back.num_traced(), 0);
  EXPECT_TRUE(SameEntries(partial, back));
  // The whole cache, and the entries as traced eagerly.
  SaveRadarCacheFile(Eager(), Key(), file);
  const RadarCache all = Lazy();
  EXPECT_EQ(LoadRadarCacheFile(all, Key(), file).filled, all.num_entries());
  EXPECT_TRUE(SameEntries(Eager(), all));
  // Negative control: SameEntries sees a cache with one entry missing.
  EXPECT_FALSE(SameEntries(Eager(), partial));
  // No temporary file is left behind.
  int files = 0;
  for (const auto& f : fs::directory_iterator(dir.path)) files += f.is_regular_file();
  EXPECT_EQ(files, 1);
  // A missing file is no error.
  const RadarCacheLoad none = LoadRadarCacheFile(Lazy(), Key(), dir.path / "absent.drc");
  EXPECT_FALSE(none.found);
  EXPECT_TRUE(none.problem.empty());
}

TEST(RadarCacheFile, KeyChangesWithEveryInput) {
  const auto& model = *test::SmallRoom();
  const std::string key = Key();
  // Rebuilt from the same inputs: the same key.
  const RadarModel again = RadarModel::ForGrid(model, test::DefaultFan());
  const RadarCache same = RadarCache::Build(again, model.grid(), 1, RadarCacheFill::kLazy);
  EXPECT_EQ(RadarCacheKey(model.soup(), same), key);
  // One vertex moved by a millimetre.
  scene::TriangleSoup moved = model.soup();
  moved.vertices[moved.triangles[3][1]].x() += 0.001f;
  EXPECT_NE(RadarCacheKey(moved, Eager()), key);
  // One triangle's material.
  scene::TriangleSoup material = model.soup();
  material.triangle_material[5] = static_cast<scene::MaterialId>(material.triangle_material[5] ^ 1);
  EXPECT_NE(RadarCacheKey(material, Eager()), key);
  // One radar parameter (the transmit power; the matrix layout is unchanged).
  scene::RadarParams p = test::DefaultFan()->params();
  p.tx_power_dbm += 1;
  const RadarModel louder(std::make_shared<const RadarFan>(p), model.rays(),
                          ReflectivityByMaterial(model.spec(), model.soup()));
  EXPECT_NE(RadarCacheKey(model.soup(),
                          RadarCache::Build(louder, model.grid(), 1, RadarCacheFill::kLazy)),
            key);
  // One reflectivity.
  std::vector<double> rho = ReflectivityByMaterial(model.spec(), model.soup());
  rho[0] += 0.01;
  const RadarModel shinier(test::DefaultFan(), model.rays(), rho);
  EXPECT_NE(RadarCacheKey(model.soup(),
                          RadarCache::Build(shinier, model.grid(), 1, RadarCacheFill::kLazy)),
            key);
  // One point scatterer.
  const RadarModel scattered(test::DefaultFan(), model.rays(),
                             ReflectivityByMaterial(model.spec(), model.soup()),
                             {scene::PointScatterer{{1.0, 1.0, 1.5}, 1.0, {}}});
  EXPECT_NE(RadarCacheKey(model.soup(),
                          RadarCache::Build(scattered, model.grid(), 1, RadarCacheFill::kLazy)),
            key);
}

TEST(RadarCacheFile, TruncatedOrDamagedFilesAreRefusedAndRewritten) {
  TempDir dir;
  const fs::path file = RadarCacheFilePath(dir.path, Key());
  SaveRadarCacheFile(Eager(), Key(), file);
  const auto size = fs::file_size(file);
  std::string bytes;
  {
    std::ifstream in(file, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  ASSERT_EQ(bytes.size(), size);
  auto write = [&](const std::string& b) { std::ofstream(file, std::ios::binary) << b; };
  // Truncated anywhere: refused, nothing filled.
  for (size_t cut : {size_t{10}, size_t{200}, size / 2, size - 1}) {
    write(bytes.substr(0, cut));
    const RadarCache c = Lazy();
    const RadarCacheLoad load = LoadRadarCacheFile(c, Key(), file);
    EXPECT_TRUE(load.found);
    EXPECT_FALSE(load.valid) << cut;
    EXPECT_FALSE(load.problem.empty());
    EXPECT_EQ(c.num_ready(), 0u);
  }
  // One flipped bit in a matrix: the checksum refuses it.
  std::string flipped = bytes;
  flipped[size / 2] ^= 0x10;
  write(flipped);
  EXPECT_NE(LoadRadarCacheFile(Lazy(), Key(), file).problem.find("checksum"), std::string::npos);
  // Another key's file under this name: refused.
  write(bytes);
  const std::string other(32, '0');
  EXPECT_FALSE(LoadRadarCacheFile(Lazy(), other, file).valid);
  // The control: the intact file loads; and a save over a damaged file replaces it.
  EXPECT_TRUE(LoadRadarCacheFile(Lazy(), Key(), file).valid);
  write(bytes.substr(0, size / 3));
  SaveRadarCacheFile(Eager(), Key(), file);
  const RadarCache c = Lazy();
  EXPECT_TRUE(LoadRadarCacheFile(c, Key(), file).valid);
  EXPECT_TRUE(SameEntries(Eager(), c));
}

// Two processes save the same key over and over while a third keeps loading it: every load
// finds a whole, valid file (rename is atomic; each writer has its own temporary file).
TEST(RadarCacheFile, ConcurrentWritersNeverTearTheFile) {
  TempDir dir;
  const fs::path file = RadarCacheFilePath(dir.path, Key());
  const RadarCache half = Lazy();
  for (size_t e = 0; e < half.num_entries(); e += 2) half.Entry(e);
  SaveRadarCacheFile(half, Key(), file);
  std::vector<pid_t> writers;
  for (int w = 0; w < 2; ++w) {
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      // Writer w saves the half or the whole cache: both are valid files.
      for (int i = 0; i < 30; ++i) SaveRadarCacheFile(w == 0 ? half : Eager(), Key(), file);
      ::_exit(0);
    }
    writers.push_back(pid);
  }
  int loads = 0, valid = 0;
  std::vector<int> status(writers.size(), -1);
  bool running = true;
  while (running) {
    const RadarCache c = Lazy();
    const RadarCacheLoad load = LoadRadarCacheFile(c, Key(), file);
    ++loads;
    valid += load.valid;
    EXPECT_TRUE(load.valid) << load.problem;
    if (load.valid) {
      EXPECT_TRUE(load.filled == half.num_ready() || load.filled == c.num_entries());
    }
    running = false;
    for (size_t w = 0; w < writers.size(); ++w)
      if (status[w] == -1) {
        int st = 0;
        if (::waitpid(writers[w], &st, WNOHANG) == writers[w])
          status[w] = st;
        else
          running = true;
      }
  }
  for (int st : status) EXPECT_TRUE(WIFEXITED(st) && WEXITSTATUS(st) == 0) << st;
  EXPECT_EQ(valid, loads);
  EXPECT_GT(loads, 1);
  int files = 0;
  for (const auto& f : fs::directory_iterator(dir.path)) files += f.is_regular_file();
  EXPECT_EQ(files, 1);  // no temporary file left
}

TEST(RadarCacheFile, EvictionDeletesLeastRecentlyUsedFirst) {
  TempDir dir;
  const auto now = fs::file_time_type::clock::now();
  std::vector<fs::path> files;
  for (int i = 0; i < 4; ++i) {
    files.push_back(dir.path / ("radar-" + std::string(31, '0') + std::to_string(i) + ".drc"));
    std::ofstream(files.back()) << std::string(1000, 'x');
    fs::last_write_time(files.back(), now - std::chrono::hours(10 - i));  // 0 is the oldest
  }
  std::ofstream(dir.path / "unrelated.txt") << std::string(5000, 'y');  // never touched
  EXPECT_EQ(EvictCacheFiles(dir.path, 4000, files[0]), 0);              // under the bound
  // Over the bound: the oldest goes first, but never the file to keep.
  EXPECT_EQ(EvictCacheFiles(dir.path, 2500, files[0]), 2);
  EXPECT_TRUE(fs::exists(files[0]));
  EXPECT_FALSE(fs::exists(files[1]));
  EXPECT_FALSE(fs::exists(files[2]));
  EXPECT_TRUE(fs::exists(files[3]));
  EXPECT_TRUE(fs::exists(dir.path / "unrelated.txt"));
}

TEST(RadarCacheFile, DefaultFolder) {
  const char* saved[3] = {std::getenv("DRNSIM_CACHE_DIR"), std::getenv("XDG_CACHE_HOME"),
                          std::getenv("HOME")};
  const std::string keep[3] = {saved[0] ? saved[0] : "", saved[1] ? saved[1] : "",
                               saved[2] ? saved[2] : ""};
  ::setenv("DRNSIM_CACHE_DIR", "/a/b", 1);
  ::setenv("XDG_CACHE_HOME", "/x", 1);
  ::setenv("HOME", "/h", 1);
  EXPECT_EQ(DefaultCacheDir(), fs::path("/a/b"));
  ::unsetenv("DRNSIM_CACHE_DIR");
  EXPECT_EQ(DefaultCacheDir(), fs::path("/x/drnsim"));
  ::unsetenv("XDG_CACHE_HOME");
  EXPECT_EQ(DefaultCacheDir(), fs::path("/h/.cache/drnsim"));
  const char* names[3] = {"DRNSIM_CACHE_DIR", "XDG_CACHE_HOME", "HOME"};
  for (int i = 0; i < 3; ++i) {
    if (saved[i])
      ::setenv(names[i], keep[i].c_str(), 1);
    else
      ::unsetenv(names[i]);
  }
}

}  // namespace
}  // namespace drnsim::sensing
