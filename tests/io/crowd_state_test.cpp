// The recorded crowd state file (io/crowd_state.h): the committed version-1, -2 and -3 fixtures
// read back the values make_bad_states.py wrote (version 1: every character the humanoid at scale
// 1) and the version-1 one writes back to its own bytes; writer -> reader round-trips every float
// bit for bit (the property range rendering relies on), the bodies included; the writer leaves
// nothing behind unless finished and writes no bodies into a version-1 file.
#include <bit>
#include <cstring>
#include <fstream>

#include <limits>

#include <gtest/gtest.h>

#include "base/input_error.h"
#include "io/crowd_state.h"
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
  EXPECT_EQ(h.version, 1u);
  EXPECT_TRUE(r.bodies().files.empty());
  ASSERT_EQ(r.bodies().characters.size(), 2u);
  for (const CrowdStateBody& b : r.bodies().characters) {
    EXPECT_EQ(b.type, 0u);
    EXPECT_EQ(b.height_scale, 1.0f);
    EXPECT_EQ(b.width_scale, 1.0f);
  }
}

std::vector<uint8_t> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)),
                              std::istreambuf_iterator<char>());
}

// Read, then written with the header (version 1) and bodies the reader returned: the same bytes.
TEST(CrowdState, VersionOneFixtureWritesBackToItsOwnBytes) {
  const std::filesystem::path fixture = test::source_dir() / "tests" / "data" / "state_v1.csst";
  CrowdStateReader r(fixture);
  const std::filesystem::path path = test::scratch_dir("crowd_state_v1_back") / "s.csst";
  {
    CrowdStateWriter w(path, r.header(), r.tints(), r.bodies());
    CrowdStateFrame f;
    for (uint64_t i = 0; i < r.header().frames; ++i) {
      r.read_frame(i, f);
      w.add(f);
    }
    w.finish();
  }
  EXPECT_EQ(read_bytes(path), read_bytes(fixture));
}

TEST(CrowdState, VersionTwoFixtureReadsItsBodies) {
  CrowdStateReader r(test::source_dir() / "tests" / "data" / "state_v2.csst");
  EXPECT_EQ(r.header().version, 2u);
  EXPECT_EQ(r.header().characters, 2u);
  EXPECT_EQ(r.header().model_fingerprint, 0x0123456789ABCDEFull);
  ASSERT_EQ(r.bodies().files.size(), 1u);
  EXPECT_EQ(r.bodies().files[0].path, "/crowd/assets/characters/knight.json");
  EXPECT_EQ(r.bodies().files[0].body_fingerprint, 0x1122334455667788ull);
  ASSERT_EQ(r.bodies().characters.size(), 2u);
  EXPECT_EQ(r.bodies().characters[0].type, 0u);
  EXPECT_EQ(r.bodies().characters[1].type, 1u);
  EXPECT_EQ(r.bodies().characters[1].height_scale, 1.25f);
  EXPECT_EQ(r.bodies().characters[1].width_scale, 0.875f);
  EXPECT_FLOAT_EQ(r.tints()[1].upper.y, 0.3f);
  // The frames follow the bodies: the same values as the version-1 fixture's.
  CrowdStateReader v1(test::source_dir() / "tests" / "data" / "state_v1.csst");
  CrowdStateFrame a, b;
  for (uint64_t f = 0; f < 3; ++f) {
    r.read_frame(f, a);
    v1.read_frame(f, b);
    EXPECT_EQ(a.controls, b.controls);
    EXPECT_EQ(a.y, b.y);
    EXPECT_EQ(a.ydot, b.ydot);
  }
}

