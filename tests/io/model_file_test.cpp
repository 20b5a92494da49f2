// The model file: exact round trip, committed version-1 and version-2 fixtures that must keep
// loading, checksums that catch any damaged byte, and
// every kind of damage (truncation, bad magic/version/sizes, non-finite values) answered by a
// clear InputError.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "base/input_error.h"
#include "io/checksum.h"
#include "io/model_file.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

// A small model with every section populated (values chosen to be exact in float).
SynergyModel small_model() {
  SynergyModel m;
  m.skeleton.names = {"pelvis", "femur", "femur_end"};
  m.skeleton.parents = {-1, 0, 1};
  m.skeleton.offsets = {{0, 0.9f, 0}, {0.1f, -0.05f, 0}, {0, -0.45f, 0}};
  m.skeleton.is_end_site = {0, 0, 1};
  m.dofs = {{DofKind::RootHeight, 0, 0, true, 0.0f},
            {DofKind::RootRotation, 0, 0, true, 0.0f},
            {DofKind::RootRotation, 0, 1, false, 0.25f},
            {DofKind::RootRotation, 0, 2, true, 0.0f},
            {DofKind::JointRotation, 1, 0, true, 0.0f}};
  m.sources = 2;
  m.samples = 8;
  for (int j = 0; j < 2; ++j)
    for (int t = 0; t < 8; ++t) m.source_samples.push_back(std::sin(6.2831853f * (j + 1) * t / 8.0f));
  m.delays = {0.0f, 1.5f, -0.5f, 2.0f, 0.25f, 0.0f, 3.0f, -1.0f};
  for (int s = 0; s < 2; ++s) {
    SynergyStyle st;
    st.name = s == 0 ? "straight" : "angry";
    st.cycle_duration = 1.0f + 0.125f * s;
    st.speed = 1.25f;
    st.curvature = -2.5f * s;
    st.means = {0.9f, 0.0f, 0.125f, -0.5f};
    for (int i = 0; i < 8; ++i) st.weights.push_back(0.125f * (i + 1) * (s + 1));
    m.styles.push_back(st);
  }
  m.oscillator.lambda = 1.5;
  m.oscillator.k = 1.0;
  m.oscillator.w0 = 6.0;
  m.oscillator.alpha = 0.5;
  m.oscillator.beta = 0.25;
  m.oscillator.dt = 1.0 / 256.0;
  m.lut.resolution = 4;
  m.lut.extent = 1.5f;
  m.lut.amplitude = 2.0f;
  m.lut.period_factor = 1.0078125f;
  for (int i = 0; i < 4 * 2 * 16; ++i) m.lut.data.push_back(0.0625f * float(i % 17) - 0.5f);
  m.provenance_json = R"({"learner_version":"test"})";
  return m;
}

