// Gait cycles: synthetic walk (known period and analytic cycle) and the CMU-16 retargeted clips.
#include "data/gait_cycles.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include "io/bvh.h"
#include "support/test_data.h"
#include "learning/data/synthetic_walk.h"

namespace crowdsynth::learn {
namespace {

struct Prepared {
  CanonicalMotion motion;
  JointAngleTrack track;
  ClipCycles cycles;
};

Prepared prepare(const BvhClip& clip, const JointMap& map, const GaitCycleOptions& o = {}) {
  Prepared p;
  p.motion = retarget_clip(clip, map);
  p.track = joint_angles(p.motion);
  p.cycles = segment_gait_cycles(p.motion, p.track, o);
  return p;
}

// The synthetic walk stays in place, so these tests switch the minimum-speed rejection off.
GaitCycleOptions in_place_options() {
  GaitCycleOptions o;
  o.min_speed_mps = -std::numeric_limits<double>::infinity();
  return o;
}

TEST(GaitCycles, SyntheticWalkSegmentsAtTheKnownPeriod) {
  testing::SyntheticWalk w;  // P = 1 s, 60 fps, 6 s
  const BvhClip clip =
      parse_bvh(testing::synthetic_walk_bvh(w), "synthetic.bvh", LengthUnit::Centimetres);
  const Prepared p = prepare(clip, identity_joint_map(), in_place_options());
  const std::vector<int>& s = p.cycles.contacts.left.strikes;
  ASSERT_EQ(s.size(), 6u);  // one left landing per period, at t = 0.4 + k s
  for (size_t i = 0; i + 1 < s.size(); ++i) EXPECT_EQ(s[i + 1] - s[i], 60);
  // The detected strike lies just before the analytic landing (the ankle is already < 4 cm
  // above the floor and slower than 0.7 m/s) and never after it.
  EXPECT_GE(s[0], 16);
  EXPECT_LE(s[0], 24);
  ASSERT_EQ(p.cycles.cycles.size(), 5u);
  EXPECT_EQ(p.cycles.accepted(), 5);
  const int T = 64;
  for (const GaitCycle& c : p.cycles.cycles) {
    EXPECT_NEAR(c.duration_s, 1.0, 1e-6);  // (Frame Time is written with 9 decimals)
    EXPECT_NEAR(c.curvature_deg, 0.0, 0.5);
    EXPECT_NEAR(c.speed_mps, 0.0, 1e-3);
    // The foot is on the floor for 60 % of the cycle; the slow sin^2 lift-off and landing keep it
    // under the 4 cm / 0.7 m/s contact thresholds for about another 45 % of the swing.
    EXPECT_GT(c.left_stance, 0.6);
    EXPECT_LT(c.left_stance, 0.85);
    EXPECT_NEAR(c.left_stance, c.right_stance, 0.02);
    EXPECT_NEAR(c.right_on_phase, 0.5, 0.02);
    EXPECT_NEAR(c.left_off_phase, c.left_stance, 0.02);
    EXPECT_LT(c.closure_rms, 1e-5);
    ASSERT_EQ(c.x.rows(), kJointAngleDofCount);
    ASSERT_EQ(c.x.cols(), T);
    double worst = 0.0;
    for (int k = 0; k < T; ++k) {
      const double t = (c.start_time + (c.end_time - c.start_time) * k / T) / w.fps;
      const double ph = std::fmod(t / w.period_s, 1.0);
      worst = std::max(worst, std::abs(c.x(joint_dof(kLFemur), k) +
                                       w.hip_amplitude_rad * testing::swing_profile(ph)));
      // Root height: analytic up to the floor normalisation offset of retargeting.
      const double offset = p.motion.root_position[0].y - testing::synthetic_root_position(w, 0).y;
      worst = std::max(worst, std::abs(c.x(kRootHeightDof, k) - offset -
                                       testing::synthetic_root_position(w, t).y));
    }
    EXPECT_LT(worst, 2e-3) << "resampled cycle vs analytic";
  }
}

// Cycles that repeat exactly but for rounding differ from the mean cycle by ~1e-13: the outlier
// rule's absolute floor keeps them even when the factor alone (here 0.5, so that every cycle at
// or above the median would go) rejects them.
TEST(GaitCycles, ExactlyRepeatingCyclesAreNoOutliers) {
  testing::SyntheticWalk w;
  const BvhClip clip =
      parse_bvh(testing::synthetic_walk_bvh(w), "synthetic.bvh", LengthUnit::Centimetres);
  GaitCycleOptions o = in_place_options();
  o.rms_outlier_factor = 0.5;
  const Prepared kept = prepare(clip, identity_joint_map(), o);
  ASSERT_EQ(kept.cycles.cycles.size(), 5u);
  EXPECT_EQ(kept.cycles.accepted(), 5);
  EXPECT_LT(kept.cycles.median_distance, 1e-6);
  EXPECT_GT(kept.cycles.median_distance, 0.0);
  o.rms_outlier_floor = 0.0;
  const Prepared strict = prepare(clip, identity_joint_map(), o);
  EXPECT_LT(strict.cycles.accepted(), 5) << "without the floor, rounding decides";
}

// A clean walk of 12 cycles whose period is no whole number of frames (1.07 s at 30 fps): the
// strikes fall between frames, so whole-frame cycles jitter by a frame and one was rejected as an
// outlier (3.1 x the median distance); cut at the interpolated strike times all 12 are kept, and
// every cycle lasts the period.
TEST(GaitCycles, TwelveCyclesBetweenFramesGiveTwelveCycles) {
  testing::SyntheticWalk w;
  w.fps = 30.0;
  w.period_s = 1.07;
  w.duration_s = 0.2 + 13 * w.period_s;
  const BvhClip clip =
      parse_bvh(testing::synthetic_walk_bvh(w), "synthetic.bvh", LengthUnit::Centimetres);
  const Prepared p = prepare(clip, identity_joint_map(), in_place_options());
  ASSERT_EQ(p.cycles.cycles.size(), 12u);
  EXPECT_EQ(p.cycles.accepted(), 12);
  for (const GaitCycle& c : p.cycles.cycles) EXPECT_NEAR(c.duration_s, w.period_s, 0.01);
}

// A walk whose stance foot slides forward at 0.9 m/s (the walk in place, gliding): above the
// absolute 0.7 m/s contact speed, so with the threshold alone no foot ever makes contact and the
// clip has no cycle. Relative to the clip's own stance speed the contacts, and all 5 cycles, are
// found at the period.
TEST(GaitCycles, SlidingStanceFootStillGivesItsCycles) {
  testing::SyntheticWalk w;
  w.fps = 30.0;
  w.glide_speed_mps = 0.9;
  const BvhClip clip =
      parse_bvh(testing::synthetic_walk_bvh(w), "sliding.bvh", LengthUnit::Centimetres);
  const Prepared p = prepare(clip, identity_joint_map());
  EXPECT_GT(p.cycles.contacts.left.ankle_speed_threshold, 1.5);
  ASSERT_EQ(p.cycles.cycles.size(), 5u);
  EXPECT_EQ(p.cycles.accepted(), 5);
  for (const GaitCycle& c : p.cycles.cycles) {
    EXPECT_NEAR(c.duration_s, w.period_s, 0.01);
    EXPECT_NEAR(c.speed_mps, 0.9, 0.02);
  }
  GaitCycleOptions fixed;
  fixed.stance_speed_factor = 0.0;  // the absolute threshold only
  EXPECT_EQ(prepare(clip, identity_joint_map(), fixed).cycles.cycles.size(), 0u);
  fixed.stance_speed_factor = -1.0;
  EXPECT_THROW(prepare(clip, identity_joint_map(), fixed), std::invalid_argument);
}

// With the default options the same cycles are found but every one is rejected: a walk in place
// is not the forward walk the model learns.
TEST(GaitCycles, WalkInPlaceIsRejectedForItsSpeed) {
  testing::SyntheticWalk w;
  const BvhClip clip =
      parse_bvh(testing::synthetic_walk_bvh(w), "synthetic.bvh", LengthUnit::Centimetres);
  const Prepared p = prepare(clip, identity_joint_map());
  ASSERT_EQ(p.cycles.cycles.size(), 5u);
  EXPECT_EQ(p.cycles.accepted(), 0);
  for (const GaitCycle& c : p.cycles.cycles)
    EXPECT_NE(c.rejection.find("mean forward speed 0.00 m/s is below 0.20 m/s"), std::string::npos)
        << c.rejection;
  // The threshold is a plain comparison with the cycle's measured speed.
  GaitCycleOptions o;
  o.min_speed_mps = -0.01;
  EXPECT_EQ(prepare(clip, identity_joint_map(), o).cycles.accepted(), 5);
  o.min_speed_mps = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(prepare(clip, identity_joint_map(), o), std::invalid_argument);
}

TEST(GaitCycles, ResampleCycleIsPeriodicAndValidates) {
  Eigen::MatrixXd track(1, 41);
  for (int f = 0; f < 41; ++f) track(0, f) = 0.01 * f + std::sin(2 * std::numbers::pi * f / 20.0);
  const Eigen::MatrixXd open = resample_cycle(track, 10, 30, 8, false);
  const Eigen::MatrixXd closed = resample_cycle(track, 10, 30, 8, true);
  EXPECT_NEAR(open(0, 0), track(0, 10), 1e-12);
  EXPECT_NEAR(open(0, 4), track(0, 20), 1e-12);
  EXPECT_NEAR(closed(0, 4), track(0, 20) - 0.1, 1e-12);  // half of the drift 0.2 removed
  EXPECT_THROW(resample_cycle(track, 30, 10, 8, true), std::invalid_argument);
  EXPECT_THROW(resample_cycle(track, 0, 41, 8, true), std::invalid_argument);
}

TEST(GaitCycles, ShortClipHasNoCyclesButDoesNotThrow) {
  testing::SyntheticWalk w;
  w.duration_s = 0.8;
  const BvhClip clip =
      parse_bvh(testing::synthetic_walk_bvh(w), "short.bvh", LengthUnit::Centimetres);
  EXPECT_TRUE(prepare(clip, identity_joint_map()).cycles.cycles.empty());
}

// Table of SOURCES.md section 1 (straight and veer clips): duration (s), speed (m/s), turn sign.
struct CmuClip {
  const char* file;
  double duration, speed;
  int turn;  // +1 veer left, -1 veer right, 0 straight
};
const CmuClip kCmu[] = {
    {"16_15_walk.bvh", 3.90, 1.16, 0},
    {"16_16_walk.bvh", 4.23, 1.08, 0},
    {"16_21_walk.bvh", 2.60, 1.78, 0},
    {"16_22_walk.bvh", 2.53, 1.72, 0},
    {"16_47_walk.bvh", 3.47, 1.39, 0},
    {"16_58_walk.bvh", 2.83, 1.37, 0},
    {"16_11_walk, veer left.bvh", 4.43, 1.01, 1},
    {"16_12_walk, veer left.bvh", 3.67, 1.10, 1},
    {"16_23_walk, veer left.bvh", 2.47, 1.74, 1},
    {"16_24_walk, veer left.bvh", 2.47, 1.69, 1},
    {"16_13_walk, veer right.bvh", 3.70, 1.08, -1},
    {"16_14_walk, veer right.bvh", 3.97, 0.96, -1},
    {"16_25_walk, veer right.bvh", 2.37, 1.71, -1},
    {"16_26_walk, veer right.bvh", 2.23, 1.72, -1},
};

// SOURCES.md: each clip holds about 2-4 gait cycles at ~1 s per cycle. A clip of duration D
// holds between floor(D / 1.4) - 1 and floor(D / 0.8) complete left-heel-strike-to-left-heel-
// strike cycles when cycles last 0.8-1.4 s (the duration filter's range around ~1 s); at least one.
TEST(GaitCyclesRealData, Cmu16StraightAndVeerClips) {
  CROWDSYNTH_REQUIRE_MOCAP(dir);
  for (const CmuClip& c : kCmu) {
    SCOPED_TRACE(c.file);
    const BvhClip clip = load_bvh(dir / "lasagnaphil-gengine_cmu16-retargeted-30fps" / c.file);
    EXPECT_NEAR(clip.frame_count * clip.frame_time, c.duration, 0.02);
    const Prepared p = prepare(clip, identity_joint_map());
    const int n = p.cycles.accepted();
    const int lo = std::max(1, static_cast<int>(std::floor(c.duration / 1.4)) - 1);
    const int hi = static_cast<int>(std::floor(c.duration / 0.8));
    EXPECT_GE(n, lo);
    EXPECT_LE(n, hi);
    double speed = 0.0, curvature = 0.0;
    for (const GaitCycle& g : p.cycles.cycles) {
      if (!g.accepted) continue;
      EXPECT_GT(g.duration_s, 0.8);
      EXPECT_LT(g.duration_s, 1.4);
      speed += g.source_speed_mps / n;
      curvature += g.curvature_deg;
      if (c.turn != 0) {
        EXPECT_EQ(g.curvature_deg > 0 ? 1 : -1, c.turn) << g.curvature_deg;
      } else {
        EXPECT_LT(std::abs(g.curvature_deg), 10.0);
      }
      EXPECT_GT(g.left_stance, 0.35);
      EXPECT_LT(g.left_stance, 0.75);
    }
    EXPECT_NEAR(speed, c.speed, 0.2 * c.speed);
    if (c.turn != 0) {
      EXPECT_EQ(curvature > 0 ? 1 : -1, c.turn);
    }
  }
}

}  // namespace
}  // namespace crowdsynth::learn
