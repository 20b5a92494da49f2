#pragma once
// A 2D image (optionally multisampled or layered) with its memory and one view.
#include <cstdint>

#include <vulkan/vulkan.h>

#include "vk/handle.h"

namespace crowdsynth::vk {

class Context;

struct ImageDesc {
  uint32_t width = 1;
  uint32_t height = 1;
  uint32_t layers = 1;  // > 1 gives a 2D-array view
  VkFormat format = VK_FORMAT_R8G8B8A8_SRGB;
  VkImageUsageFlags usage = 0;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
  const char* debug_name = nullptr;
};

class Image {
 public:
  Image() = default;
  // Device-local, optimal tiling. Throws VulkanError when the format/usage is unsupported or
  // memory runs out.
  Image(const Context& ctx, const ImageDesc& desc);

  VkImage get() const { return image_.get(); }
  VkImageView view() const { return view_.get(); }
  const ImageDesc& desc() const { return desc_; }

 private:
  ImageDesc desc_;
  Handle<VkImage> image_;
  Handle<VkDeviceMemory> memory_;
  Handle<VkImageView> view_;
};

}  // namespace crowdsynth::vk
