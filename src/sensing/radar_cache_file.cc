#include "drnsim/sensing/radar_cache_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <vector>

#include "drnsim/core/error.h"
#include "drnsim/core/params.h"
#include "drnsim/core/version.h"
#include "drnsim/scene/scene_spec.h"

namespace drnsim::sensing {
namespace fs = std::filesystem;

namespace {
constexpr uint64_t kK1 = 0x9e3779b185ebca87ull, kK2 = 0xc2b2ae3d27d4eb4full,
                   kK3 = 0x165667b19e3779f9ull, kK4 = 0xff51afd7ed558ccdull;

uint64_t Fmix(uint64_t h) {  // MurmurHash3's finaliser
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return h;
}

// The file (docs/performance.md, "World build"), little-endian as the machine writes it:
//   magic[8] "DRNSRDC1" | u64 format | key[32] (hex) | u64 entries | u64 matrix_size |
//   u64 ready | u8 flag per entry (padded to 8) | f64 matrix of each ready entry, in entry
//   order | checksum[16] (ContentHash of every byte before it, lo then hi)
constexpr char kMagic[8] = {'D', 'R', 'N', 'S', 'R', 'D', 'C', '1'};
constexpr uint64_t kFormat = 1;
constexpr size_t kHeaderBytes = 8 + 8 + 32 + 8 + 8 + 8;
constexpr size_t kChecksumBytes = 16;
size_t Pad8(size_t n) { return (n + 7) / 8 * 8; }

uint64_t ReadU64(const char* p) {
  uint64_t v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
}  // namespace

void ContentHash::AddBytes(const void* data, size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < n; ++i) {
    buf_ |= uint64_t{p[i]} << (8 * pn_);
    if (++pn_ == 8) {
      Mix(buf_);
      buf_ = 0;
      pn_ = 0;
    }
    // Whole words at once when aligned on a word of the stream.
    if (pn_ == 0) {
      while (n - (i + 1) >= 8) {
        uint64_t w;
        std::memcpy(&w, p + i + 1, 8);
        Mix(w);
        i += 8;
      }
    }
  }
  n_ += n;
}

void ContentHash::Mix(uint64_t w) {
  a_ = std::rotl(a_ ^ (w * kK1), 31) * kK2;
  b_ = std::rotl(b_ + (w * kK3), 29) * kK4 + a_;
}

std::pair<uint64_t, uint64_t> ContentHash::Digest() const {
  uint64_t a = a_, b = b_;
  const uint64_t tail = buf_ ^ (uint64_t{pn_} << 56);
  a = std::rotl(a ^ (tail * kK1), 31) * kK2 ^ n_;
  b = std::rotl(b + (tail * kK3), 29) * kK4 + a;
  a = Fmix(a + b);
  b = Fmix(b ^ a);
  return {a, b};
}

std::string ContentHash::Hex() const {
  const auto [lo, hi] = Digest();
  char s[33];
  std::snprintf(s, sizeof s, "%016llx%016llx", static_cast<unsigned long long>(hi),
                static_cast<unsigned long long>(lo));
  return s;
}

std::string RadarCacheKey(const scene::TriangleSoup& soup, const RadarCache& cache) {
  ContentHash h;
  h.AddString("drnsim radar cache");
  h.AddString(Version());
  h.Add(kFormat);
  // The triangles, their materials and ρ per material: what every ray hits.
  h.Add(static_cast<uint64_t>(soup.vertices.size()));
  for (const auto& v : soup.vertices) {
    const float xyz[3] = {v.x(), v.y(), v.z()};
    h.AddBytes(xyz, sizeof xyz);
  }
  h.Add(static_cast<uint64_t>(soup.triangles.size()));
  h.AddBytes(soup.triangles.data(), soup.triangles.size() * sizeof(soup.triangles[0]));
  h.Add(static_cast<uint64_t>(soup.triangle_material.size()));
  h.AddBytes(soup.triangle_material.data(),
             soup.triangle_material.size() * sizeof(scene::MaterialId));
  const RadarModel& model = cache.model();
  h.Add(static_cast<uint64_t>(model.reflectivity_by_material().size()));
  for (double r : model.reflectivity_by_material()) h.Add(r);
  h.Add(static_cast<uint64_t>(model.scatterers().size()));
  for (const auto& s : model.scatterers()) {
    h.Add(s.position_m.x());
    h.Add(s.position_m.y());
    h.Add(s.position_m.z());
    h.Add(s.rcs_m2);
  }
  // Every radar parameter, from its field list (so that a new field is covered), and the fan.
  scene::RadarParams radar = model.params();
  for (const params::Field& f : scene::Fields(radar)) {
    if (!f.member) continue;
    h.AddString(f.key);
    switch (f.type) {
      case params::Type::kInt:
        h.Add(*static_cast<const int*>(f.member));
        break;
      case params::Type::kUint:
        h.Add(*static_cast<const uint64_t*>(f.member));
        break;
      case params::Type::kDouble:
        h.Add(*static_cast<const double*>(f.member));
        break;
      case params::Type::kBool:
        h.Add(static_cast<uint8_t>(*static_cast<const bool*>(f.member)));
        break;
      case params::Type::kString:
        h.AddString(*static_cast<const std::string*>(f.member));
        break;
      case params::Type::kEnum:
        h.Add(static_cast<uint64_t>(f.get_index(f.member, f.table, f.names.size())));
        break;
    }
  }
  const RadarFanParams& fan = model.fan().fan_params();
  h.Add(fan.azimuth_half_fov_deg);
  h.Add(fan.elevation_half_fov_deg);
  h.Add(fan.elevation_step_deg);
  // The grid: the entry of slot i is traced at the centre of free cell i.
  const grid::NavigationGrid& g = cache.grid();
  h.Add(static_cast<int64_t>(g.num_cells()));
  h.Add(static_cast<uint64_t>(g.free_cells().size()));
  for (grid::CellId c : g.free_cells()) {
    h.Add(static_cast<int64_t>(c));
    const Eigen::Vector3d p = g.Centre_m(c);
    h.Add(p.x());
    h.Add(p.y());
    h.Add(p.z());
  }
  h.Add(static_cast<uint64_t>(cache.num_entries()));
  h.Add(static_cast<uint64_t>(cache.matrix_size()));
  return h.Hex();
}

fs::path DefaultCacheDir() {
  auto env = [](const char* name) -> std::string {
    const char* v = std::getenv(name);
    return v ? v : "";
  };
  if (const std::string d = env("DRNSIM_CACHE_DIR"); !d.empty()) return d;
  if (const std::string d = env("XDG_CACHE_HOME"); !d.empty()) return fs::path(d) / "drnsim";
  if (const std::string d = env("HOME"); !d.empty()) return fs::path(d) / ".cache" / "drnsim";
  return {};
}

fs::path RadarCacheFilePath(const fs::path& dir, const std::string& key) {
  return dir / ("radar-" + key + ".drc");
}

RadarCacheLoad LoadRadarCacheFile(const RadarCache& cache, const std::string& key,
                                  const fs::path& path) {
  RadarCacheLoad out;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return out;
  // The size of the file opened, not of the name: another process may rename a new file over
  // the name meanwhile, and this one stays whole and readable.
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return out;
  out.found = true;
  const auto end = in.tellg();
  if (end < 0) {
    out.problem = "could not be read";
    return out;
  }
  const size_t size = static_cast<size_t>(end);
  in.seekg(0);
  const size_t n = cache.num_entries(), m = cache.matrix_size();
  if (size < kHeaderBytes + Pad8(n) + kChecksumBytes) {
    out.problem = "shorter than its header (truncated)";
    return out;
  }
  std::string bytes(size, '\0');
  if (!in.read(bytes.data(), static_cast<std::streamsize>(size))) {
    out.problem = "could not be read";
    return out;
  }
  const char* p = bytes.data();
  if (std::memcmp(p, kMagic, 8) != 0 || ReadU64(p + 8) != kFormat) {
    out.problem = "not a drnsim radar cache file of this format";
    return out;
  }
  if (std::string(p + 16, 32) != key || ReadU64(p + 48) != n || ReadU64(p + 56) != m) {
    out.problem = "of another key or layout";
    return out;
  }
  const uint64_t ready = ReadU64(p + 64);
  if (ready > n || size != kHeaderBytes + Pad8(n) + ready * m * sizeof(double) + kChecksumBytes) {
    out.problem = "of the wrong size (truncated)";
    return out;
  }
  ContentHash h;
  h.AddBytes(p, size - kChecksumBytes);
  const auto [lo, hi] = h.Digest();
  if (ReadU64(p + size - 16) != lo || ReadU64(p + size - 8) != hi) {
    out.problem = "damaged (checksum mismatch)";
    return out;
  }
  const char* flags = p + kHeaderBytes;
  if (static_cast<uint64_t>(std::count(flags, flags + n, char{1})) != ready ||
      std::count(flags, flags + n, char{0}) + ready != n) {
    out.problem = "damaged (entry flags)";
    return out;
  }
  out.valid = true;
  const char* data = flags + Pad8(n);
  std::vector<double> entry(m);
  for (size_t e = 0; e < n; ++e) {
    if (!flags[e]) continue;
    std::memcpy(entry.data(), data, m * sizeof(double));
    data += m * sizeof(double);
    out.filled += cache.Fill(e, entry);
  }
  // Least recently used first when evicting: a read counts as a use.
  fs::last_write_time(path, fs::file_time_type::clock::now(), ec);
  return out;
}

namespace {
// Writes all of `bytes`; false on an error (errno set).
bool WriteAll(int fd, const void* data, size_t n) {
  const auto* p = static_cast<const char*>(data);
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}
}  // namespace

void SaveRadarCacheFile(const RadarCache& cache, const std::string& key, const fs::path& path) {
  DRNSIM_DEMAND(key.size() == 32);
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) ThrowEnvironmentError(path.parent_path().string(), ec.value());
  }
  const size_t n = cache.num_entries(), m = cache.matrix_size();
  // A snapshot of which entries are there: those are written once and never change.
  std::string flags(Pad8(n), '\0');
  uint64_t ready = 0;
  for (size_t e = 0; e < n; ++e)
    if (cache.ready(e)) {
      flags[e] = 1;
      ++ready;
    }
  std::string header(kHeaderBytes, '\0');
  std::memcpy(header.data(), kMagic, 8);
  std::memcpy(header.data() + 8, &kFormat, 8);
  std::memcpy(header.data() + 16, key.data(), 32);
  const uint64_t nn = n, mm = m;
  std::memcpy(header.data() + 48, &nn, 8);
  std::memcpy(header.data() + 56, &mm, 8);
  std::memcpy(header.data() + 64, &ready, 8);
  // A name no other process or thread uses: pid, a counter and a random word.
  static std::atomic<uint64_t> counter{0};
  const fs::path tmp = path.string() + ".tmp." + std::to_string(::getpid()) + "." +
                       std::to_string(counter.fetch_add(1)) + "." +
                       std::to_string(std::random_device{}());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) ThrowEnvironmentError(tmp.string(), errno);
  ContentHash h;
  bool ok = true;
  auto put = [&](const void* d, size_t k) {
    if (!ok) return;
    h.AddBytes(d, k);
    ok = WriteAll(fd, d, k);
  };
  put(header.data(), header.size());
  put(flags.data(), flags.size());
  for (size_t e = 0; e < n && ok; ++e)
    if (flags[e]) put(cache.Entry(e).data(), m * sizeof(double));
  const auto [lo, hi] = h.Digest();
  const uint64_t sum[2] = {lo, hi};
  if (ok) ok = WriteAll(fd, sum, sizeof sum);
  if (ok) ok = ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok || std::rename(tmp.c_str(), path.c_str()) != 0) {
    const int e = ok ? errno : err;
    ::unlink(tmp.c_str());
    ThrowEnvironmentError(path.string(), e);
  }
}

int EvictCacheFiles(const fs::path& dir, uint64_t max_bytes, const fs::path& keep) {
  struct File {
    fs::path path;
    uint64_t bytes;
    fs::file_time_type used;
  };
  std::vector<File> files;
  uint64_t total = 0;
  std::error_code ec;
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.rfind("radar-", 0) != 0 || it->path().extension() != ".drc") continue;
    std::error_code e1, e2;
    const uint64_t bytes = it->file_size(e1);
    const auto used = it->last_write_time(e2);
    if (e1 || e2) continue;
    files.push_back({it->path(), bytes, used});
    total += bytes;
  }
  std::sort(files.begin(), files.end(),
            [](const File& a, const File& b) { return a.used < b.used; });
  int deleted = 0;
  for (const File& f : files) {
    if (total <= max_bytes) break;
    if (!keep.empty() && fs::equivalent(f.path, keep, ec)) continue;
    if (fs::remove(f.path, ec)) {
      total -= f.bytes;
      ++deleted;
    }
  }
  return deleted;
}

}  // namespace drnsim::sensing
