// The learner configuration reader: a valid config resolves its clips and maps; bad configs are
// one InputError naming the config file and the field (found by tests/fuzz/fuzz_learn_config).
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/input_error.h"
#include "pipeline/learn_config.h"
#include "support/test_data.h"

namespace crowdsynth::learn {
namespace {

// A scratch folder with mocap/walk.bvh and walk2.bvh (not read here) and joint_maps/map.json (a real joint map:
// the reader loads maps while it reads the config).
std::filesystem::path config_folder() {
  const std::filesystem::path dir = test::scratch_dir("learn_config");
  std::filesystem::create_directories(dir / "mocap");
  std::filesystem::create_directories(dir / "joint_maps");
  std::ofstream(dir / "mocap" / "walk.bvh") << "HIERARCHY\n";
  std::ofstream(dir / "mocap" / "walk2.bvh") << "HIERARCHY\n";
  std::filesystem::copy_file(test::source_dir() / "learning" / "configs" / "joint_maps" / "cmu16_retargeted.json",
                             dir / "joint_maps" / "map.json", std::filesystem::copy_options::overwrite_existing);
  return dir;
}

std::string error_of(const std::string& text) {
  const std::filesystem::path dir = config_folder();
  try {
    (void)parse_learn_config(text, dir / "config.json", dir / "mocap");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(LearnConfig, ResolvesClipsAndMaps) {
  const std::filesystem::path dir = config_folder();
  const LearnConfig c = parse_learn_config(
      R"({"sources": 4, "styles": [{"name": "straight", "clips": [
           {"file": "walk.bvh", "map": "map"}, {"file": "walk2.bvh", "map": "map", "held_out": true}]}]})",
      dir / "config.json", dir / "mocap");
  EXPECT_EQ(c.sources, 4);
  EXPECT_EQ(c.samples_per_cycle, 64);
  ASSERT_EQ(c.styles.size(), 1u);
  ASSERT_EQ(c.styles[0].clips.size(), 2u);
  EXPECT_EQ(c.styles[0].clips[0].file, dir / "mocap" / "walk.bvh");
  EXPECT_EQ(c.styles[0].clips[0].map_file, dir / "joint_maps" / "map.json");
  EXPECT_TRUE(c.styles[0].clips[1].held_out);
}

// Regression (fuzz_learn_config): a number literal beyond double made nlohmann::json throw
// out_of_range.406, which is not a parse_error and escaped the reader as a non-InputError.
TEST(LearnConfig, NumberOverflowIsAnInputError) {
  const std::string e = error_of(R"({"sources": 1e999, "styles": []})");
  EXPECT_NE(e.find("config.json: invalid JSON"), std::string::npos) << e;
  EXPECT_NE(e.find("number overflow"), std::string::npos) << e;
}

TEST(LearnConfig, BadConfigsNameTheFileAndField) {
  EXPECT_NE(error_of("{").find("config.json:1:2: invalid JSON"), std::string::npos) << error_of("{");
  EXPECT_NE(error_of("[]").find("(top level): must be an object"), std::string::npos);
  EXPECT_NE(error_of(R"({"styles": [], "bogus": 1})").find("bogus: unknown field"), std::string::npos);
  EXPECT_NE(error_of(R"({"styles": []})").find("styles: must be a non-empty array"), std::string::npos);
  EXPECT_NE(error_of(R"({"sources": 99, "styles": []})").find("sources: 99 is outside 1..16"), std::string::npos);
  EXPECT_NE(error_of(R"({"styles": [{"name": "a", "clips": [{"file": "none.bvh", "map": "map"}]}]})")
                .find("styles[0].clips[0].file:"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"styles": [{"name": "a", "clips": [{"file": "walk.bvh", "map": "map", "held_out": true}]}]})")
                .find("every clip of style 'a' is held out"),
            std::string::npos);
}

constexpr const char* kStyles = R"("styles": [{"name": "a", "clips": [{"file": "walk.bvh", "map": "map"}]}])";

std::string with_search(const std::string& search) {
  return std::string("{") + kStyles + R"(, "search": )" + search + "}";
}

