// PNG output: exact round trip, atomic writes, clear errors, and the threaded sequence writer.
#include <filesystem>
#include <vector>

#include <gtest/gtest.h>

#include "io/png_writer.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

std::vector<uint8_t> pattern(int w, int h, int seed) {
  std::vector<uint8_t> px(size_t(w) * h * 4);
  for (size_t i = 0; i < px.size(); ++i) px[i] = uint8_t((i * 7 + seed * 13 + (i >> 5)) & 0xff);
  return px;
}

TEST(PngWriter, RoundTripIsExactAtEveryLevel) {
  auto dir = test::scratch_dir("png_roundtrip");
  const int w = 37, h = 11;
  std::vector<uint8_t> px = pattern(w, h, 1);
  for (int level : {0, 1, 6, 9}) {
    auto path = dir / ("level" + std::to_string(level) + ".png");
    write_png(path, px, w, h, level);
    int rw = 0, rh = 0;
    EXPECT_EQ(read_png(path, rw, rh), px) << "level " << level;
    EXPECT_EQ(rw, w);
    EXPECT_EQ(rh, h);
    EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  }
}

TEST(PngWriter, MissingFolderIsAClearErrorAndLeavesNothing) {
  auto dir = test::scratch_dir("png_missing");
  auto path = dir / "no_such_folder" / "a.png";
  std::vector<uint8_t> px = pattern(4, 4, 2);
  try {
    write_png(path, px, 4, 4);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_folder"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(PngWriter, SizeMismatchIsRejected) {
  std::vector<uint8_t> px(10);
  EXPECT_THROW(encode_png(px, 4, 4, 6), std::runtime_error);
}

TEST(PngSequenceWriter, WritesEveryFrameInAnyThreadCount) {
  for (int threads : {1, 3}) {
    auto dir = test::scratch_dir("png_sequence_" + std::to_string(threads));
    PngSequenceWriter writer(16, 8, 3, threads, 2);
    for (int f = 0; f < 12; ++f) writer.submit(dir / ("f" + std::to_string(f) + ".png"), pattern(16, 8, f));
    writer.finish();
    EXPECT_EQ(writer.frames_written(), 12);
    for (int f = 0; f < 12; ++f) {
      int w = 0, h = 0;
      EXPECT_EQ(read_png(dir / ("f" + std::to_string(f) + ".png"), w, h), pattern(16, 8, f)) << f;
    }
  }
}

TEST(PngSequenceWriter, WorkerErrorsReachTheCaller) {
  auto dir = test::scratch_dir("png_sequence_error");
  PngSequenceWriter writer(8, 8, 3, 2, 2);
  writer.submit(dir / "missing" / "f0.png", pattern(8, 8, 0));
  EXPECT_THROW(
      {
        for (int f = 1; f < 50; ++f) writer.submit(dir / ("f" + std::to_string(f) + ".png"), pattern(8, 8, f));
        writer.finish();
      },
      std::runtime_error);
}

}  // namespace
}  // namespace crowdsynth
