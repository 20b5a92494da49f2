// Retargeting: identity on the canonical family, invariance to a renamed / re-rested / rescaled
// copy of the skeleton, mismatched maps, and real 100STYLE foot heights.
#include "data/retarget_to_canonical.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "anim/forward_kinematics.h"
#include "base/input_error.h"
#include "data/canonical_skeleton.h"
#include "io/bvh.h"
#include "learning/data/synthetic_walk.h"
#include "support/test_data.h"

namespace crowdsynth::learn {
namespace {

using testing::synthetic_walk_bvh;
using testing::SyntheticWalk;

BvhClip synthetic_clip(const SyntheticWalk& w, const std::string& name) {
  return parse_bvh(synthetic_walk_bvh(w), name, LengthUnit::Centimetres);
}

JointMap prefixed_map(const std::string& prefix) {
  JointMap m = identity_joint_map();
  m.name = "prefixed";
  m.source = "<test>";
  for (std::string& s : m.source_joint) s = prefix + s;
  return m;
}

double angle_deg(glm::dvec3 a, glm::dvec3 b) {
  const double c = glm::dot(glm::normalize(a), glm::normalize(b));
  return glm::degrees(std::acos(std::clamp(c, -1.0, 1.0)));
}

TEST(Retarget, IdentityMapReproducesTheSyntheticClip) {
  SyntheticWalk w;
  const BvhClip clip = synthetic_clip(w, "synthetic.bvh");
  const CanonicalMotion m = retarget_clip(clip, identity_joint_map());
  ASSERT_EQ(m.frame_count, clip.frame_count);
  EXPECT_NEAR(m.scale, 1.0, 1e-6);
  for (int f = 0; f < m.frame_count; f += 7) {
    const double t = f / w.fps;
    for (int i = 0; i < canonical_skeleton().joint_count(); ++i) {
      const glm::dquat a = m.frame_rotations(f)[i];
      const glm::dquat b = testing::synthetic_local_rotation(w, i, t);
      EXPECT_GT(std::abs(glm::dot(a, b)), 1.0 - 1e-9) << "frame " << f << " joint " << i;
    }
  }
}

TEST(Retarget, WorldPoseAgreesWithCoreForwardKinematics) {
  SyntheticWalk w;
  const CanonicalMotion m = retarget_clip(synthetic_clip(w, "s.bvh"), identity_joint_map());
  const Skeleton& sk = canonical_skeleton();
  const int n = sk.joint_count();
  std::vector<glm::dquat> wr(n);
  std::vector<glm::dvec3> wp(n);
  std::vector<glm::quat> lq(n);
  std::vector<glm::vec3> lt(sk.offsets);
  std::vector<glm::mat4> world(n);
  canonical_world_pose(m, 17, wr, wp);
  for (int i = 0; i < n; ++i) lq[i] = glm::quat(m.frame_rotations(17)[i]);
  lt[0] = glm::vec3(m.root_position[17]);
  forward_kinematics(sk, lq, lt, glm::mat4(1.0f), world);
  for (int i = 0; i < n; ++i)
    EXPECT_LT(glm::length(glm::dvec3(world[i][3]) - wp[i]), 1e-5) << sk.names[i];
}

// The copy: every joint renamed, arms re-rested (T-pose instead of arms down), legs and spine
// rest frames twisted, the whole skeleton facing -X instead of +Z, bones 10 % longer. It carries
// the same world motion, so after retargeting, world bone directions must match the original's
// (rotated by the facing change) to < 1 degree.
TEST(Retarget, RenamedReRestedCopyGivesTheSameWorldBoneDirections) {
  SyntheticWalk w;
  const BvhClip original = synthetic_clip(w, "original.bvh");
  SyntheticWalk copy = w;
  copy.prefix = "src_";
  copy.length_scale = 1.1;
  const glm::dquat facing = glm::angleAxis(std::numbers::pi / 2, glm::dvec3(0, 1, 0));
  copy.rest_rotation = [&](int i) {
    const int j = canonical_joint_of_skeleton_index(i);
    const glm::dvec3 Z(0, 0, 1), X(1, 0, 0), Y(0, 1, 0);
    switch (j) {
      case kPelvis:
        return facing;
      case kLHumerus:
      case kLRadius:
      case kLHand:
        return glm::angleAxis(-1.4, Z);
      case kRHumerus:
      case kRRadius:
      case kRHand:
        return glm::angleAxis(1.4, Z);
      case kLFemur:
      case kRFemur:
        return glm::angleAxis(0.4, Y) * glm::angleAxis(0.2, X);
      case kThorax:
        return glm::angleAxis(0.3, X);
      case kLFoot:
      case kRFoot:
        return glm::angleAxis(0.5, X);
      default:
        return glm::dquat(1, 0, 0, 0);
    }
  };
  const BvhClip renamed = synthetic_clip(copy, "copy.bvh");
  const CanonicalMotion a = retarget_clip(original, identity_joint_map());
  const CanonicalMotion b = retarget_clip(renamed, prefixed_map("src_"));
  EXPECT_NEAR(b.scale, 1.0 / 1.1, 1e-4);
  const Skeleton& sk = canonical_skeleton();
  const int n = sk.joint_count();
  std::vector<glm::dquat> ra(n), rb(n);
  std::vector<glm::dvec3> pa(n), pb(n);
  // The copy's rest pose faces facing^-1 (+Z); retargeting turns that onto +Z with F = facing,
  // so the retargeted copy is the original's world motion turned by `facing`.
  double worst = 0.0;
  for (int f = 0; f < a.frame_count; f += 5) {
    canonical_world_pose(a, f, ra, pa);
    canonical_world_pose(b, f, rb, pb);
    for (int i = 1; i < n; ++i) {
      const int p = sk.parents[i];
      worst = std::max(worst, angle_deg(facing * (pa[i] - pa[p]), pb[i] - pb[p]));
    }
    EXPECT_LT(glm::length(facing * a.root_position[f] - b.root_position[f]), 1e-4) << f;
  }
  EXPECT_LT(worst, 1.0);
  EXPECT_GT(worst, 0.0);  // (the copy really is a different skeleton)
}

TEST(Retarget, MissingJointNamesClipMapAndJoint) {
  SyntheticWalk w;
  w.duration_s = 0.5;
  const BvhClip clip = synthetic_clip(w, "walk_clip.bvh");
  JointMap map = identity_joint_map();
  map.name = "style100";
  map.source = "style100.json";
  map.source_joint[kThorax] = "Chest4";
  try {
    retarget_clip(clip, map);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("walk_clip.bvh"), std::string::npos) << msg;
    EXPECT_NE(msg.find("style100"), std::string::npos) << msg;
    EXPECT_NE(msg.find("Chest4"), std::string::npos) << msg;
    EXPECT_NE(msg.find("thorax"), std::string::npos) << msg;
  }
}

TEST(Retarget, HierarchyViolationIsAnInputError) {
  SyntheticWalk w;
  w.duration_s = 0.5;
  const BvhClip clip = synthetic_clip(w, "c.bvh");
  JointMap map = identity_joint_map();
  std::swap(map.source_joint[kLTibia], map.source_joint[kRTibia]);
  EXPECT_THROW(retarget_clip(clip, map), InputError);
}

// 100STYLE (T-pose rest, 23 joints, cm, 60 fps) onto the canonical body: at stance (the lower
// foot, slow frames) the lowest canonical foot point (ankle or toe) is within 2 cm of the
// canonical stance ankle height (a flat canonical foot has its ankle and toe joints there).
TEST(RetargetRealData, Style100FeetStayNearTheFloorAtStance) {
  CROWDSYNTH_REQUIRE_MOCAP(dir);
  const JointMap map =
      load_joint_map(test::source_dir() / "learning/configs/joint_maps/style100.json");
  const BvhClip clip = load_bvh(dir / "buttercutter-RSMT_100STYLE/angry_reference.bvh");
  const CanonicalMotion m = retarget_clip(clip, map);
  EXPECT_NEAR(m.scale, 0.95, 0.03);  // canonical 81.96 cm legs / 100STYLE 86.96 cm
  const Skeleton& sk = canonical_skeleton();
  std::vector<glm::dquat> wr(sk.joint_count());
  std::vector<glm::dvec3> wp(sk.joint_count()), prev(sk.joint_count());
  int stance = 0, high = 0;
  double worst = 0.0;
  for (int f = 0; f < m.frame_count; ++f) {
    canonical_world_pose(m, f, wr, wp);
    if (f > 0) {
      for (int side = 0; side < 2; ++side) {
        const int ankle = canonical_skeleton_index(side ? kRFoot : kLFoot);
        const int toe = canonical_skeleton_index(side ? kRToes : kLToes);
        const int other = canonical_skeleton_index(side ? kLFoot : kRFoot);
        const double speed = glm::length(wp[ankle] - prev[ankle]) / m.frame_time;
        if (wp[ankle].y > wp[other].y || speed > 0.2) continue;  // not the slow lower foot
        const double h = std::min(wp[ankle].y, wp[toe].y);
        ++stance;
        const double off = std::fabs(h - kCanonicalStanceAnkleHeight);
        high += off > 0.02 ? 1 : 0;
        worst = std::max(worst, off);
      }
    }
    prev = wp;
  }
  ASSERT_GT(stance, 1000);
  // Measured: no stance frame farther than 2 cm (worst 1.2 cm); allow 2 % (heel-rocker frames).
  EXPECT_LT(static_cast<double>(high) / stance, 0.02) << "worst " << worst << " share " << double(high) / stance;
}

// Median pitch (degrees, toe up > 0) of canonical joint `j`'s bone over the frames in which its
// side's ankle is in the lowest quarter of its heights (the retargeting's stance frames).
double stance_pitch_deg(const CanonicalMotion& m, int j) {
  const Skeleton& sk = canonical_skeleton();
  std::vector<glm::dquat> wr(sk.joint_count());
  std::vector<glm::dvec3> wp(sk.joint_count());
  const int ankle = canonical_skeleton_index(j == kLFoot || j == kLToes ? kLFoot : kRFoot);
  const int i = canonical_skeleton_index(j);
  std::vector<std::pair<double, double>> samples;  // (ankle height, pitch)
  for (int f = 0; f < m.frame_count; ++f) {
    canonical_world_pose(m, f, wr, wp);
    const glm::dvec3 d = wp[i + 1] - wp[i];
    samples.push_back({wp[ankle].y, glm::degrees(std::atan2(d.y, std::hypot(d.x, d.z)))});
  }
  std::sort(samples.begin(), samples.end());
  std::vector<double> low;
  for (size_t k = 0; k < samples.size() / 4; ++k) low.push_back(samples[k].second);
  std::sort(low.begin(), low.end());
  return low[low.size() / 2];
}

// A family whose feet stand pitched 27 deg toe-down at stance (as 100STYLE's rest direction does)
// retargets to flat stance feet; the legs above and the swing motion about the stance pose are
// the same as the unpitched walk's.
TEST(Retarget, StanceFeetOfAPitchedFamilyComeOutFlat) {
  SyntheticWalk level;
  SyntheticWalk pitched = level;
  pitched.foot_pitch_rad = glm::radians(27.0);
  const CanonicalMotion a = retarget_clip(synthetic_clip(level, "level.bvh"), identity_joint_map());
  const CanonicalMotion b = retarget_clip(synthetic_clip(pitched, "pitched.bvh"), identity_joint_map());
  for (int j : {kLFoot, kRFoot}) {
    EXPECT_NEAR(stance_pitch_deg(a, j), 0.0, 0.1);
    EXPECT_NEAR(stance_pitch_deg(b, j), 0.0, 0.5);
  }
  EXPECT_NEAR(glm::degrees(b.stance_pitch[0]), -27.0, 0.5);  // lfoot (kFootJoints order)
  EXPECT_NEAR(glm::degrees(b.stance_pitch[2]), -27.0, 0.5);  // rfoot
  const Skeleton& sk = canonical_skeleton();
  std::vector<glm::dquat> ra(sk.joint_count()), rb(sk.joint_count());
  std::vector<glm::dvec3> pa(sk.joint_count()), pb(sk.joint_count());
  for (int f = 0; f < a.frame_count; f += 5) {
    canonical_world_pose(a, f, ra, pa);
    canonical_world_pose(b, f, rb, pb);
    for (int j : {kLFoot, kRFoot, kLToes, kRToes}) {
      const int i = canonical_skeleton_index(j);
      EXPECT_LT(glm::length(pa[i] - pb[i]), 1e-3) << "frame " << f << " joint " << j;  // legs unchanged
      EXPECT_LT(angle_deg(pa[i + 1] - pa[i], pb[i + 1] - pb[i]), 0.5) << "frame " << f << " joint " << j;
    }
  }
}

// The real 100STYLE feet: their rest direction from ankle to ball points 26.9 deg down, and the
// retargeting used to carry it into every stance (-24..-28 deg). Now every stance foot and toe of
// 100STYLE and CMU clips lies within 2 deg of flat (measured: -0.4..-1.2 deg for the feet).
TEST(RetargetRealData, StanceFeetAreFlatInEveryFamily) {
  CROWDSYNTH_REQUIRE_MOCAP(dir);
  const JointMap s100 = load_joint_map(test::source_dir() / "learning/configs/joint_maps/style100.json");
  struct Clip {
    const char* file;
    bool style100;
  };
  for (const Clip c : {Clip{"buttercutter-RSMT_100STYLE/angry_reference.bvh", true},
                       Clip{"buttercutter-RSMT_100STYLE/rushed_reference.bvh", true},
                       Clip{"lasagnaphil-gengine_cmu16-retargeted-30fps/16_15_walk.bvh", false}}) {
    const BvhClip clip = load_bvh(dir / c.file);
    const CanonicalMotion m = retarget_clip(clip, c.style100 ? s100 : identity_joint_map());
    for (int j : {kLFoot, kRFoot, kLToes, kRToes}) EXPECT_NEAR(stance_pitch_deg(m, j), 0.0, 2.0) << c.file << " joint " << j;
    if (c.style100) {
      // The rest alignment alone left the 100STYLE stance feet pitched toe-down by about the rest
      // direction (-26.9 deg).
      EXPECT_LT(glm::degrees(m.stance_pitch[0]), -20.0) << c.file;
      EXPECT_LT(glm::degrees(m.stance_pitch[2]), -20.0) << c.file;
    }
  }
}

}  // namespace
}  // namespace crowdsynth::learn
