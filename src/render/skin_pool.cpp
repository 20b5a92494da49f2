#include "render/skin_pool.h"

#include <algorithm>
#include <limits>
#include <vector>

#include "vk/commands.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace crowdsynth {

static_assert(sizeof(gpu::SkinCounters) == 16 && sizeof(gpu::SkinJob) == 16 && sizeof(gpu::SkinPush) == 16);

uint32_t SkinPool::capacity_for(const vk::Context& ctx, std::span<const gpu::ListInfo> lists, uint32_t characters,
                                uint32_t requested, uint32_t default_vertices) {
  // A character asks for its level's vertices in the view and, one level coarser, in the sun's
  // shadow map; jobs are bounded by capacity / the smallest level.
  uint64_t per_character = 0, smallest = std::numeric_limits<uint32_t>::max();
  for (size_t m = 0; m + gpu::kLodLevels <= lists.size(); m += gpu::kLodLevels) {
    const gpu::ListInfo* l = &lists[m];
    per_character = std::max<uint64_t>(per_character, uint64_t(l[0].vertex_count) + l[1].vertex_count);
    for (uint32_t k = 0; k < gpu::kLodLevels; ++k) smallest = std::min<uint64_t>(smallest, l[k].vertex_count);
  }
  uint64_t capacity = requested ? requested : std::min<uint64_t>(per_character * characters, default_vertices);
  capacity = std::min(capacity, uint64_t(gpu::kMaxSkinJobs) * std::max<uint64_t>(smallest, 1));
  capacity = std::min<uint64_t>(capacity, ctx.info().max_storage_buffer_range / (gpu::kSkinnedFloats * sizeof(float)));
  return static_cast<uint32_t>(capacity);
}

SkinPool::SkinPool(const vk::Context& ctx, uint32_t capacity, uint32_t characters, VkBuffer vertices,
                   VkBuffer lists, VkBuffer skins, uint32_t influences, int joint_count)
    : capacity_(capacity), joint_count_(static_cast<uint32_t>(joint_count)) {
  const bool pooling = capacity_ > 0;
  const VkDeviceSize jobs = pooling ? std::min<VkDeviceSize>(gpu::kMaxSkinJobs, 2 * VkDeviceSize(characters)) : 1;
  pool_ = vk::Buffer(ctx, std::max<VkDeviceSize>(capacity_, 1) * gpu::kSkinnedFloats * sizeof(float),
                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUse::DeviceLocal,
                     "skinned-vertex pool");
  jobs_ = vk::Buffer(ctx, jobs * sizeof(gpu::SkinJob), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                     vk::MemoryUse::DeviceLocal, "skin jobs");
  counters_ = vk::Buffer(ctx, sizeof(gpu::SkinCounters),
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                             VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                         vk::MemoryUse::DeviceLocal, "skin counters");
  if (!pooling) return;
  const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
  const std::vector<vk::DescriptorBinding> bindings = {
      {gpu::kSkinBindingVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kSkinBindingSkins, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kSkinBindingJobs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kSkinBindingListInfo, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kSkinBindingPool, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kSkinBindingCounters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs}};
  layout_ = vk::create_descriptor_set_layout(ctx, bindings);
  descriptor_pool_ = vk::create_descriptor_pool(ctx, bindings, 1);
  set_ = vk::allocate_descriptor_set(ctx, descriptor_pool_, layout_);
  vk::write_descriptors(ctx, set_,
                        {{gpu::kSkinBindingVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vertices},
                         {gpu::kSkinBindingSkins, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, skins},
                         {gpu::kSkinBindingJobs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, jobs_.get()},
                         {gpu::kSkinBindingListInfo, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, lists},
                         {gpu::kSkinBindingPool, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pool_.get()},
                         {gpu::kSkinBindingCounters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, counters_.get()}});
  pipeline_layout_ = vk::create_pipeline_layout(ctx, {layout_.get()}, sizeof(gpu::SkinPush), cs);
  pipeline_ = vk::create_compute_pipeline(ctx, "anim_skin.comp", pipeline_layout_, {{0, influences}});
}

void SkinPool::record_reset(VkCommandBuffer cmd) const {
  if (capacity_ == 0) return;
  const gpu::SkinCounters zero{0, 1, 1, 0};
  vkCmdUpdateBuffer(cmd, counters_.get(), 0, sizeof(zero), &zero);
}

void SkinPool::record_skinning(VkCommandBuffer cmd) const {
  if (capacity_ == 0) return;
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline_layout_, 0, 1, &set_, 0, nullptr);
  const gpu::SkinPush push{joint_count_, capacity_, 0, 0};
  vkCmdPushConstants(cmd, pipeline_layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
  vkCmdDispatchIndirect(cmd, counters_.get(), 0);
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                     VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
}

}  // namespace crowdsynth
