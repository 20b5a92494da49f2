#pragma once
// The skinned-vertex pool of compute skinning (shaders/anim_skin.comp): the pool's vertices,
// the skin jobs that both culls write (the view's, then the sun's), the counters (the jobs'
// indirect dispatch and the pool's cursor, reset every frame) and the skinning pass, which skins
// every job's level once per frame into the pool. With capacity 0 (vertex skinning) it holds
// one-element buffers, so that the cull's and the draws' descriptor sets stay complete, and
// records nothing.
#include <cstdint>
#include <span>

#include <vulkan/vulkan.h>

#include "shared/cull_layout.h"
#include "vk/buffer.h"
#include "vk/handle.h"

namespace crowdsynth {

namespace vk {
class Context;
}  // namespace vk

class SkinPool {
 public:
  SkinPool() = default;
  // `vertices` (PackedSkinVertex) and `lists` (ListInfo) are the renderer's packed meshes,
  // `skins` the animation's skin matrices (`joint_count` per character), `influences` the weight
  // slots in use.
  SkinPool(const vk::Context& ctx, uint32_t capacity, uint32_t characters, VkBuffer vertices, VkBuffer lists,
           VkBuffer skins, uint32_t influences, int joint_count);

  // The pool's vertices for `characters` drawn from `lists` (kLodLevels per mesh type):
  // `requested`, or 0 for room for every character at its view and shadow levels (levels 0 and
  // 1 of its largest type) up to `default_vertices`; always capped so that a frame's jobs fit
  // one dispatch (kMaxSkinJobs, each at least the smallest level) and the pool one storage
  // buffer of the device.
  static uint32_t capacity_for(const vk::Context& ctx, std::span<const gpu::ListInfo> lists, uint32_t characters,
                               uint32_t requested, uint32_t default_vertices);

  uint32_t capacity() const { return capacity_; }
  const vk::Buffer& vertices() const { return pool_; }  // kSkinnedFloats floats per vertex
  VkBuffer jobs() const { return jobs_.get(); }
  VkBuffer counters() const { return counters_.get(); }

  // Resets the counters (no jobs, an empty pool); record before the culls.
  void record_reset(VkCommandBuffer cmd) const;
  // Skins every job of the frame (an indirect dispatch; nothing when the frame overflowed the
  // pool) and makes the pool visible to the draws. Record after the culls and the selection.
  void record_skinning(VkCommandBuffer cmd) const;

 private:
  uint32_t capacity_ = 0;
  uint32_t joint_count_ = 0;
  vk::Buffer pool_, jobs_, counters_;
  vk::Handle<VkDescriptorSetLayout> layout_;
  vk::Handle<VkDescriptorPool> descriptor_pool_;
  VkDescriptorSet set_ = VK_NULL_HANDLE;
  vk::Handle<VkPipelineLayout> pipeline_layout_;
  vk::Handle<VkPipeline> pipeline_;
};

}  // namespace crowdsynth
