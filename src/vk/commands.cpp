#include "vk/commands.h"

#include <atomic>
#include <cstdint>
#include <cstdlib>
#include <utility>

#include "vk/check.h"
#include "vk/context.h"

namespace crowdsynth::vk {
namespace {
// Fence waits are bounded so a hung device becomes an error, not a hang: 60 s is far above
// any frame we submit (a 10,000-character frame on lavapipe takes well under 2 s).
constexpr uint64_t kFenceTimeoutNs = 60ull * 1000 * 1000 * 1000;

void wait_fence(VkDevice device, VkFence fence) {
  VkResult r = vkWaitForFences(device, 1, &fence, VK_TRUE, kFenceTimeoutNs);
  if (r == VK_TIMEOUT) throw VulkanError(r, "GPU did not finish a submission within 60 s");
  VK_CHECK(r);
}

// Fault injection for the hardening tests (docs/hardening.md): CROWDSYNTH_INJECT_DEVICE_LOST=N
// makes the N-th FrameSlot submission of the process (1-based) report VK_ERROR_DEVICE_LOST
// instead of submitting, as vkQueueSubmit does on a lost device, so the tests can show what a user
// sees when a GPU is lost mid-run. Unset, empty, 0 or not a number: off.
uint64_t injected_device_loss_submission() {
  static const uint64_t n = [] {
    const char* v = std::getenv("CROWDSYNTH_INJECT_DEVICE_LOST");
    if (!v || !*v) return uint64_t{0};
    char* end = nullptr;
    const unsigned long long parsed = std::strtoull(v, &end, 10);
    return *end == '\0' ? uint64_t(parsed) : uint64_t{0};
  }();
  return n;
}

VkResult queue_submit(VkQueue queue, const VkSubmitInfo& si, VkFence fence) {
  static std::atomic<uint64_t> submissions{0};
  const uint64_t lost_at = injected_device_loss_submission();
  if (lost_at != 0 && submissions.fetch_add(1) + 1 >= lost_at) {
    // The fence is still signalled (an empty submission), so the clean-up after the error does not
    // wait 60 s for work that never ran; a really lost device returns from such waits at once too.
    vkQueueSubmit(queue, 0, nullptr, fence);
    return VK_ERROR_DEVICE_LOST;
  }
  return vkQueueSubmit(queue, 1, &si, fence);
}
}  // namespace

void submit_one_shot(const Context& ctx, const std::function<void(VkCommandBuffer)>& record) {
  VkDevice device = ctx.device();
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = ctx.command_pool();
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VK_CHECK(vkAllocateCommandBuffers(device, &ai, &cmd));
  Handle<VkCommandBuffer> owner(cmd, [device, pool = ctx.command_pool()](VkCommandBuffer c) {
    vkFreeCommandBuffers(device, pool, 1, &c);
  });
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd, &bi));
  record(cmd);
  VK_CHECK(vkEndCommandBuffer(cmd));

  VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  VkFence fence = VK_NULL_HANDLE;
  VK_CHECK(vkCreateFence(device, &fci, nullptr, &fence));
  Handle<VkFence> fence_owner(fence, [device](VkFence f) { vkDestroyFence(device, f, nullptr); });
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd;
  VK_CHECK(vkQueueSubmit(ctx.queue(), 1, &si, fence));
  wait_fence(device, fence);
}

FrameSlot::FrameSlot(const Context& ctx) : device_(ctx.device()), pool_(ctx.command_pool()) {
  VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
  ai.commandPool = pool_;
  ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
  ai.commandBufferCount = 1;
  VK_CHECK(vkAllocateCommandBuffers(device_, &ai, &cmd_));
  VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
  fci.flags = VK_FENCE_CREATE_SIGNALED_BIT;
  VkFence fence = VK_NULL_HANDLE;
  VK_CHECK(vkCreateFence(device_, &fci, nullptr, &fence));
  VkDevice device = device_;
  fence_ = Handle<VkFence>(fence, [device](VkFence f) { vkDestroyFence(device, f, nullptr); });
}

