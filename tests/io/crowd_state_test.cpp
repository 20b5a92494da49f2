// The recorded crowd state file (io/crowd_state.h): the committed version-1 fixture reads back the
// values make_bad_states.py wrote; writer -> reader round-trips every float bit for bit (the
// property range rendering relies on); the writer leaves nothing behind unless finished.
#include <bit>
#include <cstring>
#include <fstream>

#include <gtest/gtest.h>

#include "io/crowd_state.h"
#include "io/input_error.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

TEST(CrowdState, VersionOneFixtureReadsTheValuesItWasWrittenWith) {
  CrowdStateReader r(test::source_dir() / "tests" / "data" / "state_v1.csst");
  const CrowdStateHeader& h = r.header();
  EXPECT_EQ(h.characters, 2u);
  EXPECT_EQ(h.styles, 2u);
  EXPECT_EQ(h.sources, 3u);
  EXPECT_EQ(h.joints, 3u);
  EXPECT_EQ(h.frames, 3u);
  EXPECT_EQ(h.fps, 30.0);
  EXPECT_EQ(h.model_fingerprint, 0x0123456789ABCDEFull);
  EXPECT_EQ(h.scene_fingerprint, 0xFEDCBA9876543210ull);
  ASSERT_EQ(r.tints().size(), 2u);
  EXPECT_FLOAT_EQ(r.tints()[1].upper.y, 0.3f);
  EXPECT_FLOAT_EQ(r.tints()[1].lower.z, 0.5f);
  CrowdStateFrame f;
  r.read_frame(2, f);
  // make_bad_states.py frame_floats(2).
  EXPECT_EQ(f.camera_position, glm::vec3(0.0f, 4.0f, -8.0f));
  EXPECT_EQ(f.camera_target, glm::vec3(0.0f, 1.0f, 0.0f));
  EXPECT_EQ(f.camera_fov_degrees, 40.0f);
  ASSERT_EQ(f.controls.size(), 2u);
  EXPECT_EQ(f.controls[1], glm::vec4(2.0f, 1.0f, 0.125f, 1.0625f));
  EXPECT_EQ(f.blends, (std::vector<float>{1.0f, 0.0f, 1.0f, 0.5f}));
  EXPECT_EQ(f.y, (std::vector<float>{-0.75f, -0.5f, -0.25f, -0.5f, 0.0f, 0.5f}));
  EXPECT_EQ(f.ydot, (std::vector<float>{-0.125f, -0.25f, -0.375f, 0.125f, 0.0f, -0.125f}));
  EXPECT_THROW(r.read_frame(3, f), InputError);
  EXPECT_EQ(crowd_state_frame_bytes(h), 4u * (7u + 2u * (4u + 2u + 6u)));
}

CrowdStateFrame test_frame(const CrowdStateHeader& h, uint64_t f) {
  CrowdStateFrame fr;
  const size_t n = h.characters;
  // Floats with full mantissas (not round numbers) so that any narrowing would show.
  auto v = [&](size_t i) {
    return std::bit_cast<float>(uint32_t(0x3f800000u + 2654435761u * uint32_t(i + 97 * f)) &
                                0x3fffffffu);
  };
  fr.camera_position = glm::vec3(v(1), v(2) + 5.0f, v(3));
  fr.camera_target = glm::vec3(v(4), v(5), v(6) - 9.0f);
  fr.camera_fov_degrees = 30.0f + v(7);
  for (size_t c = 0; c < n; ++c)
    fr.controls.push_back(glm::vec4(v(10 + c), -v(20 + c), v(30 + c), 0.5f + v(40 + c)));
  for (size_t i = 0; i < n * h.styles; ++i) fr.blends.push_back(v(100 + i));
  for (size_t i = 0; i < n * h.sources; ++i) fr.y.push_back(-v(200 + i));
  for (size_t i = 0; i < n * h.sources; ++i) fr.ydot.push_back(v(300 + i));
  return fr;
}

