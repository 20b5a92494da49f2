// Bad learner input: every config of tests/bad_inputs/learn/ (bad fields, missing or malformed
// clips and joint maps, clips without a usable gait cycle) must be rejected by the config loader
// or the training data set with one InputError of one line naming the file and the field
// (tests/bad_inputs/learn/EXPECTED.txt); clips without cycles next to good ones are reported, not
// fatal; and on real data the cgspeed 131 stylized clips lose their in-place cycles with the
// reason.
#include <algorithm>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/input_error.h"
#include "data/mocap_dataset.h"
#include "pipeline/learn_config.h"
#include "support/test_data.h"

namespace crowdsynth::learn {
namespace {

std::filesystem::path corpus_dir() {
  return test::source_dir() / "tests" / "bad_inputs" / "learn";
}

// What `crowdsynth learn` does before fitting: load the config, build the training data set.
void load_and_build(const std::filesystem::path& config) {
  const LearnConfig c = load_learn_config(config, corpus_dir());
  build_training_dataset(c, MocapDatasetOptions{});
}

// EXPECTED.txt: config, file the message must start with, text it must contain, defect.
TEST(LearnBadInput, EveryCorpusConfigIsRejectedWithFileFieldAndReason) {
  for (const test::CorpusCase& c : test::corpus_cases(corpus_dir(), ".json", 4, 35)) {
    SCOPED_TRACE(c.name);
    const std::string& substring = c.fields[2];
    try {
      load_and_build(c.path);
      ADD_FAILURE() << "accepted; defect: " << c.fields[3];
    } catch (const InputError& e) {
      const std::string message = e.what();
      const std::string prefix = (corpus_dir() / c.fields[1]).string() + ":";
      EXPECT_EQ(message.rfind(prefix, 0), 0u)
          << "message: " << message << "\nwanted prefix: " << prefix;
      EXPECT_NE(message.find(substring), std::string::npos)
          << "message: " << message << "\nwanted: " << substring;
      EXPECT_EQ(message.find('\n'), std::string::npos) << "not one line: " << message;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not an InputError: " << e.what();
    }
  }
}

// A style may hold clips without an accepted cycle as long as one clip has some: the data set is
// built and the report says why the others gave nothing.
TEST(LearnBadInput, ClipsWithoutCyclesBesideGoodOnesAreReported) {
  const JointMap map =
      load_joint_map(test::source_dir() / "learning/configs/joint_maps/cmu16_retargeted.json");
  const std::vector<MocapClipEntry> entries = {{corpus_dir() / "walk_in_place.bvh", map, "walk"},
                                               {corpus_dir() / "standing.bvh", map, "walk"},
                                               {corpus_dir() / "too_short.bvh", map, "walk"}};
  MocapDatasetOptions o;
  o.cycles.min_speed_mps = -std::numeric_limits<double>::infinity();  // accept the walk in place
  const MocapDataset d = build_mocap_dataset(entries, o);
  ASSERT_EQ(d.report.clips.size(), 3u);
  EXPECT_EQ(d.report.clips[0].cycles_accepted, 2);
  EXPECT_TRUE(d.report.clips[0].no_cycle_reason.empty());
  EXPECT_EQ(
      d.report.clips[1].no_cycle_reason.rfind("no gait cycle detected (0 left heel strikes", 0), 0u)
      << d.report.clips[1].no_cycle_reason;
  EXPECT_EQ(
      d.report.clips[2].no_cycle_reason.rfind("no gait cycle detected (1 left heel strike ", 0), 0u)
      << d.report.clips[2].no_cycle_reason;
  EXPECT_EQ(d.trials.size(), 2u);
  // With the default minimum speed the same style has no cycle left.
  EXPECT_THROW(build_mocap_dataset(entries), StyleWithoutCycles);
}

// Map paths in a config are relative to the config's folder, not to the working directory.
TEST(LearnBadInput, JointMapPathsAreRelativeToTheConfig) {
  const std::filesystem::path dir = test::scratch_dir("learn_config_relative");
  std::filesystem::create_directories(dir / "maps");
  std::filesystem::copy_file(
      test::source_dir() / "learning/configs/joint_maps/cmu16_retargeted.json",
      dir / "maps" / "canonical.json");
  std::ofstream(dir / "walk.json") << R"({ "sources": 2, "samples_per_cycle": 32, "styles": [
      { "name": "walk", "comment": "in place", "clips": [
        { "file": "walk_in_place.bvh", "map": "maps/canonical.json", "comment": "synthetic" },
        { "file": "standing.bvh", "map": "maps/canonical.json", "held_out": true } ] } ] })";
  const LearnConfig c = load_learn_config(dir / "walk.json", corpus_dir());
  EXPECT_EQ(c.sources, 2);
  EXPECT_EQ(c.samples_per_cycle, 32);
  ASSERT_EQ(c.styles.size(), 1u);
  ASSERT_EQ(c.styles[0].clips.size(), 2u);
  EXPECT_EQ(c.styles[0].clips[0].map_file, dir / "maps" / "canonical.json");
  EXPECT_EQ(c.styles[0].clips[0].map.name, "cmu16_retargeted");
  EXPECT_EQ(c.entries(false).size(), 1u);
  EXPECT_EQ(c.entries(true).size(), 1u);
  EXPECT_EQ(c.entries(true)[0].path, corpus_dir() / "standing.bvh");
}

// cgspeed CMU 131 "Michael Jackson styled" start-walk-stop clips: 131_02 walks 2 m in 10 s and has
// no acceptable cycle; 131_01 keeps its one forward cycle and loses the one stepping in place.
TEST(LearnBadInputRealData, Cgspeed131InPlaceCyclesAreRejectedWithTheReason) {
  CROWDSYNTH_REQUIRE_MOCAP(dir);
  const JointMap map =
      load_joint_map(test::source_dir() / "learning/configs/joint_maps/cgspeed.json");
  const std::vector<MocapClipEntry> entries = {{dir / "yuki-koyama-bvh11/131_01.bvh", map, "mj"},
                                               {dir / "yuki-koyama-bvh11/131_02.bvh", map, "mj"}};
  const MocapDataset d = build_mocap_dataset(entries);
  ASSERT_EQ(d.report.clips.size(), 2u);
  const ClipReport& a = d.report.clips[0];
  const ClipReport& b = d.report.clips[1];
  EXPECT_EQ(a.cycles_accepted, 1);  // measured: frames 555-704, 1.29 m/s
  int in_place = 0;
  for (const GaitCycle& c : a.cycles) {
    if (c.accepted) {
      EXPECT_GT(c.speed_mps, 1.0);
    }
    if (c.rejection.find("mean forward speed") != std::string::npos) {
      ++in_place;
      EXPECT_LT(c.speed_mps, 0.2);
    }
  }
  EXPECT_EQ(in_place, 1);  // measured: frames 787-932, -0.02 m/s
  EXPECT_EQ(b.cycles_accepted, 0);
  // Measured: "all 1 cycles rejected: #0 mean forward speed 0.18 m/s ..." since the retargeting
  // flattens stance feet (its toes now meet the contact rule differently; before: 2 cycles, the
  // first one too long).
  EXPECT_EQ(b.no_cycle_reason.rfind("all 1 cycles rejected: #0 mean forward speed", 0), 0u)
      << b.no_cycle_reason;
  ASSERT_EQ(d.report.styles.size(), 1u);
  EXPECT_EQ(d.report.styles[0].cycles, 1);
}

}  // namespace
}  // namespace crowdsynth::learn
