#pragma once
// The sun's shadow map: a depth image the shadow pass renders the characters into (from
// SunShadow::view_proj) and the lit passes sample with a nearest-texel comparison sampler
// (shaders/lighting.glsl filters the 16 nearest texels, four 2x2 gathers). One image serves every frame in flight:
// begin() waits for the previous frame's reads before clearing it.
#include <cstdint>

#include <vulkan/vulkan.h>

#include "vk/handle.h"
#include "vk/image.h"

namespace crowdsynth {
namespace vk {
class Context;
}

class ShadowMap {
 public:
  // 2048 texels: ~3 cm over the 60 m a crowd shot covers, which the filter softens to ~10 cm
  // penumbrae (chosen on the golden scenes; 4096 costs 4x the clear and raster time on lavapipe).
  static constexpr uint32_t kDefaultSize = 2048;
  static constexpr VkFormat kFormat = VK_FORMAT_D32_SFLOAT;

  ShadowMap(const vk::Context& ctx, uint32_t size = kDefaultSize);

  // Transitions the map for depth writes (after the previous frame's fragment reads), begins a
  // depth-only dynamic rendering pass cleared to 1 (lit) and sets viewport and scissor.
  void begin(VkCommandBuffer cmd) const;
  // Ends the pass and makes the depth visible to fragment shaders.
  void end(VkCommandBuffer cmd) const;

  uint32_t size() const { return size_; }
  VkImageView view() const { return image_.view(); }
  VkSampler sampler() const { return sampler_.get(); }

 private:
  uint32_t size_;
  vk::Image image_;
  vk::Handle<VkSampler> sampler_;
};

}  // namespace crowdsynth