TEST(LearnConfig, SearchSettingsDefaultToTheFittersAndAreRead) {
  const std::filesystem::path dir = config_folder();
  const AnechoicOptions defaults;
  const LearnConfig d = parse_learn_config(std::string("{") + kStyles + "}", dir / "config.json", dir / "mocap");
  EXPECT_EQ(d.search.options.coarse_harmonics, defaults.coarse_harmonics);
  EXPECT_EQ(d.search.options.delay_multistarts, defaults.delay_multistarts);
  EXPECT_EQ(d.search.options.subspace_starts, defaults.subspace_starts);
  EXPECT_FALSE(d.search.seed_given);
  const LearnConfig c = parse_learn_config(
      with_search(R"({"coarse_harmonics": 8, "grow": false, "restarts": 2, "max_runs": 6, "confirmations": 3,
                      "delay_multistarts": 4, "multistart_rounds": 1, "seed": 18446744073709551615,
                      "whiten": 0.5, "band_floor": 0.001, "max_coarse_harmonics": 12,
                      "subspace_starts": 0})"),
      dir / "config.json", dir / "mocap");
  const AnechoicOptions& o = c.search.options;
  EXPECT_EQ(o.coarse_harmonics, 8);
  EXPECT_FALSE(o.grow_start);
  EXPECT_EQ(o.restarts, 2);
  EXPECT_EQ(o.max_runs, 6);
  EXPECT_EQ(o.confirmations, 3);
  EXPECT_EQ(o.delay_multistarts, 4);
  EXPECT_EQ(o.multistart_rounds, 1);
  EXPECT_EQ(o.seed, 18446744073709551615ull);
  EXPECT_EQ(o.whiten, 0.5);
  EXPECT_EQ(o.band_floor, 0.001);
  EXPECT_EQ(o.max_coarse_harmonics, 12);
  EXPECT_EQ(o.subspace_starts, 0);
  EXPECT_TRUE(c.search.seed_given);
}

TEST(LearnConfig, BadSearchSettingsNameTheirField) {
  const auto expect = [](const std::string& search, const std::string& what) {
    const std::string e = error_of(with_search(search));
    EXPECT_NE(e.find("config.json: " + what), std::string::npos) << search << " -> " << e;
  };
  expect("3", "search: must be an object");
  expect(R"({"coarse": 6})", "search.coarse: unknown field");
  expect(R"({"coarse_harmonics": 0})", "search.coarse_harmonics: 0 is outside 1..64");
  expect(R"({"coarse_harmonics": 6.5})", "search.coarse_harmonics: must be an integer");
  expect(R"({"delay_multistarts": 16000})", "search.delay_multistarts: 16000 is outside 0..256");
  expect(R"({"max_runs": 18446744073709551615})", "search.max_runs: 18446744073709551615 is outside 1..64");
  expect(R"({"grow": 1})", "search.grow: must be true or false");
  expect(R"({"whiten": 3})", "search.whiten: must be a number in [0.0, 2.0], got 3");
  expect(R"({"whiten": "yes"})", "search.whiten: must be a number in [0.0, 2.0]");
  expect(R"({"band_floor": -0.1})", "search.band_floor: must be a number in [0.0, 1.0], got -0.1");
  expect(R"({"max_coarse_harmonics": 0})", "search.max_coarse_harmonics: 0 is outside 1..64");
  expect(R"({"subspace_starts": 257})", "search.subspace_starts: 257 is outside 0..256");
  expect(R"({"subspace_starts": -1})", "search.subspace_starts: -1 is outside 0..256");
  expect(R"({"seed": -1})", "search.seed: must be a non-negative integer");
  expect(R"({"seed": 1.5})", "search.seed: must be a non-negative integer");
}

TEST(LearnConfig, StyleBalanceIsReadAndRangeChecked) {
  const std::filesystem::path dir = config_folder();
  const auto balance = [&](const std::string& field) {
    return parse_learn_config(std::string("{") + field + kStyles + "}", dir / "config.json",
                              dir / "mocap")
        .style_balance;
  };
  EXPECT_EQ(balance(""), 0.0);
  EXPECT_EQ(balance(R"("style_balance": 0.5, )"), 0.5);
  EXPECT_EQ(balance(R"("style_balance": 1, )"), 1.0);
  const auto expect = [](const std::string& value, const std::string& what) {
    const std::string e =
        error_of(std::string(R"({"style_balance": )") + value + ", " + kStyles + "}");
    EXPECT_NE(e.find("config.json: style_balance: " + what), std::string::npos)
        << value << " -> " << e;
  };
  expect("1.5", "must be a number in [0.0, 1.0], got 1.5");
  expect("-0.25", "must be a number in [0.0, 1.0], got -0.25");
  expect("true", "must be a number in [0.0, 1.0], got true");
  expect(R"("half")", "must be a number in [0.0, 1.0]");
}

TEST(LearnConfig, StyleBalanceWeightsEachCycleByTheLargestStylesCount) {
  EXPECT_TRUE(style_balance_weights({67, 6, 2}, 0.0).empty());
  const std::vector<double> one = style_balance_weights({67, 6, 2}, 1.0);
  ASSERT_EQ(one.size(), 3u);
  EXPECT_DOUBLE_EQ(one[0], 1.0);
  EXPECT_DOUBLE_EQ(one[1] * 6, 67.0);  // every style weighs 67 cycles
  EXPECT_DOUBLE_EQ(one[2] * 2, 67.0);
  const std::vector<double> half = style_balance_weights({67, 6, 2}, 0.5);
  EXPECT_DOUBLE_EQ(half[0], 1.0);
  EXPECT_NEAR(half[2], std::sqrt(33.5), 1e-12);
  EXPECT_THROW(style_balance_weights({67, 0}, 0.5), std::invalid_argument);
  EXPECT_THROW(style_balance_weights({67, 6}, 1.5), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth::learn