void expect_equal(const SynergyModel& a, const SynergyModel& b) {
  EXPECT_EQ(a.skeleton.names, b.skeleton.names);
  EXPECT_EQ(a.skeleton.parents, b.skeleton.parents);
  EXPECT_EQ(a.skeleton.offsets, b.skeleton.offsets);
  EXPECT_EQ(a.skeleton.is_end_site, b.skeleton.is_end_site);
  ASSERT_EQ(a.dofs.size(), b.dofs.size());
  for (size_t i = 0; i < a.dofs.size(); ++i) {
    EXPECT_EQ(a.dofs[i].kind, b.dofs[i].kind);
    EXPECT_EQ(a.dofs[i].joint, b.dofs[i].joint);
    EXPECT_EQ(a.dofs[i].axis, b.dofs[i].axis);
    EXPECT_EQ(a.dofs[i].learned, b.dofs[i].learned);
    EXPECT_EQ(a.dofs[i].fill, b.dofs[i].fill);
  }
  EXPECT_EQ(a.sources, b.sources);
  EXPECT_EQ(a.samples, b.samples);
  EXPECT_EQ(a.source_samples, b.source_samples);
  EXPECT_EQ(a.delays, b.delays);
  ASSERT_EQ(a.styles.size(), b.styles.size());
  for (size_t s = 0; s < a.styles.size(); ++s) {
    EXPECT_EQ(a.styles[s].name, b.styles[s].name);
    EXPECT_EQ(a.styles[s].cycle_duration, b.styles[s].cycle_duration);
    EXPECT_EQ(a.styles[s].speed, b.styles[s].speed);
    EXPECT_EQ(a.styles[s].curvature, b.styles[s].curvature);
    EXPECT_EQ(a.styles[s].right_contact_begin, b.styles[s].right_contact_begin);
    EXPECT_EQ(a.styles[s].means, b.styles[s].means);
    EXPECT_EQ(a.styles[s].weights, b.styles[s].weights);
  }
  EXPECT_EQ(a.oscillator.lambda, b.oscillator.lambda);
  EXPECT_EQ(a.oscillator.w0, b.oscillator.w0);
  EXPECT_EQ(a.oscillator.beta, b.oscillator.beta);
  EXPECT_EQ(a.oscillator.dt, b.oscillator.dt);
  EXPECT_EQ(a.lut.resolution, b.lut.resolution);
  EXPECT_EQ(a.lut.extent, b.lut.extent);
  EXPECT_EQ(a.lut.amplitude, b.lut.amplitude);
  EXPECT_EQ(a.lut.period_factor, b.lut.period_factor);
  EXPECT_EQ(a.lut.data, b.lut.data);
  EXPECT_EQ(a.provenance_json, b.provenance_json);
}

