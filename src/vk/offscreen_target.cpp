#include "vk/offscreen_target.h"

#include <algorithm>
#include <cstring>
#include <stdexcept>

#include "vk/commands.h"
#include "vk/context.h"

namespace crowdsynth::vk {
namespace {
// Stages/accesses of the previous frame's last use of each image (copy, blit or attachment
// writes), which the next frame's layout transition must wait for.
constexpr VkPipelineStageFlags2 kColorStages =
    VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT | VK_PIPELINE_STAGE_2_COPY_BIT | VK_PIPELINE_STAGE_2_BLIT_BIT;
constexpr VkPipelineStageFlags2 kDepthStages =
    VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
}  // namespace

OffscreenTarget::OffscreenTarget(const Context& ctx, const OffscreenTargetDesc& desc) : desc_(desc) {
  if (desc.width == 0 || desc.height == 0 || desc.width > 16384 || desc.height > 16384)
    throw std::invalid_argument("render target size must be between 1x1 and 16384x16384");
  const VkSampleCountFlags supported = ctx.properties().limits.framebufferColorSampleCounts &
                                       ctx.properties().limits.framebufferDepthSampleCounts;
  if (!(supported & desc.samples))
    throw std::invalid_argument("the device does not support " + std::to_string(desc.samples) +
                                "x MSAA for colour and depth");
  const bool msaa = desc.samples != VK_SAMPLE_COUNT_1_BIT;
  ImageDesc color{desc.width, desc.height, 1, desc.color_format,
                  VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT |
                      (msaa ? VkImageUsageFlags(VK_IMAGE_USAGE_TRANSIENT_ATTACHMENT_BIT)
                            : VkImageUsageFlags(VK_IMAGE_USAGE_TRANSFER_SRC_BIT)),
                  desc.samples, VK_IMAGE_ASPECT_COLOR_BIT, "offscreen colour"};
  color_ = Image(ctx, color);
  if (msaa) {
    ImageDesc resolve = color;
    resolve.samples = VK_SAMPLE_COUNT_1_BIT;
    resolve.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
    resolve.debug_name = "offscreen resolve";
    resolve_ = Image(ctx, resolve);
  }
  ImageDesc depth{desc.width, desc.height, 1, desc.depth_format,
                  VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT, desc.samples, VK_IMAGE_ASPECT_DEPTH_BIT,
                  "offscreen depth"};
  depth_ = Image(ctx, depth);

  const uint32_t alignment =
      std::max<uint32_t>(256, static_cast<uint32_t>(ctx.properties().limits.optimalBufferCopyRowPitchAlignment));
  row_pitch_ = (desc.width * 4 + alignment - 1) / alignment * alignment;
  for (uint32_t i = 0; i < desc.readback_slots; ++i)
    readback_.emplace_back(ctx, VkDeviceSize(row_pitch_) * desc.height, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                           MemoryUse::Readback, "readback");
}

void OffscreenTarget::begin_rendering(VkCommandBuffer cmd, const float clear_rgba[4]) {
  const bool msaa = desc_.samples != VK_SAMPLE_COUNT_1_BIT;
  image_barrier(cmd, color_.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, kColorStages,
                VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_TRANSFER_READ_BIT,
                VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT);
  if (msaa)
    image_barrier(cmd, resolve_.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                  VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, kColorStages,
                  VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_TRANSFER_READ_BIT,
                  VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                  VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT);
  image_barrier(cmd, depth_.get(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, kDepthStages,
                VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, kDepthStages,
                VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);

  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageView = color_.view();
  color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  color.storeOp = msaa ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
  std::memcpy(color.clearValue.color.float32, clear_rgba, 4 * sizeof(float));
  if (msaa) {
    color.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
    color.resolveImageView = resolve_.view();
    color.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  }
  VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  depth.imageView = depth_.view();
  depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  depth.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  depth.clearValue.depthStencil = {1.0f, 0};

  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {desc_.width, desc_.height}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &color;
  ri.pDepthAttachment = &depth;
  vkCmdBeginRendering(cmd, &ri);

  set_full_viewport(cmd, desc_.width, desc_.height);
}

void OffscreenTarget::end_rendering(VkCommandBuffer cmd) { vkCmdEndRendering(cmd); }

void OffscreenTarget::record_readback(VkCommandBuffer cmd, uint32_t slot) {
  VkImage src = desc_.samples != VK_SAMPLE_COUNT_1_BIT ? resolve_.get() : color_.get();
  image_barrier(cmd, src, VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COPY_BIT,
                VK_ACCESS_2_TRANSFER_READ_BIT);
  VkBufferImageCopy region{};
  region.bufferOffset = 0;
  region.bufferRowLength = row_pitch_ / 4;
  region.bufferImageHeight = desc_.height;
  region.imageSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.imageExtent = {desc_.width, desc_.height, 1};
  vkCmdCopyImageToBuffer(cmd, src, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, readback_.at(slot).get(), 1, &region);
  memory_barrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                 VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
}

void OffscreenTarget::record_transfer_source(VkCommandBuffer cmd) {
  image_barrier(cmd, resolved_image(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL,
                VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT,
                VK_ACCESS_2_TRANSFER_READ_BIT);
}

void OffscreenTarget::read_pixels(const Context& ctx, uint32_t slot, std::span<uint8_t> out) const {
  const size_t row = size_t(desc_.width) * 4;
  if (out.size() < row * desc_.height) throw std::invalid_argument("read_pixels: output too small");
  const Buffer& buffer = readback_.at(slot);
  buffer.invalidate(ctx);
  const auto* src = buffer.mapped_as<const uint8_t>();
  for (uint32_t y = 0; y < desc_.height; ++y)
    std::memcpy(out.data() + y * row, src + size_t(y) * row_pitch_, row);
}

}  // namespace crowdsynth::vk