TEST(CrowdState, WriterAndReaderRoundTripEveryBit) {
  const std::filesystem::path dir = test::scratch_dir("crowd_state_round_trip");
  CrowdStateHeader h;
  h.characters = 5;
  h.styles = 7;
  h.sources = 3;
  h.joints = 19;
  h.frames = 4;
  h.fps = 24.0;
  h.model_fingerprint = 42;
  h.scene_fingerprint = 7;
  std::vector<CrowdStateTint> tints(5);
  for (size_t c = 0; c < 5; ++c) tints[c] = {glm::vec4(0.1f * float(c)), glm::vec4(0.3f)};
  const std::filesystem::path path = dir / "s.bin";
  {
    CrowdStateWriter w(path, h, tints);
    for (uint64_t f = 0; f < h.frames; ++f) w.add(test_frame(h, f));
    EXPECT_FALSE(std::filesystem::exists(path)) << "visible before finish()";
    w.finish();
  }
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  EXPECT_EQ(std::filesystem::file_size(path), 64u + 5u * 32u + 4u * crowd_state_frame_bytes(h));
  CrowdStateReader r(path);
  EXPECT_EQ(r.header().joints, 19u);
  EXPECT_EQ(r.header().fps, 24.0);
  EXPECT_EQ(r.tints()[3].upper, glm::vec4(0.1f * 3.0f));
  // Read out of order, as a range render seeks.
  for (uint64_t f : {3u, 0u, 2u, 1u}) {
    CrowdStateFrame got;
    r.read_frame(f, got);
    const CrowdStateFrame want = test_frame(h, f);
    EXPECT_EQ(std::memcmp(&got.camera_position, &want.camera_position, sizeof(glm::vec3)), 0);
    EXPECT_EQ(std::memcmp(&got.camera_target, &want.camera_target, sizeof(glm::vec3)), 0);
    EXPECT_EQ(got.camera_fov_degrees, want.camera_fov_degrees);
    EXPECT_EQ(std::memcmp(got.controls.data(), want.controls.data(),
                          want.controls.size() * sizeof(glm::vec4)),
              0);
    EXPECT_EQ(got.blends, want.blends);
    EXPECT_EQ(got.y, want.y);
    EXPECT_EQ(got.ydot, want.ydot);
  }
  // The same bytes in memory read the same.
  std::ifstream in(path, std::ios::binary);
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
  CrowdStateReader m(bytes, "memory");
  CrowdStateFrame a, b;
  m.read_frame(2, a);
  r.read_frame(2, b);
  EXPECT_EQ(a.y, b.y);
}

TEST(CrowdState, UnfinishedWriterLeavesNoFileAndBadFramesAreRefused) {
  const std::filesystem::path dir = test::scratch_dir("crowd_state_unfinished");
  CrowdStateHeader h;
  h.characters = 2;
  h.styles = 1;
  h.sources = 2;
  h.joints = 3;
  h.frames = 3;
  const std::vector<CrowdStateTint> tints(2);
  const std::filesystem::path path = dir / "s.bin";
  {
    CrowdStateWriter w(path, h, tints);
    w.add(test_frame(h, 0));
    CrowdStateFrame bad = test_frame(h, 1);
    bad.controls[1].w = 0.0f;  // cadence 0: the reader would refuse it, so the writer does
    EXPECT_THROW(w.add(bad), InputError);
    EXPECT_THROW(w.finish(), std::logic_error);  // one frame of three
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  CrowdStateHeader absurd = h;
  absurd.characters = 0;
  EXPECT_THROW(CrowdStateWriter(path, absurd, {}), InputError);
}

TEST(CrowdState, Fnv1aMatchesTheReferenceValues) {
  // FNV-1a 64 test vectors (Fowler, Noll, Vo): "" and "a".
  EXPECT_EQ(fnv1a64({}), 0xcbf29ce484222325ull);
  const uint8_t a[] = {'a'};
  EXPECT_EQ(fnv1a64(a), 0xaf63dc4c8601ec8cull);
}

}  // namespace
}  // namespace crowdsynth
