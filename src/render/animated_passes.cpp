#include "render/animated_passes.h"

#include "vk/timestamps.h"

namespace crowdsynth {

FramePasses animated_crowd_passes(AnimatedCrowdRenderer& renderer) {
  FramePasses passes;
  AnimatedCrowdRenderer* a = &renderer;
  passes.compute = [a](VkCommandBuffer cmd, uint32_t slot, vk::TimestampPool& ts) {
    for (uint32_t k = kStampOscillators; k <= kStampPosed; ++k) ts.write(cmd, k, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT);
    a->record_cull(cmd, slot, &ts, kStampCulled);
    ts.write(cmd, kStampSkinned, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
  };
  passes.shadow = [a](VkCommandBuffer cmd, uint32_t slot) { a->draw_shadow(cmd, slot); };
  passes.draw = [a](VkCommandBuffer cmd, uint32_t slot) { a->draw(cmd, slot); };
  return passes;
}

}  // namespace crowdsynth
