// Replaying a recorded state on the GPU animation (what `render --state` does per frame): a
// scene runs on GpuCrowdAnimation as `render --scene` runs it (feedback one step late, coupled
// oscillators); at several times its oscillator state, controls and blends are taken, and two
// fresh animations given exactly those inputs must produce the same skin matrices bit for bit:
// one through set_oscillator_state and a step of 0 s (mix + FK without an oscillator substep),
// one through replay_step (the same without waiting for the device, as render --state uses it).
// That is the property that makes a range render's frames identical to a full run's.
#include <cstring>

#include <gtest/gtest.h>

#include "anim/humanoid_mesh.h"
#include "crowd/scene.h"
#include "crowd/scene_runner.h"
#include "gpu/gpu_crowd_animation.h"
#include "io/model_file.h"
#include "support/gpu/vk_test_context.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

class GpuStateReplay : public test::VkTest {};

TEST_F(GpuStateReplay, RecordedInputsReposeEveryCharacterBitForBit) {
  const SynergyModel model = load_model(test::source_dir() / "assets" / "default_model.csm");
  // Walkers coupled in a ring, turning towards a goal (so blends and cadences change over time).
  const Scene scene = parse_scene(R"({"duration": 3, "seed": 4, "groups": [
      {"count": 12, "style": "straight", "placement": {"pattern": "grid", "columns": 4},
       "goals": [[6, 9]], "coupling": {"topology": "ring", "gain": 1.5}}]})",
                                  "replay.json", style_names(model));
  GpuCrowdAnimation* recorded = nullptr;
  SimulationOptions options;
  options.feedback_lag = 1;
  SceneRunner runner(scene, model, /*measure=*/false, options,
                     [&](const CrowdSetup& setup, std::span<const glm::mat4> inverse_bind) {
                       auto a = std::make_unique<GpuCrowdAnimation>(
                           ctx(), model, inverse_bind, setup.controls, setup.blends, setup.phase);
                       recorded = a.get();
                       return std::unique_ptr<CrowdAnimation>(std::move(a));
                     });
  ASSERT_NE(recorded, nullptr);
  const std::vector<glm::mat4> inverse_bind = make_humanoid_mesh(model.skeleton).inverse_bind;
  const std::vector<float> zero_phase(size_t(scene.count()), 0.0f);
  // The replaying animation starts elsewhere (phase 0, the setup's controls) on purpose.
  GpuCrowdAnimation replay(ctx(), model, inverse_bind, runner.setup().controls,
                           runner.setup().blends, zero_phase);
  GpuCrowdAnimation streamed(ctx(), model, inverse_bind, runner.setup().controls,
                             runner.setup().blends, zero_phase);
  int compared = 0;
  for (double t : {0.0, 0.05, 0.4, 1.0, 2.5}) {
    SCOPED_TRACE(t);
    runner.run_until(t);
    recorded->drain();
    const GpuCrowdAnimation::Snapshot want = recorded->snapshot();
    std::copy(recorded->controls().begin(), recorded->controls().end(), replay.controls().begin());
    std::copy(recorded->blends().begin(), recorded->blends().end(), replay.blends().begin());
    replay.set_oscillator_state(want.y, want.ydot);
    replay.step(0.0);
    replay.drain();
    std::copy(recorded->controls().begin(), recorded->controls().end(),
              streamed.controls().begin());
    std::copy(recorded->blends().begin(), recorded->blends().end(), streamed.blends().begin());
    streamed.replay_step(want.y, want.ydot);
    streamed.drain();
    for (const GpuCrowdAnimation* a : {&replay, &streamed}) {
      const GpuCrowdAnimation::Snapshot got = a->snapshot();
      ASSERT_EQ(got.skins.size(), want.skins.size());
      EXPECT_EQ(std::memcmp(got.skins.data(), want.skins.data(),
                            want.skins.size() * sizeof(gpu::SkinMatrix)),
                0)
          << "skin matrices differ";
      EXPECT_EQ(got.y, want.y) << "a 0 s step must not advance the oscillators";
      EXPECT_EQ(got.dofs, want.dofs);
    }
    ++compared;
  }
  EXPECT_EQ(compared, 5);
  // The poses do change over time (the comparison is not of a still crowd).
  runner.run_until(2.9);
  recorded->drain();
  const GpuCrowdAnimation::Snapshot later = recorded->snapshot();
  const GpuCrowdAnimation::Snapshot last = replay.snapshot();
  EXPECT_NE(std::memcmp(later.skins.data(), last.skins.data(),
                        last.skins.size() * sizeof(gpu::SkinMatrix)),
            0);
}

}  // namespace
}  // namespace crowdsynth
