#include "render/cull_lists.h"

namespace crowdsynth {

CullLists::CullLists(const vk::Context& ctx, uint32_t lists, uint32_t characters, bool pooling,
                     const std::string& name) {
  const VkBufferUsageFlags indirect = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                                      VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
  const VkBufferUsageFlags list = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;
  const VkDeviceSize pooled_entries = pooling ? VkDeviceSize(lists) * characters : 1;
  draws = vk::Buffer(ctx, lists * sizeof(gpu::DrawIndexedCommand), indirect, vk::MemoryUse::DeviceLocal,
                     (name + " indirect draws").c_str());
  visible = vk::Buffer(ctx, VkDeviceSize(lists) * characters * sizeof(uint32_t), list, vk::MemoryUse::DeviceLocal,
                       (name + " visible lists").c_str());
  pooled_draws = vk::Buffer(ctx, lists * sizeof(gpu::DrawIndexedCommand), indirect, vk::MemoryUse::DeviceLocal,
                            (name + " pooled draws").c_str());
  pooled = vk::Buffer(ctx, pooled_entries * sizeof(gpu::PooledInstance), list, vk::MemoryUse::DeviceLocal,
                      (name + " pooled lists").c_str());
}

void CullLists::record_reset(VkCommandBuffer cmd, std::span<const gpu::DrawIndexedCommand> draw_template,
                             std::span<const gpu::DrawIndexedCommand> pooled_template) const {
  vkCmdUpdateBuffer(cmd, draws.get(), 0, draw_template.size_bytes(), draw_template.data());
  if (!pooled_template.empty())
    vkCmdUpdateBuffer(cmd, pooled_draws.get(), 0, pooled_template.size_bytes(), pooled_template.data());
}

}  // namespace crowdsynth
