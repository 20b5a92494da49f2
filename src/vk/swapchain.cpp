#include "vk/swapchain.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "vk/check.h"
#include "vk/context.h"

namespace crowdsynth::vk {
namespace {

// Same bound as FrameSlot's fence waits (vk/commands.cpp): far above any frame we submit.
constexpr uint64_t kFenceTimeoutNs = 60ull * 1000 * 1000 * 1000;

Handle<VkSemaphore> make_semaphore(VkDevice device) {
  VkSemaphoreCreateInfo ci{VK_STRUCTURE_TYPE_SEMAPHORE_CREATE_INFO};
  VkSemaphore s = VK_NULL_HANDLE;
  VK_CHECK(vkCreateSemaphore(device, &ci, nullptr, &s));
  return Handle<VkSemaphore>(s, [device](VkSemaphore x) { vkDestroySemaphore(device, x, nullptr); });
}

// An 8-bit sRGB format when offered (the offscreen image is sRGB, so a blit keeps its bytes),
// else 8-bit UNORM.
VkSurfaceFormatKHR pick_format(VkPhysicalDevice pd, VkSurfaceKHR surface) {
  uint32_t count = 0;
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, surface, &count, nullptr));
  std::vector<VkSurfaceFormatKHR> formats(count);
  VK_CHECK(vkGetPhysicalDeviceSurfaceFormatsKHR(pd, surface, &count, formats.data()));
  for (VkFormat want : {VK_FORMAT_B8G8R8A8_SRGB, VK_FORMAT_R8G8B8A8_SRGB, VK_FORMAT_B8G8R8A8_UNORM,
                        VK_FORMAT_R8G8B8A8_UNORM})
    for (const VkSurfaceFormatKHR& f : formats)
      if (f.format == want && f.colorSpace == VK_COLOR_SPACE_SRGB_NONLINEAR_KHR) return f;
  throw std::runtime_error("the window surface offers no 8-bit RGBA/BGRA colour format");
}

VkPresentModeKHR pick_present_mode(VkPhysicalDevice pd, VkSurfaceKHR surface, bool vsync) {
  if (vsync) return VK_PRESENT_MODE_FIFO_KHR;  // always supported
  uint32_t count = 0;
  VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(pd, surface, &count, nullptr));
  std::vector<VkPresentModeKHR> modes(count);
  VK_CHECK(vkGetPhysicalDeviceSurfacePresentModesKHR(pd, surface, &count, modes.data()));
  for (VkPresentModeKHR want : {VK_PRESENT_MODE_MAILBOX_KHR, VK_PRESENT_MODE_IMMEDIATE_KHR})
    if (std::find(modes.begin(), modes.end(), want) != modes.end()) return want;
  return VK_PRESENT_MODE_FIFO_KHR;
}

}  // namespace

Swapchain::Swapchain(const Context& ctx, VkSurfaceKHR surface, VkExtent2D framebuffer, const SwapchainDesc& desc)
    : ctx_(ctx), surface_(surface), desc_(desc) {
  try {
    VkBool32 supported = VK_FALSE;
    VK_CHECK(vkGetPhysicalDeviceSurfaceSupportKHR(ctx.physical_device(), ctx.queue_family(), surface_, &supported));
    if (!supported)
      throw std::runtime_error("the Vulkan device '" + ctx.info().name + "' cannot present to this window");
    format_ = pick_format(ctx.physical_device(), surface_);
    present_mode_ = pick_present_mode(ctx.physical_device(), surface_, desc.vsync);
    VkDevice device = ctx.device();
    for (uint32_t i = 0; i < kFramesInFlight; ++i) {
      Slot s;
      VkCommandBufferAllocateInfo ai{VK_STRUCTURE_TYPE_COMMAND_BUFFER_ALLOCATE_INFO};
      ai.commandPool = ctx.command_pool();
      ai.level = VK_COMMAND_BUFFER_LEVEL_PRIMARY;
      ai.commandBufferCount = 1;
      VK_CHECK(vkAllocateCommandBuffers(device, &ai, &s.cmd));
      slots_.push_back(std::move(s));  // owned from here on (freed in the destructor)
      VkFenceCreateInfo fci{VK_STRUCTURE_TYPE_FENCE_CREATE_INFO};
      fci.flags = VK_FENCE_CREATE_SIGNALED_BIT;
      VkFence fence = VK_NULL_HANDLE;
      VK_CHECK(vkCreateFence(device, &fci, nullptr, &fence));
      slots_.back().fence = Handle<VkFence>(fence, [device](VkFence f) { vkDestroyFence(device, f, nullptr); });
      slots_.back().acquired = make_semaphore(device);
    }
    create(framebuffer);
  } catch (...) {
    release();
    throw;
  }
}