std::string error_of(std::span<const uint8_t> bytes) {
  try {
    decode_model(bytes, "damaged.csm");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ModelFile, RoundTripIsExact) {
  const SynergyModel m = small_model();
  std::vector<uint8_t> bytes = encode_model(m);
  EXPECT_EQ(bytes.size() % 4, 0u);
  expect_equal(m, decode_model(bytes, "memory"));
  auto dir = test::scratch_dir("model_file");
  save_model(dir / "m.csm", m);
  EXPECT_FALSE(std::filesystem::exists(dir / "m.csm.tmp"));
  expect_equal(m, load_model(dir / "m.csm"));
}

std::vector<uint8_t> file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// tests/data/model_v1.csm was written by this build's encoder from small_model() when version 1
// was defined (no checksums). A reader must keep reading it; if the format changes, bump
// kModelFileVersion and add a new fixture instead of replacing this one.
TEST(ModelFile, ReadsTheCommittedVersion1Fixture) {
  const auto fixture = test::source_dir() / "tests" / "data" / "model_v1.csm";
  ASSERT_TRUE(std::filesystem::exists(fixture)) << fixture;
  const std::vector<uint8_t> bytes = file_bytes(fixture);
  ASSERT_GE(bytes.size(), 16u);
  uint32_t version;
  std::memcpy(&version, bytes.data() + 8, 4);
  EXPECT_EQ(version, 1u);
  expect_equal(small_model(), load_model(fixture));
}

// tests/data/model_v2.csm: small_model() in version 2 (checksums), written by this encoder
// (CROWDSYNTH_WRITE_FIXTURES=1 rewrites it). It must load, and this build must write it to the
// same bytes.
TEST(ModelFile, ReadsTheCommittedVersion2Fixture) {
  const auto fixture = test::source_dir() / "tests" / "data" / "model_v2.csm";
  if (std::getenv("CROWDSYNTH_WRITE_FIXTURES")) save_model(fixture, small_model());
  ASSERT_TRUE(std::filesystem::exists(fixture)) << fixture;
  EXPECT_EQ(kModelFileVersion, 2u);
  expect_equal(small_model(), load_model(fixture));
  EXPECT_EQ(file_bytes(fixture), encode_model(small_model()));
}

// Issue 18, item 11: a single damaged byte anywhere in a version-2 file (a LUT value that stays
// finite and in range included, which version 1 took silently) is refused, naming the header or
// the section it sits in. Every byte, two damages each (one bit, all bits).
TEST(ModelFile, EveryDamagedByteOfVersion2IsRefusedNamingTheSection) {
  const std::vector<uint8_t> good = encode_model(small_model());
  for (size_t i = 0; i < good.size(); ++i) {
    for (uint8_t x : {uint8_t(0x01), uint8_t(0xff)}) {
      std::vector<uint8_t> b = good;
      b[i] ^= x;
      const std::string e = error_of(b);
      ASSERT_FALSE(e.empty()) << "byte " << i << " ^ " << int(x) << " was accepted";
      ASSERT_EQ(e.rfind("damaged.csm: ", 0), 0u) << e;
      const bool named = e.find("section ") != std::string::npos || e.find("header") != std::string::npos ||
                         e.find("magic") != std::string::npos || e.find("version") != std::string::npos;
      ASSERT_TRUE(named) << "byte " << i << ": " << e;
    }
  }
  // A LUT data byte: the section is named with its tag.
  std::vector<uint8_t> b = good;
  b[b.size() - 60] ^= 0x01;  // inside LUTS or PROV: both are named
  EXPECT_NE(error_of(b).find("checksum mismatch"), std::string::npos) << error_of(b);
}

TEST(ModelFile, EveryTruncationIsRejected) {
  const std::vector<uint8_t> bytes = encode_model(small_model());
  for (size_t n = 0; n < bytes.size(); ++n) {
    std::string e = error_of(std::span(bytes.data(), n));
    ASSERT_FALSE(e.empty()) << "prefix of " << n << " bytes was accepted";
    ASSERT_EQ(e.rfind("damaged.csm: ", 0), 0u) << e;
  }
}

// Version 1's framing checks (offsets of the version-1 layout; version 2 adds checksums in front).
TEST(ModelFile, DamageGivesClearErrors) {
  const std::vector<uint8_t> good = file_bytes(test::source_dir() / "tests" / "data" / "model_v1.csm");
  auto mutate = [&](size_t offset, std::vector<uint8_t> patch) {
    std::vector<uint8_t> b = good;
    std::copy(patch.begin(), patch.end(), b.begin() + offset);
    return b;
  };
  auto u32 = [](uint32_t v) {
    std::vector<uint8_t> b(4);
    std::memcpy(b.data(), &v, 4);
    return b;
  };
  EXPECT_NE(error_of(mutate(0, {'X'})).find("bad magic"), std::string::npos);
  EXPECT_NE(error_of(mutate(8, u32(3))).find("version 3 is not supported"), std::string::npos);
  EXPECT_NE(error_of(mutate(12, u32(1000))).find("section count"), std::string::npos);
  // First section (SKEL) header at byte 16: payload size beyond the file.
  std::vector<uint8_t> huge = good;
  const uint64_t big = 1ull << 40;
  std::memcpy(huge.data() + 24, &big, 8);
  EXPECT_NE(error_of(huge).find("runs past the end"), std::string::npos);
  // SKEL payload starts at 32 with the joint count.
  EXPECT_NE(error_of(mutate(32, u32(100000))).find("joint count"), std::string::npos);
  // Unsupported flags.
  EXPECT_NE(error_of(mutate(20, u32(1))).find("flags"), std::string::npos);
  // Trailing garbage.
  std::vector<uint8_t> longer = good;
  longer.insert(longer.end(), {1, 2, 3, 4});
  EXPECT_NE(error_of(longer).find("after the last section"), std::string::npos);
}

TEST(ModelFile, NonFiniteAndInconsistentValuesAreRejected) {
  {
    SynergyModel m = small_model();
    m.styles[1].weights[3] = std::nanf("");
    EXPECT_THROW(encode_model(m), InputError);
  }
  {
    SynergyModel m = small_model();
    m.delays.pop_back();
    try {
      encode_model(m);
      FAIL();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("delays"), std::string::npos) << e.what();
    }
  }
  {
    SynergyModel m = small_model();
    m.styles[1].name = "straight";
    try {
      encode_model(m);
      FAIL();
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("duplicate"), std::string::npos) << e.what();
    }
  }
  {
    SynergyModel m = small_model();
    m.dofs[4].joint = 7;
    EXPECT_THROW(encode_model(m), InputError);
  }
  // A NaN smuggled into the bytes is caught by the loader, naming the file: find style 1's
  // weights (0.25, 0.5, 0.75, ...: consecutive floats, at any byte offset) and poison one (in the
  // version-1 fixture: version 2's checksum would refuse the damage before the value is seen).
  std::vector<uint8_t> b = file_bytes(test::source_dir() / "tests" / "data" / "model_v1.csm");
  const float pattern[3] = {0.25f, 0.5f, 0.75f};
  size_t at = b.size();
  for (size_t i = 0; i + sizeof(pattern) <= b.size(); ++i)
    if (std::memcmp(b.data() + i, pattern, sizeof(pattern)) == 0) at = i;
  ASSERT_LT(at, b.size());
  const float nan = std::nanf("");
  std::memcpy(b.data() + at + 4, &nan, 4);
  EXPECT_NE(error_of(b).find("not finite"), std::string::npos) << "error: '" << error_of(b) << "'";
}