// Version 3 (checksums): the same values as the version-2 fixture, and written back to its bytes.
TEST(CrowdState, VersionThreeFixtureReadsAndWritesBackToItsOwnBytes) {
  const std::filesystem::path fixture = test::source_dir() / "tests" / "data" / "state_v3.csst";
  CrowdStateReader r(fixture);
  CrowdStateReader v2(test::source_dir() / "tests" / "data" / "state_v2.csst");
  EXPECT_EQ(r.header().version, 3u);
  ASSERT_EQ(r.bodies().files.size(), 1u);
  EXPECT_EQ(r.bodies().files[0].path, v2.bodies().files[0].path);
  EXPECT_EQ(r.bodies().characters[1].width_scale, 0.875f);
  const std::filesystem::path path = test::scratch_dir("crowd_state_v3_back") / "s.csst";
  {
    CrowdStateWriter w(path, r.header(), r.tints(), r.bodies());
    CrowdStateFrame a, b;
    for (uint64_t i = 0; i < r.header().frames; ++i) {
      r.read_frame(i, a);
      v2.read_frame(i, b);
      EXPECT_EQ(a.y, b.y);
      EXPECT_EQ(a.controls, b.controls);
      EXPECT_EQ(a.gait, std::vector<float>(r.header().characters, 1.0f)) << "version 3 walks at amplitude 1";
      w.add(a);
    }
    w.finish();
  }
  EXPECT_EQ(read_bytes(path), read_bytes(fixture));
}