Swapchain::~Swapchain() { release(); }

void Swapchain::release() noexcept {
  if (!surface_) return;
  VkDevice device = ctx_.device();
  vkDeviceWaitIdle(device);
  for (Slot& s : slots_)
    if (s.cmd) vkFreeCommandBuffers(device, ctx_.command_pool(), 1, &s.cmd);
  slots_.clear();
  ready_.clear();
  if (swapchain_) vkDestroySwapchainKHR(device, swapchain_, nullptr);
  swapchain_ = VK_NULL_HANDLE;
  vkDestroySurfaceKHR(ctx_.instance(), surface_, nullptr);
  surface_ = VK_NULL_HANDLE;
}

bool Swapchain::bgra() const {
  return format_.format == VK_FORMAT_B8G8R8A8_SRGB || format_.format == VK_FORMAT_B8G8R8A8_UNORM;
}

void Swapchain::create(VkExtent2D framebuffer) {
  VkDevice device = ctx_.device();
  VkSurfaceCapabilitiesKHR caps{};
  VK_CHECK(vkGetPhysicalDeviceSurfaceCapabilitiesKHR(ctx_.physical_device(), surface_, &caps));
  VkExtent2D extent = caps.currentExtent;
  if (extent.width == UINT32_MAX) {  // the surface takes the swapchain's size
    extent.width = std::clamp(framebuffer.width, caps.minImageExtent.width, caps.maxImageExtent.width);
    extent.height = std::clamp(framebuffer.height, caps.minImageExtent.height, caps.maxImageExtent.height);
  }
  if (extent.width == 0 || extent.height == 0) {  // minimised: nothing to create yet
    stale_ = true;
    return;
  }
  const VkImageUsageFlags need = VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  if ((caps.supportedUsageFlags & need) != need)
    throw std::runtime_error("the window surface does not allow transfer writes to its images");
  uint32_t images = caps.minImageCount + 1;
  if (caps.maxImageCount > 0) images = std::min(images, caps.maxImageCount);
  VkCompositeAlphaFlagBitsKHR alpha = VK_COMPOSITE_ALPHA_OPAQUE_BIT_KHR;
  if (!(caps.supportedCompositeAlpha & alpha))
    alpha = VkCompositeAlphaFlagBitsKHR(caps.supportedCompositeAlpha & -caps.supportedCompositeAlpha);

  VkSwapchainCreateInfoKHR ci{VK_STRUCTURE_TYPE_SWAPCHAIN_CREATE_INFO_KHR};
  ci.surface = surface_;
  ci.minImageCount = images;
  ci.imageFormat = format_.format;
  ci.imageColorSpace = format_.colorSpace;
  ci.imageExtent = extent;
  ci.imageArrayLayers = 1;
  // Screenshots copy from the images when the surface allows it.
  readable_ = (caps.supportedUsageFlags & VK_IMAGE_USAGE_TRANSFER_SRC_BIT) != 0;
  ci.imageUsage = need | (readable_ ? VK_IMAGE_USAGE_TRANSFER_SRC_BIT : 0);
  ci.imageSharingMode = VK_SHARING_MODE_EXCLUSIVE;
  ci.preTransform = (caps.supportedTransforms & VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR)
                        ? VK_SURFACE_TRANSFORM_IDENTITY_BIT_KHR
                        : caps.currentTransform;
  ci.compositeAlpha = alpha;
  ci.presentMode = present_mode_;
  ci.clipped = VK_TRUE;
  ci.oldSwapchain = swapchain_;
  VkSwapchainKHR created = VK_NULL_HANDLE;
  VK_CHECK(vkCreateSwapchainKHR(device, &ci, nullptr, &created));
  if (swapchain_) vkDestroySwapchainKHR(device, swapchain_, nullptr);
  swapchain_ = created;
  extent_ = extent;
  uint32_t count = 0;
  VK_CHECK(vkGetSwapchainImagesKHR(device, swapchain_, &count, nullptr));
  images_.resize(count);
  VK_CHECK(vkGetSwapchainImagesKHR(device, swapchain_, &count, images_.data()));
  while (ready_.size() < count) ready_.push_back(make_semaphore(device));
  stale_ = false;
  ++generation_;
}

