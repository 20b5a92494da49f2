// Export of a synthesized walk (what `crowdsynth export-bvh` writes): the default model's walk,
// written with format_bvh and read back with the project's BVH loader, has the requested frames
// and frame time, the canonical skeleton, and the local rotations and root positions that a
// SynergyCrowd of the same walker evaluates, for both drives and for a style blend.
#include "anim/synthesized_walk.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "io/bvh.h"
#include "io/bvh_write.h"
#include "io/model_file.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

SynergyModel default_model() {
  return load_model(test::source_dir() / "assets" / "default_model.csm");
}

double angle_deg(const glm::quat& a, const glm::quat& b) {
  const glm::dquat d = glm::inverse(glm::normalize(glm::dquat(a))) * glm::normalize(glm::dquat(b));
  return glm::degrees(2.0 * std::atan2(glm::length(glm::dvec3(d.x, d.y, d.z)), std::abs(d.w)));
}

void check_round_trip(const SynergyModel& m, const std::vector<float>& blend,
                      SynergyCrowd::Drive drive) {
  const int frames = 75;  // 2.5 s at 30 fps
  const double frame_time = 1.0 / 30.0;
  const SynthesizedWalk walk = synthesize_walk(m, blend, frames, frame_time, drive);
  const BvhClip clip = parse_bvh(
      format_bvh(m.skeleton,
                 {walk.frame_count, walk.frame_time, walk.local_rotations, walk.root_positions}),
      "export.bvh");  // LengthUnit::Auto must find centimetres
  EXPECT_DOUBLE_EQ(clip.metres_per_unit, 0.01);
  ASSERT_EQ(clip.frame_count, frames);
  EXPECT_NEAR(clip.frame_time, frame_time, 1e-9);
  const Skeleton sk = skeleton_from_bvh(clip);
  ASSERT_EQ(sk.joint_count(), m.skeleton.joint_count());
  for (int j = 0; j < sk.joint_count(); ++j) {
    EXPECT_EQ(sk.names[j], m.skeleton.names[j]);
    EXPECT_EQ(sk.parents[j], m.skeleton.parents[j]);
    EXPECT_LT(glm::length(sk.offsets[j] - m.skeleton.offsets[j]), 1e-6f);
  }
  // An independent evaluation of the same walker, frame by frame.
  SkinnedMesh bind_only;
  bind_only.inverse_bind.assign(static_cast<size_t>(sk.joint_count()), glm::mat4(1.0f));
  SynergyWalker w;
  w.blend = blend;
  w.follow_curvature = true;
  SynergyCrowd crowd(m, bind_only, {w}, drive);
  const int n = sk.joint_count();
  std::vector<glm::quat> expected(n), read(n);
  std::vector<glm::vec3> translations(n);
  double worst = 0.0, moved = 0.0, swing = 0.0;
  for (int f = 0; f < frames; ++f) {
    const double t = f * frame_time;
    crowd.advance_to(t);
    glm::mat4 root(1.0f);
    glm::vec3 root_translation(0.0f);
    crowd.pose(0, t, expected, root, root_translation);
    bvh_frame_pose(clip, f, read, translations);
    for (int j = 0; j < n; ++j) worst = std::max(worst, angle_deg(read[j], expected[j]));
    const glm::vec3 p = glm::vec3(root * glm::vec4(root_translation, 1.0f));
    EXPECT_LT(glm::length(translations[0] - p), 1e-5f) << "frame " << f;
    moved = std::max(moved, static_cast<double>(glm::length(glm::vec2(p.x, p.z))));
    swing = std::max(swing, angle_deg(read[m.skeleton.find("lfemur")], glm::quat(1, 0, 0, 0)));
  }
  EXPECT_LT(worst, 0.01);  // the print precision (6 decimals of a degree) allows ~1e-4
  // It is a walk: the root travels (every default style walks >= 1 m/s, so > 1 m in 2.5 s) and
  // the hip swings.
  EXPECT_GT(moved, 1.0);
  EXPECT_GT(swing, 10.0);
}

TEST(SynthesizedWalk, OscillatorDriveRoundTripsThroughBvh) {
  const SynergyModel m = default_model();
  std::vector<float> blend(m.styles.size(), 0.0f);
  blend[0] = 1.0f;
  check_round_trip(m, blend, SynergyCrowd::Drive::Oscillators);
}

TEST(SynthesizedWalk, PhaseDriveAndBlendRoundTripThroughBvh) {
  const SynergyModel m = default_model();
  std::vector<float> blend(m.styles.size(), 0.0f);
  blend[0] = 0.6f;
  blend.back() = 0.4f;
  check_round_trip(m, blend, SynergyCrowd::Drive::Phase);
}

TEST(SynthesizedWalk, BadArguments) {
  SynergyModel m = default_model();
  const std::vector<float> blend(m.styles.size(), 1.0f);
  EXPECT_THROW(synthesize_walk(m, blend, 0, 0.1, SynergyCrowd::Drive::Phase),
               std::invalid_argument);
  EXPECT_THROW(synthesize_walk(m, blend, 3, 0.0, SynergyCrowd::Drive::Phase),
               std::invalid_argument);
  EXPECT_THROW(synthesize_walk(m, std::vector<float>(1, 1.0f), 3, 0.1, SynergyCrowd::Drive::Phase),
               std::invalid_argument);
  m.lut = SynergyLut{};
  EXPECT_THROW(synthesize_walk(m, blend, 3, 0.1, SynergyCrowd::Drive::Oscillators),
               std::invalid_argument);
  EXPECT_EQ(synthesize_walk(m, blend, 3, 0.1, SynergyCrowd::Drive::Phase).frame_count, 3);
}

}  // namespace
}  // namespace crowdsynth
