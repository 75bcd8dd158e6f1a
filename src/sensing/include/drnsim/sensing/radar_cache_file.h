// The radar cache on disk (docs/performance.md, "World build"): the entries of a RadarCache
// traced by earlier runs, kept in one file per content key so that a later run of the same
// scene and radar reads them instead of tracing them again.
//
// The key is a hash of everything an entry depends on: the triangle soup (vertices, triangles,
// material per triangle), ρ per material, the point scatterers, the radar and fan parameters,
// the grid (its cell count and the centre of every free cell, which fix origin, cell size,
// altitude and the free cells), the entry layout and drnsim's version. A file is written
// whole to a temporary name and renamed over the target, so a killed run leaves the old file
// or the new one; its checksum refuses a damaged or truncated file, which is then recomputed
// and rewritten.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <utility>

#include "drnsim/scene/triangle_soup.h"
#include "drnsim/sensing/radar_cache.h"

namespace drnsim::sensing {

/// A 128-bit hash of bytes (two 64-bit lanes of multiply–rotate mixing): content keys and
/// checksums, not security. Feed it values with Add; the same sequence gives the same digest
/// on any machine of the same byte order.
class ContentHash {
 public:
  void AddBytes(const void* data, size_t n);
  template <class T>
  void Add(const T& v) {
    AddBytes(&v, sizeof v);
  }
  void AddString(const std::string& s) {
    Add(static_cast<uint64_t>(s.size()));
    AddBytes(s.data(), s.size());
  }
  /// The digest of what was added so far (lo, hi); adding more continues the stream.
  std::pair<uint64_t, uint64_t> Digest() const;
  /// 32 lower-case hex digits (hi then lo).
  std::string Hex() const;

 private:
  void Mix(uint64_t word);
  uint64_t a_ = 0x9e3779b97f4a7c15ull, b_ = 0xc2b2ae3d27d4eb4full, n_ = 0;
  uint64_t buf_ = 0;  ///< bytes of a word not yet mixed, the first in the low byte
  unsigned pn_ = 0;   ///< how many
};

/// The content key of `cache` (traced with cache.model() over cache.grid() in `soup`).
std::string RadarCacheKey(const scene::TriangleSoup& soup, const RadarCache& cache);

/// Where cache files live: $DRNSIM_CACHE_DIR, else $XDG_CACHE_HOME/drnsim, else
/// $HOME/.cache/drnsim (empty when none of them is set).
std::filesystem::path DefaultCacheDir();
/// The file of a key in `dir`: radar-KEY.drc.
std::filesystem::path RadarCacheFilePath(const std::filesystem::path& dir, const std::string& key);

struct RadarCacheLoad {
  bool found = false;   ///< a file was there
  bool valid = false;   ///< and it was whole, of this key and layout
  size_t filled = 0;    ///< entries filled from it (those the cache did not hold yet)
  std::string problem;  ///< why a found file was refused
};

/// Fills the entries of `cache` not there yet from the file `path` of content key `key`. A
/// missing file is not an error; a refused one (wrong magic, key or layout, truncated, bad
/// checksum) fills nothing and says why. Never throws for a file's contents.
RadarCacheLoad LoadRadarCacheFile(const RadarCache& cache, const std::string& key,
                                  const std::filesystem::path& path);

/// Writes every entry `cache` holds to `path` (temporary file in the same folder + rename;
/// parents created). Throws EnvironmentError when the OS refuses.
void SaveRadarCacheFile(const RadarCache& cache, const std::string& key,
                        const std::filesystem::path& path);

/// Deletes the least recently used cache files (radar-*.drc, oldest modification time first;
/// a load touches its file) of `dir` until their total size is at most `max_bytes`, never
/// `keep`. Returns the number of files deleted. Errors (a file gone meanwhile) are skipped.
int EvictCacheFiles(const std::filesystem::path& dir, uint64_t max_bytes,
                    const std::filesystem::path& keep = {});

}  // namespace drnsim::sensing
