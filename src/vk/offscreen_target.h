#pragma once
// Offscreen colour + depth render target (optionally multisampled, resolved to a single-sample
// image) with a ring of host-visible readback buffers. Readback copies use a row pitch aligned
// to the device's optimal copy alignment (at least 256 bytes), and read_pixels() removes the
// padding, so any width works.
#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>

#include "vk/buffer.h"
#include "vk/image.h"

namespace crowdsynth::vk {

class Context;

struct OffscreenTargetDesc {
  uint32_t width = 1280;
  uint32_t height = 720;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  VkFormat color_format = VK_FORMAT_R8G8B8A8_SRGB;  // PNG bytes come out as stored
  VkFormat depth_format = VK_FORMAT_D32_SFLOAT;
  uint32_t readback_slots = 2;                      // frames whose pixels can be in flight
};

class OffscreenTarget {
 public:
  OffscreenTarget(const Context& ctx, const OffscreenTargetDesc& desc);

  // Transitions the attachments and begins dynamic rendering with a clear; sets viewport and
  // scissor to the whole target.
  void begin_rendering(VkCommandBuffer cmd, const float clear_rgba[4]);
  void end_rendering(VkCommandBuffer cmd);
  // Records a copy of the (resolved) colour image into readback slot `slot`, with the barrier
  // that makes it visible to the host once the submission's fence signals.
  void record_readback(VkCommandBuffer cmd, uint32_t slot);
  // Instead of record_readback (a viewer that copies the image itself): transitions the
  // (resolved) colour image to TRANSFER_SRC_OPTIMAL, its attachment writes visible to every
  // transfer command recorded or submitted after it (copies and blits). The next frame's
  // begin_rendering waits for such copy and blit reads.
  void record_transfer_source(VkCommandBuffer cmd);
  // Tightly packed RGBA8 rows (width * 4 bytes each) from slot `slot`; `out` must hold
  // width * height * 4 bytes. Call only after the submission that recorded the copy completed.
  void read_pixels(const Context& ctx, uint32_t slot, std::span<uint8_t> out) const;

  const OffscreenTargetDesc& desc() const { return desc_; }
  uint32_t row_pitch() const { return row_pitch_; }
  VkImage color_image() const { return color_.get(); }
  // The single-sample image a frame ends in: the resolve target with MSAA, else the colour image.
  VkImage resolved_image() const { return desc_.samples != VK_SAMPLE_COUNT_1_BIT ? resolve_.get() : color_.get(); }

 private:
  OffscreenTargetDesc desc_;
  Image color_;    // rendered into (multisampled when samples > 1)
  Image resolve_;  // single-sample resolve target when samples > 1
  Image depth_;
  std::vector<Buffer> readback_;
  uint32_t row_pitch_ = 0;
};

}  // namespace crowdsynth::vk
