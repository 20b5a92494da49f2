#pragma once
// A window's swapchain: the surface, the swapchain and its images, and the per-frame objects of
// presenting with kFramesInFlight frames in flight. Each frame slot has a command buffer, a
// fence and an "image acquired" semaphore; each swapchain image has its own "ready to present"
// semaphore (a present has no fence, so a semaphore may be reused only once its image has been
// acquired again). The swapchain is recreated when presenting reports it out of date or
// suboptimal, or when the window's framebuffer size changes; a zero-sized (minimised) window
// skips frames until it has a size again.
#include <cstdint>
#include <optional>
#include <vector>

#include <vulkan/vulkan.h>

#include "vk/handle.h"

namespace crowdsynth::vk {

class Context;

// One acquired frame: record into `cmd` (begun), leave `image` in PRESENT_SRC_KHR, then present().
// The image starts in VK_IMAGE_LAYOUT_UNDEFINED (its old contents are discarded); its first use
// must be ordered after `Swapchain::kAcquireWaitStage`, the stage the submission waits for the
// acquire semaphore at.
struct SwapchainFrame {
  uint32_t slot = 0;         // frame-in-flight slot, 0 .. kFramesInFlight-1
  uint32_t image_index = 0;
  VkImage image = VK_NULL_HANDLE;
  VkCommandBuffer cmd = VK_NULL_HANDLE;
  VkExtent2D extent{};
};

struct SwapchainDesc {
  bool vsync = false;  // FIFO; otherwise MAILBOX, else IMMEDIATE, else FIFO
};

class Swapchain {
 public:
  static constexpr uint32_t kFramesInFlight = 2;
  // Transfer commands (blits, copies) write the swapchain images, so the acquire semaphore is
  // waited for before any transfer.
  static constexpr VkPipelineStageFlags2 kAcquireWaitStage = VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT;

  // Takes ownership of `surface` (created from ctx.instance(); destroyed with the swapchain).
  // `framebuffer` is the window's size in pixels. Throws std::runtime_error when the context's
  // queue cannot present to the surface, or the surface offers no 8-bit colour format or no
  // transfer-destination usage; VulkanError for failed calls.
  Swapchain(const Context& ctx, VkSurfaceKHR surface, VkExtent2D framebuffer, const SwapchainDesc& desc = {});
  ~Swapchain();
  Swapchain(const Swapchain&) = delete;
  Swapchain& operator=(const Swapchain&) = delete;

  // Waits until the slot of the next frame is free and acquires an image. Returns nullopt when
  // there is nothing to draw to this time: the window is minimised (zero size) or the swapchain
  // was out of date and has been recreated (call again next frame).
  std::optional<SwapchainFrame> acquire(VkExtent2D framebuffer);
  // Ends the frame's command buffer, submits it (waiting for the acquire semaphore at
  // kAcquireWaitStage, signalling the image's present semaphore and the slot's fence) and presents.
  // An out-of-date or suboptimal result recreates the swapchain before the next acquire.
  void present(const SwapchainFrame& frame);
  // Waits until the last submission of `slot` completed.
  void wait(uint32_t slot) const;

  VkFormat format() const { return format_.format; }
  // The images' byte order is B, G, R, A (else R, G, B, A).
  bool bgra() const;
  VkExtent2D extent() const { return extent_; }
  uint32_t image_count() const { return uint32_t(images_.size()); }
  VkPresentModeKHR present_mode() const { return present_mode_; }
  // The images can be copied from (TRANSFER_SRC usage), which screenshots need.
  bool readable() const { return readable_; }
  // How often the swapchain was created (1 after construction).
  uint64_t generation() const { return generation_; }

 private:
  struct Slot {
    VkCommandBuffer cmd = VK_NULL_HANDLE;
    Handle<VkFence> fence;
    Handle<VkSemaphore> acquired;
  };
  void create(VkExtent2D framebuffer);
  void release() noexcept;

  const Context& ctx_;
  VkSurfaceKHR surface_ = VK_NULL_HANDLE;
  VkSwapchainKHR swapchain_ = VK_NULL_HANDLE;
  VkSurfaceFormatKHR format_{};
  VkPresentModeKHR present_mode_ = VK_PRESENT_MODE_FIFO_KHR;
  VkExtent2D extent_{};
  SwapchainDesc desc_;
  std::vector<VkImage> images_;
  std::vector<Handle<VkSemaphore>> ready_;  // per image; grows, never shrinks
  std::vector<Slot> slots_;
  uint32_t next_slot_ = 0;
  bool readable_ = false;
  bool stale_ = false;  // recreate before the next acquire
  uint64_t generation_ = 0;
};

}  // namespace crowdsynth::vk
