#include "app/viewer/view_present.h"

#include <algorithm>
#include <cstring>

#include "vk/commands.h"
#include "vk/context.h"

namespace crowdsynth {

ViewPresenter::ViewPresenter(const vk::Context& ctx) : ctx_(ctx) {}

void ViewPresenter::resize(VkExtent2D extent) {
  extent_ = extent;
  band_ = TextBand(extent.width, kTextScale);
  band_staging_.clear();
  for (uint32_t i = 0; i < vk::Swapchain::kFramesInFlight; ++i)
    band_staging_.emplace_back(ctx_, kTextLines * band_.byte_size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                               vk::MemoryUse::Upload, "view text band");
  shot_pitch_ = extent.width * 4;
  shot_ = vk::Buffer(ctx_, VkDeviceSize(shot_pitch_) * extent.height, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                     vk::MemoryUse::Readback, "view screenshot");
}

void ViewPresenter::record(const vk::SwapchainFrame& frame, bool bgra, VkImage source, uint32_t width,
                           uint32_t height, std::string_view top, std::string_view bottom, bool screenshot) {
  if (frame.extent.width != extent_.width || frame.extent.height != extent_.height) {
    ctx_.wait_idle();  // the staging buffers may be in use by frames in flight
    resize(frame.extent);
  }
  VkCommandBuffer cmd = frame.cmd;
  // The image's first use waits for the acquire semaphore (signalled at kAcquireWaitStage).
  vk::image_barrier(cmd, frame.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                    VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, vk::Swapchain::kAcquireWaitStage, 0,
                    VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  VkImageBlit blit{};
  blit.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  blit.srcOffsets[1] = {int32_t(width), int32_t(height), 1};
  blit.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  blit.dstOffsets[1] = {int32_t(frame.extent.width), int32_t(frame.extent.height), 1};
  vkCmdBlitImage(cmd, source, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, frame.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                 1, &blit, VK_FILTER_LINEAR);

  // The text band: both lines rasterized into this slot's staging buffer, one band below the
  // other (its last reader, the slot's previous frame, has completed: the swapchain waited for
  // the slot's fence).
  const vk::Buffer& staging = band_staging_[frame.slot];
  band_.draw(top, std::span<uint8_t>(staging.mapped_as<uint8_t>(), band_.byte_size()));
  band_.draw(bottom, std::span<uint8_t>(staging.mapped_as<uint8_t>() + band_.byte_size(), band_.byte_size()));
  const uint32_t band_height = std::min(kTextLines * band_.height(), frame.extent.height);
  vk::image_barrier(cmd, frame.image, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL,
                    VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, VK_PIPELINE_STAGE_2_BLIT_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                    VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  VkBufferImageCopy band{};
  band.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  band.imageExtent = {frame.extent.width, band_height, 1};
  vkCmdCopyBufferToImage(cmd, staging.get(), frame.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &band);

  VkImageLayout layout = VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL;
  if (screenshot) {
    vk::image_barrier(cmd, frame.image, VK_IMAGE_ASPECT_COLOR_BIT, layout, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL,
                      VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                      VK_ACCESS_2_TRANSFER_READ_BIT);
    layout = VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL;
    VkBufferImageCopy copy{};
    copy.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
    copy.imageExtent = {frame.extent.width, frame.extent.height, 1};
    vkCmdCopyImageToBuffer(cmd, frame.image, layout, shot_.get(), 1, &copy);
    vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                       VK_ACCESS_2_HOST_READ_BIT);
    shot_extent_ = frame.extent;
    shot_bgra_ = bgra;
  }
  // Presenting needs no access of its own: the submission's semaphore signal orders it.
  vk::image_barrier(cmd, frame.image, VK_IMAGE_ASPECT_COLOR_BIT, layout, VK_IMAGE_LAYOUT_PRESENT_SRC_KHR,
                    VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                    screenshot ? VK_ACCESS_2_NONE : VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_NONE,
                    VK_ACCESS_2_NONE);
}

std::vector<uint8_t> ViewPresenter::read_screenshot(uint32_t& width, uint32_t& height) const {
  width = shot_extent_.width;
  height = shot_extent_.height;
  std::vector<uint8_t> rgba(size_t(width) * height * 4);
  if (rgba.empty()) return rgba;
  shot_.invalidate(ctx_);
  const auto* src = shot_.mapped_as<const uint8_t>();
  for (uint32_t y = 0; y < height; ++y) std::memcpy(rgba.data() + size_t(y) * width * 4, src + size_t(y) * shot_pitch_, size_t(width) * 4);
  if (shot_bgra_)
    for (size_t i = 0; i < rgba.size(); i += 4) std::swap(rgba[i], rgba[i + 2]);
  for (size_t i = 3; i < rgba.size(); i += 4) rgba[i] = 255;  // the window is opaque
  return rgba;
}

}  // namespace crowdsynth
