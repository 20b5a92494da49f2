#pragma once
// Command buffers: one-shot submission for set-up work, and a reusable per-frame slot
// (command buffer + fence) for the render loop.
#include <functional>
#include <utility>

#include <vulkan/vulkan.h>

#include "vk/handle.h"

namespace crowdsynth::vk {

class Context;

// Records `record` into a fresh primary command buffer, submits it and waits for completion.
void submit_one_shot(const Context& ctx, const std::function<void(VkCommandBuffer)>& record);

// One frame's command buffer and its fence (created signalled, so the first wait returns).
class FrameSlot {
 public:
  FrameSlot() = default;
  explicit FrameSlot(const Context& ctx);
  FrameSlot(FrameSlot&& other) noexcept { *this = std::move(other); }
  FrameSlot& operator=(FrameSlot&& other) noexcept;
  FrameSlot(const FrameSlot&) = delete;
  FrameSlot& operator=(const FrameSlot&) = delete;
  ~FrameSlot();

  // Waits for the previous submission of this slot, then resets and begins the command buffer.
  VkCommandBuffer begin(const Context& ctx);
  // Ends and submits the command buffer, signalling the slot's fence.
  void submit(const Context& ctx);
  // Waits until this slot's last submission completed (throws VulkanError on device loss).
  void wait(const Context& ctx) const;
  VkCommandBuffer command_buffer() const { return cmd_; }

 private:
  void release() noexcept;

  VkDevice device_ = VK_NULL_HANDLE;
  VkCommandPool pool_ = VK_NULL_HANDLE;
  VkCommandBuffer cmd_ = VK_NULL_HANDLE;
  Handle<VkFence> fence_;
  bool submitted_ = false;  // a submission signals fence_ (created signalled: nothing to wait for)
};

// A full pipeline barrier between two stage/access sets for global memory (synchronization2).
// Sets viewport (depth 0..1) and scissor to the whole width x height target (the pipelines'
// dynamic state).
void set_full_viewport(VkCommandBuffer cmd, uint32_t width, uint32_t height);

void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                    VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access);

// A layout transition of a whole image (all mips/layers of `aspect`).
void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect,
                   VkImageLayout old_layout, VkImageLayout new_layout,
                   VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                   VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access,
                   uint32_t layer_count = 1);

}  // namespace crowdsynth::vk
