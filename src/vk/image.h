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
  uint32_t layers = 1;  // > 1 (or array_view) gives a 2D-array view
  VkFormat format = VK_FORMAT_R8G8B8A8_SRGB;
  VkImageUsageFlags usage = 0;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  VkImageAspectFlags aspect = VK_IMAGE_ASPECT_COLOR_BIT;
  const char* debug_name = nullptr;
  bool array_view = false;  // a 2D-array view even for one layer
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

// Fills every layer of a single-sample colour image from tightly packed texels (layer after
// layer, row-major) through a staging buffer and leaves it in SHADER_READ_ONLY_OPTIMAL for
// compute and fragment shaders. The image needs TRANSFER_DST usage; waits for completion.
void upload_image(const Context& ctx, const Image& image, const void* texels, VkDeviceSize bytes);

// A sampler without mipmaps or anisotropy.
Handle<VkSampler> create_sampler(const Context& ctx, VkFilter filter, VkSamplerAddressMode address_mode);

}  // namespace crowdsynth::vk