std::optional<SwapchainFrame> Swapchain::acquire(VkExtent2D framebuffer) {
  VkDevice device = ctx_.device();
  if (stale_ || (swapchain_ && (framebuffer.width != extent_.width || framebuffer.height != extent_.height))) {
    if (framebuffer.width == 0 || framebuffer.height == 0) return std::nullopt;
    VK_CHECK(vkDeviceWaitIdle(device));  // no frame in flight uses the old images
    create(framebuffer);
    if (stale_) return std::nullopt;
  }
  Slot& slot = slots_[next_slot_];
  VkFence fence = slot.fence.get();
  const VkResult waited = vkWaitForFences(device, 1, &fence, VK_TRUE, kFenceTimeoutNs);
  if (waited == VK_TIMEOUT) throw VulkanError(waited, "GPU did not finish a frame within 60 s");
  VK_CHECK(waited);
  uint32_t index = 0;
  const VkResult r = vkAcquireNextImageKHR(device, swapchain_, kFenceTimeoutNs, slot.acquired.get(), VK_NULL_HANDLE, &index);
  if (r == VK_ERROR_OUT_OF_DATE_KHR) {
    stale_ = true;  // the semaphore was not signalled: nothing to undo
    return std::nullopt;
  }
  if (r == VK_SUBOPTIMAL_KHR) stale_ = true;  // acquired (semaphore pending): draw, then recreate
  else if (r == VK_TIMEOUT || r == VK_NOT_READY) throw VulkanError(r, "no swapchain image became available within 60 s");
  else VK_CHECK(r);
  VK_CHECK(vkResetFences(device, 1, &fence));
  VK_CHECK(vkResetCommandBuffer(slot.cmd, 0));
  VkCommandBufferBeginInfo bi{VK_STRUCTURE_TYPE_COMMAND_BUFFER_BEGIN_INFO};
  bi.flags = VK_COMMAND_BUFFER_USAGE_ONE_TIME_SUBMIT_BIT;
  VK_CHECK(vkBeginCommandBuffer(slot.cmd, &bi));
  SwapchainFrame f{next_slot_, index, images_[index], slot.cmd, extent_};
  next_slot_ = (next_slot_ + 1) % kFramesInFlight;
  return f;
}

void Swapchain::present(const SwapchainFrame& frame) {
  Slot& slot = slots_[frame.slot];
  VK_CHECK(vkEndCommandBuffer(frame.cmd));
  VkSemaphoreSubmitInfo wait{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  wait.semaphore = slot.acquired.get();
  wait.stageMask = kAcquireWaitStage;
  VkSemaphoreSubmitInfo signal{VK_STRUCTURE_TYPE_SEMAPHORE_SUBMIT_INFO};
  signal.semaphore = ready_[frame.image_index].get();
  signal.stageMask = VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT;
  VkCommandBufferSubmitInfo cb{VK_STRUCTURE_TYPE_COMMAND_BUFFER_SUBMIT_INFO};
  cb.commandBuffer = frame.cmd;
  VkSubmitInfo2 si{VK_STRUCTURE_TYPE_SUBMIT_INFO_2};
  si.waitSemaphoreInfoCount = 1;
  si.pWaitSemaphoreInfos = &wait;
  si.commandBufferInfoCount = 1;
  si.pCommandBufferInfos = &cb;
  si.signalSemaphoreInfoCount = 1;
  si.pSignalSemaphoreInfos = &signal;
  VK_CHECK(vkQueueSubmit2(ctx_.queue(), 1, &si, slot.fence.get()));

  VkSemaphore ready = ready_[frame.image_index].get();
  VkPresentInfoKHR pi{VK_STRUCTURE_TYPE_PRESENT_INFO_KHR};
  pi.waitSemaphoreCount = 1;
  pi.pWaitSemaphores = &ready;
  pi.swapchainCount = 1;
  pi.pSwapchains = &swapchain_;
  pi.pImageIndices = &frame.image_index;
  const VkResult r = vkQueuePresentKHR(ctx_.queue(), &pi);
  if (r == VK_ERROR_OUT_OF_DATE_KHR || r == VK_SUBOPTIMAL_KHR)
    stale_ = true;
  else
    VK_CHECK(r);
}

void Swapchain::wait(uint32_t slot) const {
  VkFence fence = slots_.at(slot).fence.get();
  const VkResult r = vkWaitForFences(ctx_.device(), 1, &fence, VK_TRUE, kFenceTimeoutNs);
  if (r == VK_TIMEOUT) throw VulkanError(r, "GPU did not finish a frame within 60 s");
  VK_CHECK(r);
}

}  // namespace crowdsynth::vk
