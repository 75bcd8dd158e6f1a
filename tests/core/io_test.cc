// Atomic output and image round trips.
#include <gtest/gtest.h>

#include <filesystem>

#include "drnsim/core/error.h"
#include "drnsim/core/io.h"
#include "test_support.h"

namespace drnsim {
namespace {

TEST(Io, AtomicWriteReplacesAndLeavesNoTemporaries) {
  std::string dir = test::TempDir();
  std::string path = dir + "/sub/out.txt";
  WriteFileAtomic(path, "first");
  WriteFileAtomic(path, "second");
  EXPECT_EQ(ReadFile(path), "second");
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/sub")) {
    (void)e;
    ++files;
  }
  EXPECT_EQ(files, 1);
}

TEST(Io, PgmRoundTrip) {
  std::string dir = test::TempDir();
  Image8 img;
  img.width = 3;
  img.height = 2;
  img.pixels = {0, 10, 20, 200, 254, 255};
  WritePgm(dir + "/a.pgm", img);
  Image8 back = ReadPgm(dir + "/a.pgm");
  EXPECT_EQ(back.width, 3);
  EXPECT_EQ(back.height, 2);
  EXPECT_EQ(back.pixels, img.pixels);
}

TEST(Io, AsciiPgmAndComments) {
  std::string dir = test::TempDir();
  WriteFileAtomic(dir + "/a.pgm", "P2\n# comment\n2 1\n100\n0 100\n");
  Image8 img = ReadPgm(dir + "/a.pgm");
  ASSERT_EQ(img.pixels.size(), 2u);
  EXPECT_EQ(img.pixels[0], 0);
  EXPECT_EQ(img.pixels[1], 255);  // scaled from maxval 100
}

TEST(Io, TruncatedPgmIsAnInputError) {
  std::string dir = test::TempDir();
  WriteFileAtomic(dir + "/t.pgm", "P5\n4 4\n255\nabc");
  EXPECT_THROW(ReadPgm(dir + "/t.pgm"), InputError);
}

TEST(Io, PngHasSignatureAndSize) {
  std::string dir = test::TempDir();
  Image8 img;
  img.width = 5;
  img.height = 4;
  img.channels = 3;
  img.pixels.assign(5 * 4 * 3, 128);
  WritePng(dir + "/a.png", img);
  std::string bytes = ReadFile(dir + "/a.png");
  ASSERT_GT(bytes.size(), 24u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  // IHDR width and height, big-endian at offsets 16 and 20.
  auto be32 = [&](size_t o) {
    return (uint8_t(bytes[o]) << 24) | (uint8_t(bytes[o + 1]) << 16) |
           (uint8_t(bytes[o + 2]) << 8) | uint8_t(bytes[o + 3]);
  };
  EXPECT_EQ(be32(16), 5u);
  EXPECT_EQ(be32(20), 4u);
}

}  // namespace
}  // namespace drnsim
