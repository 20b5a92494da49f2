#include "vk/buffer_download.h"

#include "vk/buffer.h"
#include "vk/commands.h"

namespace crowdsynth::vk {

std::vector<uint8_t> download(const Context& ctx, VkBuffer buffer, VkDeviceSize offset,
                              VkDeviceSize bytes) {
  std::vector<uint8_t> out(bytes);
  if (bytes == 0) return out;
  Buffer staging(ctx, bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, MemoryUse::Readback, "download");
  submit_one_shot(ctx, [&](VkCommandBuffer cmd) {
    memory_barrier(cmd, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT, VK_ACCESS_2_MEMORY_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_READ_BIT);
    const VkBufferCopy region{offset, 0, bytes};
    vkCmdCopyBuffer(cmd, buffer, staging.get(), 1, &region);
    memory_barrier(cmd, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                   VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  });
  staging.invalidate(ctx);
  std::memcpy(out.data(), staging.mapped(), bytes);
  return out;
}

}  // namespace crowdsynth::vk
