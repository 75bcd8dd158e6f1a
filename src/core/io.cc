#include "drnsim/core/io.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <png.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "drnsim/core/error.h"

namespace drnsim {

void WriteFileAtomic(const std::string& path, std::string_view bytes) {
  namespace fs = std::filesystem;
  fs::path target(path);
  if (target.has_parent_path()) fs::create_directories(target.parent_path());
  static std::atomic<unsigned> counter{0};
  std::string tmp = fmt::format("{}.tmp.{}.{}", path, ::getpid(), counter++);
  int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw std::runtime_error(fmt::format("cannot write {}: open failed", path));
  size_t done = 0;
  while (done < bytes.size()) {
    ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n <= 0) {
      ::close(fd);
      ::unlink(tmp.c_str());
      throw std::runtime_error(fmt::format("cannot write {}: write failed", path));
    }
    done += static_cast<size_t>(n);
  }
  ::fsync(fd);
  ::close(fd);
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw std::runtime_error(fmt::format("cannot write {}: rename failed", path));
  }
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowInputError(path, 0, "", "a file that cannot be opened", "a readable file");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

namespace {
void PngWriteToString(png_structp png, png_bytep data, png_size_t len) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), len);
}
void PngFlush(png_structp) {}
}  // namespace

void WritePng(const std::string& path, const Image8& image) {
  DRNSIM_DEMAND(image.channels == 1 || image.channels == 3);
  DRNSIM_DEMAND(image.pixels.size() ==
                static_cast<size_t>(image.width) * image.height * image.channels);
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  std::string bytes;
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    throw std::runtime_error(fmt::format("cannot encode PNG {}", path));
  }
  png_set_write_fn(png, &bytes, PngWriteToString, PngFlush);
  png_set_IHDR(png, info, image.width, image.height, 8,
               image.channels == 1 ? PNG_COLOR_TYPE_GRAY : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y) {
    png_write_row(png,
                  const_cast<png_bytep>(image.pixels.data() +
                                        static_cast<size_t>(y) * image.width * image.channels));
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  WriteFileAtomic(path, bytes);
}

void WritePgm(const std::string& path, const Image8& image) {
  DRNSIM_DEMAND(image.channels == 1);
  std::string bytes = fmt::format("P5\n{} {}\n255\n", image.width, image.height);
  bytes.append(reinterpret_cast<const char*>(image.pixels.data()), image.pixels.size());
  WriteFileAtomic(path, bytes);
}

Image8 ReadPgm(const std::string& path) {
  std::string data = ReadFile(path);
  size_t pos = 0;
  auto bad = [&](const std::string& what) -> void {
    ThrowInputError(path, 0, "", what, "a PGM image (P5 or P2, maxval <= 255)");
  };
  // Next header token, skipping whitespace and '#' comments.
  auto token = [&]() -> std::string {
    while (pos < data.size()) {
      if (std::isspace(static_cast<unsigned char>(data[pos]))) {
        ++pos;
      } else if (data[pos] == '#') {
        while (pos < data.size() && data[pos] != '\n') ++pos;
      } else {
        break;
      }
    }
    size_t start = pos;
    while (pos < data.size() && !std::isspace(static_cast<unsigned char>(data[pos]))) ++pos;
    return data.substr(start, pos - start);
  };
  std::string magic = token();
  if (magic != "P5" && magic != "P2") bad(fmt::format("magic '{}'", magic.substr(0, 8)));
  auto number = [&](const char* what) -> int {
    std::string t = token();
    char* end = nullptr;
    long v = std::strtol(t.c_str(), &end, 10);
    if (t.empty() || *end != '\0' || v <= 0 || v > 1000000) bad(fmt::format("{} '{}'", what, t));
    return static_cast<int>(v);
  };
  Image8 img;
  img.width = number("width");
  img.height = number("height");
  int maxval = number("maxval");
  if (maxval > 255) bad(fmt::format("maxval {}", maxval));
  size_t n = static_cast<size_t>(img.width) * img.height;
  img.pixels.resize(n);
  if (magic == "P5") {
    ++pos;  // exactly one whitespace byte after maxval
    if (data.size() < pos + n)
      bad(fmt::format("{} pixel bytes for a {}x{} image", data.size() - std::min(pos, data.size()),
                      img.width, img.height));
    for (size_t i = 0; i < n; ++i)
      img.pixels[i] = static_cast<uint8_t>(
          (static_cast<unsigned char>(data[pos + i]) * 255 + maxval / 2) / maxval);
  } else {
    for (size_t i = 0; i < n; ++i) {
      std::string t = token();
      if (t.empty()) bad("too few pixel values");
      int v = std::atoi(t.c_str());
      img.pixels[i] = static_cast<uint8_t>(std::clamp(v, 0, maxval) * 255 / maxval);
    }
  }
  return img;
}

}  // namespace drnsim
