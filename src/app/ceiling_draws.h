#pragma once
// The graphics ceilings of `crowdsynth bench` (shaders/shared/ceiling_layout.h), each with its own
// target: triangles of a depth-only draw (D32, no fragment shader, the shadow pass's depth bias),
// triangles of an empty-fragment draw (RGBA8 + D32, constant colour), the fill rate of a
// full-screen triangle (RGBA8, constant colour), the clear of a D32 target (as the sun's shadow
// map is cleared) and a frame's target (its colour and depth cleared and, multisampled, resolved:
// what every frame of the offscreen renderer costs before it draws anything). record() records
// `repetitions` units of work: draws inside one render pass, or one render pass per clear.
#include <cstdint>

#include <vulkan/vulkan.h>

#include "vk/buffer.h"
#include "vk/handle.h"
#include "vk/image.h"

namespace crowdsynth {

namespace vk {
class Context;
}

enum class CeilingDrawKind {
  DepthOnlyPatches,  // the patch mesh, instanced, into depth only
  ConstantPatches,   // the patch mesh, instanced, into colour + depth with ceiling_constant.frag
  FullScreen,        // one full-screen triangle into colour only
  DepthClear,        // begin (clear) and end rendering of a depth-only target
  FrameTarget,       // begin (clear) and end rendering of colour + depth, resolved when multisampled
};

class CeilingDraw {
 public:
  // A target of width x height at `samples` (1, 2, 4, 8; std::invalid_argument when the device
  // lacks it); patch kinds draw `instances` patches per repetition. VulkanError when creation
  // fails.
  CeilingDraw(const vk::Context& ctx, CeilingDrawKind kind, uint32_t width, uint32_t height,
              VkSampleCountFlagBits samples, uint32_t instances);
  void record(VkCommandBuffer cmd, uint32_t repetitions) const;
  // Triangles (patch kinds), pixels (full screen: width x height) or 1 (a clear, a frame's
  // target) per repetition.
  double work_per_repetition() const;
  static uint32_t patch_triangles();

 private:
  void begin(VkCommandBuffer cmd) const;

  CeilingDrawKind kind_;
  uint32_t width_, height_, instances_;
  uint32_t index_count_ = 0;
  vk::Image color_, depth_, resolve_;  // resolve_: FrameTarget when multisampled
  vk::Buffer vertices_, indices_;
  vk::Handle<VkDescriptorSetLayout> set_layout_;
  vk::Handle<VkDescriptorPool> pool_;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  vk::Handle<VkPipelineLayout> layout_;
  vk::Handle<VkPipeline> pipeline_;
};

}  // namespace crowdsynth