// Regression (fuzz_model_file): a LUTS section declaring resolution 0 reads zero LUT values, and
// the reader called memcpy(nullptr, ..., 0) on the empty vector (undefined behaviour, reported by
// UBSan in build-asan/). It must decode to a model without a LUT.
TEST(ModelFile, LutSectionOfResolutionZeroDecodesWithoutALut) {
  SynergyModel m = small_model();
  m.lut = {};
  std::vector<uint8_t> bytes = encode_model(m);  // no LUTS section: resolution 0 is not written
  auto put32 = [&](uint32_t v) {
    for (int b = 0; b < 4; ++b) bytes.push_back(static_cast<uint8_t>(v >> (8 * b)));
  };
  auto put_float = [&](float f) {
    uint32_t v;
    std::memcpy(&v, &f, 4);
    put32(v);
  };
  const size_t at = bytes.size();
  put32(uint32_t('L') | uint32_t('U') << 8 | uint32_t('T') << 16 | uint32_t('S') << 24);
  put32(0);  // the checksum, below
  put32(16);  // payload size, 64-bit little endian
  put32(0);
  put32(0);  // resolution 0
  put_float(1.5f);  // extent, amplitude, period factor: SynergyLut's defaults
  put_float(2.0f);
  put_float(1.0f);
  const std::span<const uint8_t> section = std::span(bytes).subspan(at);
  const uint32_t crc = crc32_of(section.subspan(8), crc32_of(section.first(4)));
  std::memcpy(bytes.data() + at + 4, &crc, 4);
  uint32_t count;
  std::memcpy(&count, bytes.data() + 12, 4);
  ++count;
  std::memcpy(bytes.data() + 12, &count, 4);
  const uint32_t header_crc = crc32_of(std::span(bytes).first(16));
  std::memcpy(bytes.data() + 16, &header_crc, 4);
  const SynergyModel decoded = decode_model(bytes, "lut0.csm");
  EXPECT_EQ(decoded.lut.resolution, 0u);
  EXPECT_TRUE(decoded.lut.data.empty());
  expect_equal(m, decoded);
}

TEST(ModelFile, MissingFileIsAnInputError) {
  EXPECT_THROW(load_model(test::source_dir() / "no_such_model.csm"), InputError);
}

// The committed default model loads and is what the runtime expects of a learned model.
// It is stored in this build's version, exactly as the writer writes it (it was re-framed from
// version 1 to 2, its contents unchanged: this holds the bytes to that).
TEST(ModelFile, DefaultAssetLoads) {
  const auto path = test::source_dir() / "assets" / "default_model.csm";
  const SynergyModel m = load_model(path);
  EXPECT_EQ(encode_model(m), file_bytes(path));
  EXPECT_GE(m.styles.size(), 3u);
  EXPECT_GE(m.find_style("straight"), 0);
  EXPECT_EQ(m.skeleton.find("pelvis"), 0);
  EXPECT_GT(m.learned_count(), 30u);
}

}  // namespace
}  // namespace crowdsynth
