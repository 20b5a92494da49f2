// Video output through ffmpeg: the stream ffprobe reads back (frame count, size, rate, codec,
// pixel format), the colours and row order of decoded frames, and the failure paths (ffmpeg
// missing, failing or dying early; abandoned videos) leaving no file behind. Tests that need
// ffmpeg skip with a message when it is not installed (tools/setup installs it).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/input_error.h"
#include "io/video_writer.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

#define REQUIRE_FFMPEG()                                                 \
  if (find_program("ffmpeg").empty() || find_program("ffprobe").empty()) \
  GTEST_SKIP() << "ffmpeg/ffprobe not on PATH (tools/setup installs them): skipping a video test"

// Output of a shell command (stdout only).
std::string run(const std::string& command) {
  std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen(command.c_str(), "r"), pclose);
  std::string out;
  if (!pipe) return out;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof(buffer), pipe.get())) > 0) out.append(buffer, n);
  return out;
}

// Frame k: top half colour A_k, bottom half colour B_k (so a flipped image is caught).
std::vector<uint8_t> frame(int w, int h, int k) {
  std::vector<uint8_t> px(size_t(w) * h * 4);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      uint8_t* p = &px[(size_t(y) * w + x) * 4];
      const bool top = y < h / 2;
      p[0] = uint8_t(top ? 200 : 30);
      p[1] = uint8_t(top ? 40 + 10 * k : 180);
      p[2] = uint8_t(top ? 50 : 220 - 10 * k);
      p[3] = 255;
    }
  return px;
}

std::filesystem::path fake_ffmpeg(const std::filesystem::path& dir, const std::string& body) {
  const std::filesystem::path p = dir / "ffmpeg";
  std::ofstream(p) << "#!/bin/sh\n" << body << "\n";
  std::filesystem::permissions(p, std::filesystem::perms::owner_all);
  return p;
}

TEST(VideoWriter, FindsProgramsOnPath) {
  EXPECT_FALSE(find_program("sh").empty());
  EXPECT_TRUE(find_program("crowdsynth-no-such-program").empty());
  EXPECT_TRUE(find_program("/nonexistent/ffmpeg").empty());
}

TEST(VideoWriter, RejectsBadSettingsBeforeStarting) {
  const auto dir = test::scratch_dir("video_bad_settings");
  EXPECT_THROW(video_container(dir / "a.avi"), InputError);
  EXPECT_EQ(video_container(dir / "a.MP4"), "mp4");
  EXPECT_EQ(video_container(dir / "a.mkv"), "matroska");
  EXPECT_THROW(VideoWriter(dir / "a.mp4", VideoSettings{63, 48, 30.0}), InputError);
  EXPECT_THROW(VideoWriter(dir / "a.mp4", VideoSettings{64, 48, 0.0}), InputError);
  VideoSettings missing{64, 48, 30.0};
  missing.ffmpeg = "/nonexistent/ffmpeg";
  try {
    VideoWriter w(dir / "a.mp4", missing);
    FAIL() << "a missing ffmpeg must throw";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

TEST(VideoWriter, StreamHasTheFramesSizeAndRate) {
  REQUIRE_FFMPEG();
  const auto dir = test::scratch_dir("video_stream");
  const auto path = dir / "clip.mp4";
  const int w = 96, h = 64, n = 10;
  {
    VideoWriter v(path, VideoSettings{w, h, 24.0});
    for (int k = 0; k < n; ++k) v.submit(frame(w, h, k));
    v.finish();
    EXPECT_EQ(v.frames_written(), n);
  }
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(dir / "clip.mp4.tmp"));
  const std::string probe =
      run("ffprobe -v error -select_streams v:0 -count_frames -show_entries "
          "stream=codec_name,pix_fmt,width,height,r_frame_rate,nb_read_frames -of "
          "default=noprint_wrappers=1 '" +
          path.string() + "'");
  EXPECT_NE(probe.find("codec_name=h264"), std::string::npos) << probe;
  EXPECT_NE(probe.find("pix_fmt=yuv420p"), std::string::npos) << probe;
  EXPECT_NE(probe.find("width=96\n"), std::string::npos) << probe;
  EXPECT_NE(probe.find("height=64\n"), std::string::npos) << probe;
  EXPECT_NE(probe.find("r_frame_rate=24/1"), std::string::npos) << probe;
  EXPECT_NE(probe.find("nb_read_frames=10\n"), std::string::npos) << probe;

  // Decoded back: every frame's halves have their colours (within H.264 + yuv420p error).
  const std::string rgb =
      run("ffmpeg -v error -i '" + path.string() + "' -f rawvideo -pix_fmt rgb24 pipe:1");
  ASSERT_EQ(rgb.size(), size_t(w) * h * 3 * n);
  for (int k = 0; k < n; ++k) {
    const std::vector<uint8_t> want = frame(w, h, k);
    for (int y : {h / 4, 3 * h / 4}) {
      const size_t px = size_t(y) * w + w / 2;
      for (int c = 0; c < 3; ++c) {
        const int got = static_cast<unsigned char>(rgb[(size_t(k) * w * h + px) * 3 + c]);
        EXPECT_NEAR(got, want[px * 4 + c], 8) << "frame " << k << " row " << y << " channel " << c;
      }
    }
  }
}

TEST(VideoWriter, FailingFfmpegLeavesNoFileAndReportsItsOutput) {
  const auto dir = test::scratch_dir("video_fails");
  VideoSettings s{64, 48, 30.0};
  // Reads all input, complains and fails (an encoder error at the end).
  s.ffmpeg = fake_ffmpeg(dir, "cat > /dev/null; echo 'fake encoder broke' >&2; exit 3").string();
  const auto path = dir / "out.mp4";
  try {
    VideoWriter v(path, s);
    for (int k = 0; k < 3; ++k) v.submit(frame(64, 48, k));
    v.finish();
    FAIL() << "finish must throw";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("exit code 3"), std::string::npos) << what;
    EXPECT_NE(what.find("fake encoder broke"), std::string::npos) << what;
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(dir / "out.mp4.tmp"));
}

TEST(VideoWriter, FfmpegDyingEarlyIsAnError) {
  const auto dir = test::scratch_dir("video_dies");
  VideoSettings s{640, 480, 30.0};
  // Exits without reading: the writes fail with EPIPE (and no SIGPIPE kills the test).
  s.ffmpeg = fake_ffmpeg(dir, "echo 'no such encoder' >&2; exit 1").string();
  const auto path = dir / "out.mp4";
  bool thrown = false;
  try {
    VideoWriter v(path, s);
    for (int k = 0; k < 20; ++k) v.submit(frame(640, 480, k));
    v.finish();
  } catch (const std::runtime_error& e) {
    thrown = true;
    EXPECT_NE(std::string(e.what()).find("no such encoder"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(thrown);
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(dir / "out.mp4.tmp"));
}

TEST(VideoWriter, AbandonedVideoLeavesNoFile) {
  REQUIRE_FFMPEG();
  const auto dir = test::scratch_dir("video_abandon");
  const auto path = dir / "out.mp4";
  {
    VideoWriter v(path, VideoSettings{64, 48, 30.0});
    for (int k = 0; k < 5; ++k) v.submit(frame(64, 48, k));
    v.abandon();
  }
  {
    VideoWriter v(path, VideoSettings{64, 48, 30.0});
    v.submit(frame(64, 48, 0));
  }  // destroyed without finish(): abandoned too
  EXPECT_TRUE(std::filesystem::is_empty(dir));
}

}  // namespace
}  // namespace crowdsynth
