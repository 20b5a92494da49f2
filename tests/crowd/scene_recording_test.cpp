// Scene recording for export: keyframes on simulation steps (count, spacing, rejection of rates
// above the step rate), and recorded tracks that rebuild the CPU animation's world joints by
// forward kinematics, deterministically.
#include "crowd/scene_recording.h"

#include <cmath>
#include <cstring>

#include <gtest/gtest.h>

#include "anim/forward_kinematics.h"
#include "crowd_test_util.h"

namespace crowdsynth {
namespace {

TEST(SceneKeyframes, DividingRateLandsExactlyOnSteps) {
  const SceneKeyframes k = scene_keyframes(1.0 / 60.0, 2.0, 30.0);
  ASSERT_EQ(k.steps.size(), 61u);
  for (size_t i = 0; i < k.steps.size(); ++i) {
    EXPECT_EQ(k.steps[i], int64_t(2 * i));
    EXPECT_FLOAT_EQ(k.times[i], float(double(i) / 30.0));
  }
}

TEST(SceneKeyframes, OtherRatesSnapWithinHalfAStep) {
  const double dt = 1.0 / 60.0;
  for (const double fps : {24.0, 25.0, 7.0, 59.0, 60.0}) {
    const SceneKeyframes k = scene_keyframes(dt, 3.3, fps);
    ASSERT_EQ(k.steps.size(), size_t(std::llround(3.3 * fps) + 1)) << fps;
    EXPECT_EQ(k.steps.front(), 0);
    for (size_t i = 0; i < k.steps.size(); ++i) {
      EXPECT_LE(std::abs(double(k.times[i]) - double(i) / fps), dt / 2 + 1e-6) << fps;
      if (i > 0) {
        EXPECT_GT(k.steps[i], k.steps[i - 1]) << fps;
        EXPECT_GT(k.times[i], k.times[i - 1]) << fps;
      }
    }
  }
}

TEST(SceneKeyframes, RejectsBadArguments) {
  EXPECT_THROW(scene_keyframes(1.0 / 60.0, 1.0, 61.0),
               std::invalid_argument);  // above the step rate
  EXPECT_THROW(scene_keyframes(1.0 / 60.0, 0.0, 30.0), std::invalid_argument);
  EXPECT_THROW(scene_keyframes(1.0 / 60.0, -1.0, 30.0), std::invalid_argument);
  EXPECT_THROW(scene_keyframes(1.0 / 60.0, NAN, 30.0), std::invalid_argument);
  EXPECT_THROW(scene_keyframes(0.0, 1.0, 30.0), std::invalid_argument);
  EXPECT_THROW(scene_keyframes(1.0 / 60.0, 1.0, 0.0), std::invalid_argument);
}

// FK of the recorded local rotations and root position reproduces the world joints of a second,
// identical run at every keyframe (float rounding only), and recording twice gives the same bytes.
TEST(SceneRecording, TracksRebuildWorldJoints) {
  const SynergyModel& model = test::default_model();
  const Scene scene = test::shipped_scene("folk-dance");
  const SceneKeyframes keys = scene_keyframes(scene.dt, 1.0, 20.0);
  const std::vector<int> chosen = {19, 3};
  SceneRunner a(scene, model, false), b(scene, model, false), twin(scene, model, false);
  const std::vector<GltfCharacterTrack> ta = record_scene(a, chosen, keys),
                                        tb = record_scene(b, chosen, keys);
  ASSERT_EQ(ta.size(), 2u);
  EXPECT_EQ(ta[0].name, "c19");
  EXPECT_EQ(ta[1].name, "c3");
  EXPECT_EQ(ta[0].tint_upper, twin.setup().tint_upper[19]);
  const int joints = model.skeleton.joint_count();
  for (size_t i = 0; i < ta.size(); ++i) {
    ASSERT_EQ(ta[i].local_rotations.size(), keys.steps.size() * size_t(joints));
    ASSERT_EQ(ta[i].root_translations.size(), keys.steps.size());
    EXPECT_EQ(std::memcmp(ta[i].local_rotations.data(), tb[i].local_rotations.data(),
                          ta[i].local_rotations.size() * sizeof(glm::quat)),
              0);
    EXPECT_EQ(std::memcmp(ta[i].root_translations.data(), tb[i].root_translations.data(),
                          ta[i].root_translations.size() * sizeof(glm::vec3)),
              0);
  }
  std::vector<glm::mat4> world(static_cast<size_t>(joints));
  std::vector<glm::vec3> translations = model.skeleton.offsets;
  float max_error = 0.0f;
  for (size_t k = 0; k < keys.steps.size(); ++k) {
    while (twin.simulation().steps() < keys.steps[k]) twin.step();
    for (size_t i = 0; i < chosen.size(); ++i) {
      translations[0] = ta[i].root_translations[k];
      forward_kinematics(model.skeleton,
                         std::span<const glm::quat>(ta[i].local_rotations)
                             .subspan(k * size_t(joints), size_t(joints)),
                         translations, glm::mat4(1.0f), world);
      for (int j = 0; j < joints; ++j) {
        const glm::mat4& cpu =
            twin.cpu_animation()->world_joints()[size_t(chosen[i]) * size_t(joints) + size_t(j)];
        for (int c = 0; c < 4; ++c)
          max_error = std::max(max_error, glm::length(cpu[c] - world[size_t(j)][c]));
      }
    }
  }
  EXPECT_LT(max_error, 1e-5f);  // float rounding of R_parent^T R_joint and FK again
}

TEST(SceneRecording, RejectsUnknownCharactersAndLateRuns) {
  const SynergyModel& model = test::default_model();
  const Scene scene = test::shipped_scene("folk-dance");
  const SceneKeyframes keys = scene_keyframes(scene.dt, 0.1, 30.0);
  SceneRunner runner(scene, model, false);
  const std::vector<int> out_of_range = {0, 20}, negative = {-1};
  EXPECT_THROW(record_scene(runner, out_of_range, keys), std::invalid_argument);
  EXPECT_THROW(record_scene(runner, negative, keys), std::invalid_argument);
  runner.step();
  const std::vector<int> ok = {0};
  EXPECT_THROW(record_scene(runner, ok, keys), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth
