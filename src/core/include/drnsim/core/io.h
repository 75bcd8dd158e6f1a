// File output that survives a killed run: every result is written to a temporary file in the
// target directory and renamed over the target, so a reader sees the old file or the new
// one, never a torn one.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace drnsim {

/// Writes `bytes` to `path` atomically (temporary file + fsync + rename). Creates parent
/// directories. Throws std::runtime_error naming the path on failure.
void WriteFileAtomic(const std::string& path, std::string_view bytes);

/// Reads a whole file; throws InputError naming the path if it cannot be read.
std::string ReadFile(const std::string& path);

/// An 8-bit image, row 0 at the top (as image files store it).
struct Image8 {
  int width = 0;
  int height = 0;
  int channels = 1;             ///< 1 = gray, 3 = RGB
  std::vector<uint8_t> pixels;  ///< row-major, `channels` bytes per pixel
  uint8_t& at(int x, int y, int c = 0) {
    return pixels[(static_cast<size_t>(y) * width + x) * channels + c];
  }
  uint8_t at(int x, int y, int c = 0) const {
    return pixels[(static_cast<size_t>(y) * width + x) * channels + c];
  }
};

/// PNG encoding (libpng) and atomic write.
void WritePng(const std::string& path, const Image8& image);
/// Binary PGM (P5) encoding and atomic write; gray images only.
void WritePgm(const std::string& path, const Image8& image);
/// Reads a PGM (P5 or P2, maxval ≤ 255); throws InputError naming the file on bad content.
Image8 ReadPgm(const std::string& path);

}  // namespace drnsim