// A slot's command buffer and fence may be freed only once its last submission has completed;
// after an error (a lost device, a failed frame) the loop may not have waited for it, so the slot
// waits itself. The result is ignored: a lost device returns at once, and nothing can be done
// about an error here anyway.
void FrameSlot::release() noexcept {
  if (fence_ && submitted_) {
    VkFence fence = fence_.get();
    vkWaitForFences(device_, 1, &fence, VK_TRUE, kFenceTimeoutNs);
  }
  if (cmd_) vkFreeCommandBuffers(device_, pool_, 1, &cmd_);
  cmd_ = VK_NULL_HANDLE;
  fence_ = Handle<VkFence>();
}

FrameSlot& FrameSlot::operator=(FrameSlot&& other) noexcept {
  if (this != &other) {
    release();
    device_ = std::exchange(other.device_, VK_NULL_HANDLE);
    pool_ = std::exchange(other.pool_, VK_NULL_HANDLE);
    cmd_ = std::exchange(other.cmd_, VK_NULL_HANDLE);
    fence_ = std::move(other.fence_);
    submitted_ = std::exchange(other.submitted_, false);
  }
  return *this;
}

FrameSlot::~FrameSlot() { release(); }

VkCommandBuffer FrameSlot::begin(const Context& ctx) {
  wait(ctx);
  VkFence fence = fence_.get();
  VK_CHECK(vkResetFences(device_, 1, &fence));
  submitted_ = false;  // the fence is unsignalled until the next submission
  VK_CHECK(vkResetCommandBuffer(cmd_, 0));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(cmd_, &bi));
  return cmd_;
}

void FrameSlot::submit(const Context& ctx) {
  VK_CHECK(vkEndCommandBuffer(cmd_));
  VkSubmitInfo si{VK_STRUCTURE_TYPE_SUBMIT_INFO};
  si.commandBufferCount = 1;
  si.pCommandBuffers = &cmd_;
  const VkResult r = queue_submit(ctx.queue(), si, fence_.get());
  // The fence will signal unless vkQueueSubmit itself failed (an injected loss signals it too).
  submitted_ = r == VK_SUCCESS || injected_device_loss_submission() != 0;
  if (r != VK_SUCCESS) throw_vk_error(r, "vkQueueSubmit(frame slot)", __FILE__, __LINE__);
}

void FrameSlot::wait(const Context&) const { wait_fence(device_, fence_.get()); }

void memory_barrier(VkCommandBuffer cmd, VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                    VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access) {
  VkMemoryBarrier2 b{VK_STRUCTURE_TYPE_MEMORY_BARRIER_2};
  b.srcStageMask = src_stage;
  b.srcAccessMask = src_access;
  b.dstStageMask = dst_stage;
  b.dstAccessMask = dst_access;
  VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  di.memoryBarrierCount = 1;
  di.pMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd, &di);
}

void image_barrier(VkCommandBuffer cmd, VkImage image, VkImageAspectFlags aspect,
                   VkImageLayout old_layout, VkImageLayout new_layout,
                   VkPipelineStageFlags2 src_stage, VkAccessFlags2 src_access,
                   VkPipelineStageFlags2 dst_stage, VkAccessFlags2 dst_access, uint32_t layer_count) {
  VkImageMemoryBarrier2 b{VK_STRUCTURE_TYPE_IMAGE_MEMORY_BARRIER_2};
  b.srcStageMask = src_stage;
  b.srcAccessMask = src_access;
  b.dstStageMask = dst_stage;
  b.dstAccessMask = dst_access;
  b.oldLayout = old_layout;
  b.newLayout = new_layout;
  b.srcQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.dstQueueFamilyIndex = VK_QUEUE_FAMILY_IGNORED;
  b.image = image;
  b.subresourceRange = {aspect, 0, VK_REMAINING_MIP_LEVELS, 0, layer_count};
  VkDependencyInfo di{VK_STRUCTURE_TYPE_DEPENDENCY_INFO};
  di.imageMemoryBarrierCount = 1;
  di.pImageMemoryBarriers = &b;
  vkCmdPipelineBarrier2(cmd, &di);
}

void set_full_viewport(VkCommandBuffer cmd, uint32_t width, uint32_t height) {
  const VkViewport viewport{0.0f, 0.0f, float(width), float(height), 0.0f, 1.0f};
  const VkRect2D scissor{{0, 0}, {width, height}};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);
}

}  // namespace crowdsynth::vk
