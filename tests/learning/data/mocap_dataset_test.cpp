// Data-set builder: synthetic styles, DOF dropping and refilling, bad inputs, and the real
// CMU-16 + 100STYLE set.
#include "data/mocap_dataset.h"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>

#include "base/input_error.h"
#include "data/retarget_to_canonical.h"
#include "io/bvh.h"
#include "learning/data/synthetic_walk.h"
#include "support/test_data.h"

namespace crowdsynth::learn {
namespace {

std::filesystem::path write_synthetic(const std::filesystem::path& dir, const std::string& name,
                                      double amplitude) {
  testing::SyntheticWalk w;
  w.hip_amplitude_rad = amplitude;
  const std::filesystem::path p = dir / name;
  std::ofstream(p) << testing::synthetic_walk_bvh(w);
  return p;
}

TEST(MocapDataset, SyntheticStylesBecomeGroups) {
  const std::filesystem::path dir = test::scratch_dir("mocap_dataset_synthetic");
  const std::vector<MocapClipEntry> entries = {
      {write_synthetic(dir, "a1.bvh", 0.5), identity_joint_map(), "small"},
      {write_synthetic(dir, "b1.bvh", 0.7), identity_joint_map(), "large"},
      {write_synthetic(dir, "a2.bvh", 0.5), identity_joint_map(), "small"},
  };
  MocapDatasetOptions o;
  o.cycles.samples = 32;
  o.cycles.min_speed_mps = -std::numeric_limits<double>::infinity();  // the walk is in place
  const MocapDataset d = build_mocap_dataset(entries, o);
  ASSERT_EQ(d.trials.size(), 15u);  // 5 cycles per 6 s clip
  ASSERT_EQ(d.origins.size(), d.trials.size());
  ASSERT_EQ(d.report.styles.size(), 2u);
  EXPECT_EQ(d.report.styles[0].name, "small");
  EXPECT_EQ(d.report.styles[0].cycles, 10);
  EXPECT_EQ(d.report.styles[1].cycles, 5);
  EXPECT_NEAR(d.report.styles[0].mean_duration_s, 1.0, 1e-6);
  EXPECT_EQ(d.report.styles[0].clips.size(), 2u);
  for (size_t i = 0; i < d.trials.size(); ++i) {
    EXPECT_EQ(d.trials[i].group, d.origins[i].clip == 1 ? 1 : 0);
    EXPECT_EQ(d.trials[i].x.cols(), 32);
  }
  EXPECT_TRUE(d.report.rejected.empty());
  // The synthetic walk leaves toes, clavicles and hands at identity: those DOFs are dropped.
  std::set<std::string> dropped;
  for (const DroppedDof& x : d.report.dropped) dropped.insert(x.name);
  for (const char* n : {"ltoes.rx", "rclavicle.rz", "lhand.ry", "lfemur.ry"})
    EXPECT_TRUE(dropped.count(n)) << n;
  EXPECT_FALSE(dropped.count("lfemur.rx"));
  EXPECT_FALSE(dropped.count("root_height"));
  EXPECT_EQ(d.report.kept_dofs.size() + d.report.dropped.size(), size_t{kJointAngleDofCount});
  EXPECT_EQ(static_cast<size_t>(d.trials[0].x.rows()), d.report.kept_dofs.size());
  // Refill: the kept rows map back to the full DOF vector, the dropped ones get their mean.
  const CanonicalMotion m = retarget_clip(load_bvh(entries[0].path), identity_joint_map());
  const JointAngleTrack t = joint_angles(m);
  const ClipCycles c = segment_gait_cycles(m, t, o.cycles);
  const Eigen::MatrixXd full = expand_dofs(d.trials[0].x, d.report);
  for (int r : d.report.kept_dofs)
    EXPECT_LT((full.row(r) - c.cycles[0].x.row(r)).cwiseAbs().maxCoeff(), 1e-12);
  const double limit = 5.0 * o.min_rotation_rms_deg * std::numbers::pi / 180.0;
  for (const DroppedDof& x : d.report.dropped)
    EXPECT_LT((full.row(x.dof) - c.cycles[0].x.row(x.dof)).cwiseAbs().maxCoeff(), limit) << x.name;
  EXPECT_THROW(expand_dofs(Eigen::MatrixXd::Zero(3, 4), d.report), std::invalid_argument);
}

TEST(MocapDataset, BadInputs) {
  EXPECT_THROW(build_mocap_dataset({}), std::invalid_argument);
  const std::filesystem::path dir = test::scratch_dir("mocap_dataset_bad");
  EXPECT_THROW(build_mocap_dataset({{dir / "missing.bvh", identity_joint_map(), "x"}}), InputError);
  JointMap wrong = identity_joint_map();
  wrong.source_joint[kHead] = "Head";
  try {
    build_mocap_dataset({{write_synthetic(dir, "c.bvh", 0.5), wrong, "x"}});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'Head'"), std::string::npos) << e.what();
  }
  // A style whose clips hold no full cycle is a clear error, not an empty group.
  testing::SyntheticWalk w;
  w.duration_s = 0.8;
  const std::filesystem::path short_clip = dir / "short.bvh";
  std::ofstream(short_clip) << testing::synthetic_walk_bvh(w);
  try {
    build_mocap_dataset({{short_clip, identity_joint_map(), "x"}});
    FAIL();
  } catch (const StyleWithoutCycles& e) {
    EXPECT_EQ(e.style(), "x");
    EXPECT_EQ(std::string(e.what()), "style 'x' has no accepted gait cycle: " + short_clip.string() +
                                         ": no gait cycle detected (1 left heel strike in 0.80 s; a "
                                         "cycle runs from one left heel strike to the next)");
  }
}

// 100STYLE takes (SOURCES.md section 5): 60-87 s each, so tens of cycles; the clip-level speed
// (path / duration, in the performer's metres) within 20 % of the table; plus CMU-16 as a style.
TEST(MocapDatasetRealData, Style100AndCmu16) {
  CROWDSYNTH_REQUIRE_MOCAP(dir);
  const JointMap s100 =
      load_joint_map(test::source_dir() / "learning/configs/joint_maps/style100.json");
  const std::string sdir = "buttercutter-RSMT_100STYLE/";
  const std::string cdir = "lasagnaphil-gengine_cmu16-retargeted-30fps/";
  std::vector<MocapClipEntry> entries = {
      {dir / (sdir + "angry_reference.bvh"), s100, "angry"},
      {dir / (sdir + "elated_reference.bvh"), s100, "elated"},
      {dir / (sdir + "rushed_reference.bvh"), s100, "rushed"},
  };
  for (const char* f : {"16_15_walk.bvh", "16_16_walk.bvh", "16_47_walk.bvh", "16_58_walk.bvh"})
    entries.push_back({dir / (cdir + f), identity_joint_map(), "cmu16"});
  const MocapDataset d = build_mocap_dataset(entries);
  ASSERT_EQ(d.report.styles.size(), 4u);
  const double table_speed[3] = {1.15, 1.12, 1.39};
  for (int s = 0; s < 3; ++s) {
    const ClipReport& c = d.report.clips[s];
    SCOPED_TRACE(c.path);
    EXPECT_GE(c.cycles_accepted, 30);
    EXPECT_LE(c.cycles_accepted, 100);
    const CanonicalMotion m = retarget_clip(load_bvh(c.path), s100);
    double path = 0.0;
    for (int f = 1; f < m.frame_count; ++f) {
      glm::dvec3 step = m.root_position[f] - m.root_position[f - 1];
      step.y = 0.0;
      path += glm::length(step);
    }
    EXPECT_NEAR(path / m.scale / c.duration_s, table_speed[s], 0.2 * table_speed[s]);
  }
  EXPECT_EQ(d.report.styles[3].cycles, 7);  // measured: 2 + 2 + 2 + 1 (16_58 is 2.8 s long)
  EXPECT_NEAR(d.report.styles[3].mean_source_speed_mps, 1.25, 0.25);
  // Angry and rushed walk with shorter cycles than elated (measured 0.87, 0.79, 1.18 s).
  EXPECT_LT(d.report.styles[0].mean_duration_s, d.report.styles[1].mean_duration_s);
  EXPECT_LT(d.report.styles[2].mean_duration_s, d.report.styles[1].mean_duration_s);
  EXPECT_NO_THROW(validate_trials(d.trials));
  for (const RejectedCycle& r : d.report.rejected) EXPECT_FALSE(r.reason.empty());
}

// CMU-16 alone: its retargeted toes and clavicles carry constant channels, and its knees only
// flex (CMU's knee is a 1-DOF hinge): those DOFs are dropped.
TEST(MocapDatasetRealData, Cmu16DropsConstantChannels) {
  CROWDSYNTH_REQUIRE_MOCAP(dir);
  std::vector<MocapClipEntry> entries;
  for (const std::filesystem::path& p : test::mocap_bvh_files())
    if (p.parent_path().filename() == "lasagnaphil-gengine_cmu16-retargeted-30fps")
      entries.push_back({p, identity_joint_map(), "cmu16"});
  ASSERT_EQ(entries.size(), 26u);
  const MocapDataset d = build_mocap_dataset(entries);
  std::set<std::string> dropped;
  for (const DroppedDof& x : d.report.dropped) dropped.insert(x.name);
  for (const char* n :
       {"ltoes.rx", "rtoes.rz", "lclavicle.ry", "rclavicle.rx", "ltibia.ry", "rtibia.rz"})
    EXPECT_TRUE(dropped.count(n)) << n;
  EXPECT_FALSE(dropped.count("ltibia.rx"));
  EXPECT_GE(d.trials.size(), 40u);
}

}  // namespace
}  // namespace crowdsynth::learn