// Issue 18, item 11: any single damaged byte of a version-3 file is refused, when it is opened or
// when its frame is read, naming the part it sits in. Every byte, two damages each.
TEST(CrowdState, EveryDamagedByteOfVersionThreeIsRefused) {
  const std::vector<uint8_t> good = read_bytes(test::source_dir() / "tests" / "data" / "state_v3.csst");
  ASSERT_GT(good.size(), 80u);
  for (size_t i = 0; i < good.size(); ++i) {
    for (uint8_t x : {uint8_t(0x01), uint8_t(0xff)}) {
      std::vector<uint8_t> b = good;
      b[i] ^= x;
      std::string error;
      try {
        CrowdStateReader r(b, "damaged.csst");
        CrowdStateFrame f;
        for (uint64_t k = 0; k < r.header().frames; ++k) r.read_frame(k, f);
      } catch (const InputError& e) {
        error = e.what();
      }
      ASSERT_FALSE(error.empty()) << "byte " << i << " ^ " << int(x) << " was accepted";
      ASSERT_EQ(error.rfind("damaged.csst: ", 0), 0u) << error;
    }
  }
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
  // Stride amplitudes in [0.5, 1) with full mantissas, and one standing character.
  for (size_t c = 0; c < n; ++c) fr.gait.push_back(c == 2 ? 0.0f : std::bit_cast<float>(0x3f000000u + 977u * uint32_t(c + f)));
  // Foot plants from version 5 on: targets with full mantissas, weights in [0, 1) and one 1;
  // from version 6 on, swing clearances on the right feet of characters 3, 4 (unplanted: weight
  // 0); from version 7 on, character 4's right foot both planted and cleared (being let go).
  if (h.version >= 5)
    for (size_t c = 0; c < n; ++c)
      for (size_t k = 0; k < 2; ++k) {
        fr.plants.push_back(v(500 + 6 * c + 3 * k) * 3.0f);
        fr.plants.push_back(-v(501 + 6 * c + 3 * k));
        const float w = c == 1 && k == 0 ? 1.0f : 0.5f * v(502 + 6 * c + 3 * k);
        const bool cleared = h.version >= 6 && c >= 3 && k == 1, both = h.version >= 7 && c == 4 && k == 1;
        fr.plants.push_back(cleared && !both ? 0.0f : w);
        fr.plants.push_back(cleared ? 0.5f * v(503 + 6 * c + 3 * k) : 0.0f);
      }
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
  // Two character files (paths of different lengths, one not ASCII) and sizes with full mantissas.
  CrowdStateBodies bodies;
  bodies.files = {{"/farm/characters/knight.json", 0x9E3779B97F4A7C15ull},
                  {"rel/\xc3\xa9quipe/rogue.json", 3}};
  for (uint32_t c = 0; c < 5; ++c)
    bodies.characters.push_back({c % 3, std::bit_cast<float>(0x3f8ccccdu + 977u * c),
                                 std::bit_cast<float>(0x3f666666u + 31u * c)});
  const std::filesystem::path path = dir / "s.bin";
  {
    CrowdStateWriter w(path, h, tints, bodies);
    for (uint64_t f = 0; f < h.frames; ++f) w.add(test_frame(h, f));
    EXPECT_FALSE(std::filesystem::exists(path)) << "visible before finish()";
    w.finish();
  }
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  const uint64_t table = (12u + 28u) + (12u + 22u);
  EXPECT_EQ(std::filesystem::file_size(path),
            80u + 5u * 32u + table + 5u * 12u + 4u * crowd_state_frame_bytes(h));
  EXPECT_EQ(crowd_state_frame_bytes(h), 4u * (7u + 5u * (4u + 7u + 6u + 1u + 8u)) + 4u);  // + the CRC
  CrowdStateReader r(path);
  EXPECT_EQ(r.header().version, 7u);
  EXPECT_EQ(kCrowdStateVersion, 7u);
  EXPECT_EQ(r.header().joints, 19u);
  ASSERT_EQ(r.bodies().files.size(), 2u);
  for (size_t t = 0; t < 2; ++t) {
    EXPECT_EQ(r.bodies().files[t].path, bodies.files[t].path);
    EXPECT_EQ(r.bodies().files[t].body_fingerprint, bodies.files[t].body_fingerprint);
  }
  ASSERT_EQ(r.bodies().characters.size(), 5u);
  for (size_t c = 0; c < 5; ++c) {
    EXPECT_EQ(r.bodies().characters[c].type, bodies.characters[c].type);
    EXPECT_EQ(std::bit_cast<uint32_t>(r.bodies().characters[c].height_scale),
              std::bit_cast<uint32_t>(bodies.characters[c].height_scale));
    EXPECT_EQ(std::bit_cast<uint32_t>(r.bodies().characters[c].width_scale),
              std::bit_cast<uint32_t>(bodies.characters[c].width_scale));
  }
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
    EXPECT_EQ(got.gait, want.gait);
    ASSERT_EQ(want.plants.size(), 40u);
    EXPECT_EQ(got.plants, want.plants);
  }
  // Version 6 (3 floats a foot, a negative weight the clearance) reads back to the same plants.
  CrowdStateHeader h6 = h;
  h6.version = 6;
  const std::filesystem::path path6 = dir / "s6.bin";
  {
    CrowdStateWriter w(path6, h6, tints, bodies);
    for (uint64_t f = 0; f < h6.frames; ++f) w.add(test_frame(h6, f));
    w.finish();
  }
  CrowdStateReader r6(path6);
  EXPECT_EQ(r6.header().version, 6u);
  EXPECT_EQ(crowd_state_frame_bytes(h6), 4u * (7u + 5u * (4u + 7u + 6u + 1u + 6u)) + 4u);
  for (uint64_t f = 0; f < h6.frames; ++f) {
    CrowdStateFrame got;
    r6.read_frame(f, got);
    const CrowdStateFrame want = test_frame(h6, f);
    EXPECT_GT(want.plants[4 * 7 + 3], 0.0f) << "character 3's right foot is cleared";
    EXPECT_EQ(got.plants, want.plants);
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
    bad = test_frame(h, 1);
    bad.gait[0] = 1.25f;  // a stride amplitude outside [0, 1]
    EXPECT_THROW(w.add(bad), InputError);
    bad.gait.resize(1);  // one amplitude for two characters
    EXPECT_THROW(w.add(bad), std::logic_error);
    bad = test_frame(h, 1);
    bad.plants[6] = 1.5f;  // the right foot's plant weight outside [0, 1]
    EXPECT_THROW(w.add(bad), InputError);
    bad.plants[6] = -0.5f;
    EXPECT_THROW(w.add(bad), InputError);
    bad = test_frame(h, 1);
    bad.plants[7] = 1.5f;  // a swing clearance above 1
    EXPECT_THROW(w.add(bad), InputError);
    bad = test_frame(h, 1);
    bad.plants[0] = std::numeric_limits<float>::infinity();  // a target not finite
    EXPECT_THROW(w.add(bad), InputError);
    bad.plants.resize(8);  // plants of one character for two
    EXPECT_THROW(w.add(bad), std::logic_error);
    EXPECT_THROW(w.finish(), std::logic_error);  // one frame of three
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  CrowdStateHeader absurd = h;
  absurd.characters = 0;
  EXPECT_THROW(CrowdStateWriter(path, absurd, {}), InputError);
  // Bodies the reader would refuse, or bodies in a version-1 file (which cannot hold them).
  CrowdStateBodies bad;
  bad.characters = {{1, 1.0f, 1.0f}, {0, 1.0f, 1.0f}};  // type 1 without a character file
  EXPECT_THROW(CrowdStateWriter(path, h, tints, bad), InputError);
  bad.characters = {{0, 1.0f, 1.0f}, {0, 0.0f, 1.0f}};  // height scale 0
  EXPECT_THROW(CrowdStateWriter(path, h, tints, bad), InputError);
  bad.characters = {{0, 1.0f, 1.0f}};  // one body for two characters
  EXPECT_THROW(CrowdStateWriter(path, h, tints, bad), InputError);
  CrowdStateHeader v1 = h;
  v1.version = 1;
  CrowdStateBodies sized;
  sized.characters = {{0, 1.0f, 1.0f}, {0, 1.1f, 1.0f}};
  EXPECT_THROW(CrowdStateWriter(path, v1, tints, sized), InputError);
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  // A version-3 file cannot record a walker that slows or stands (stride amplitude below 1), a
  // version-4 file no foot plant.
  CrowdStateHeader v3 = h;
  v3.version = 3;
  {
    CrowdStateWriter w(path, v3, tints);
    EXPECT_THROW(w.add(test_frame(h, 0)), std::logic_error);
  }
  CrowdStateHeader v4 = h;
  v4.version = 4;
  {
    CrowdStateWriter w(path, v4, tints);
    CrowdStateFrame planted = test_frame(v4, 0);
    planted.plants.assign(16, 0.0f);
    w.add(planted);  // weights 0: nothing planted, which version 4 can say
    planted.plants[2] = 1.0f;
    EXPECT_THROW(w.add(planted), std::logic_error);
  }
  // A version-5 file records plants but no swing clearance, a version-6 file no foot both
  // planted and cleared (a plant being let go).
  for (uint32_t version : {5u, 6u}) {
    CrowdStateHeader old = h;
    old.version = version;
    CrowdStateWriter w(path, old, tints);
    CrowdStateFrame planted = test_frame(old, 0);
    w.add(planted);
    planted.plants[6] = 0.0f;  // character 0's right foot: cleared, not planted
    planted.plants[7] = 0.5f;
    if (version == 5) {
      EXPECT_THROW(w.add(planted), std::logic_error);
      continue;
    }
    w.add(planted);
    planted.plants[6] = 0.25f;  // and planted
    EXPECT_THROW(w.add(planted), std::logic_error);
  }
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
}

TEST(CrowdState, Fnv1aMatchesTheReferenceValues) {
  // FNV-1a 64 test vectors (Fowler, Noll, Vo): "" and "a".
  EXPECT_EQ(fnv1a64({}), 0xcbf29ce484222325ull);
  const uint8_t a[] = {'a'};
  EXPECT_EQ(fnv1a64(a), 0xaf63dc4c8601ec8cull);
}

}  // namespace
}  // namespace crowdsynth
