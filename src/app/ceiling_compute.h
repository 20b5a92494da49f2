#pragma once
// The compute ceilings of `crowdsynth bench` (shaders/shared/ceiling_layout.h): the store-only
// kernel (what FK writes, nothing else) and the RK4 + LUT kernel (the oscillators' and the mix's
// arithmetic and map reads), each with its buffers. record() records `repetitions` dispatches over
// all characters, each after a barrier on the previous one's memory (as consecutive passes).
#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>
#include <glm/glm.hpp>

#include "shared/ceiling_layout.h"
#include "shared/render_layout.h"
#include "vk/buffer.h"
#include "vk/handle.h"
#include "vk/image.h"

namespace crowdsynth {

namespace vk {
class Context;
}

// A compute pipeline with one descriptor set and a push-constant block.
struct CeilingKernel {
  vk::Handle<VkDescriptorSetLayout> set_layout;
  vk::Handle<VkDescriptorPool> pool;
  VkDescriptorSet set = VK_NULL_HANDLE;
  vk::Handle<VkPipelineLayout> layout;
  vk::Handle<VkPipeline> pipeline;
  // Records `repetitions` dispatches of `groups` workgroups with `push` (barriers before each).
  void record(VkCommandBuffer cmd, uint32_t repetitions, uint32_t groups, const void* push,
              uint32_t push_bytes) const;
};

class StoreCeiling {
 public:
  // `characters` x `joints` skin matrices (device-local). Throws std::invalid_argument for 0 of
  // either, VulkanError when allocation fails.
  StoreCeiling(const vk::Context& ctx, uint32_t characters, uint32_t joints);
  void record(VkCommandBuffer cmd, uint32_t repetitions) const;
  double bytes_per_dispatch() const { return double(out_.size()); }
  // What the last dispatch wrote (waits for the device).
  std::vector<gpu::SkinMatrix> read_back() const;

 private:
  const vk::Context& ctx_;
  gpu::CeilingStorePush push_{};
  vk::Buffer out_;
  CeilingKernel kernel_;
};

class Rk4LutCeiling {
 public:
  // `params` (characters, substeps, groups and the equations' constants); `state`: y
  // (characters x sources) then v; `lut`: resolution^2 texels (row-major) per layer, layers j *
  // groups + g. Throws std::invalid_argument for sizes that do not match, VulkanError when
  // allocation fails.
  Rk4LutCeiling(const vk::Context& ctx, const gpu::CeilingRk4Push& params, uint32_t sources,
                uint32_t resolution, std::span<const float> state, std::span<const glm::vec4> lut);
  void record(VkCommandBuffer cmd, uint32_t repetitions) const;
  // The oscillator state (y then v) and the sums per group after the last dispatch (waits).
  std::vector<float> state() const;
  std::vector<glm::vec4> dofs() const;

 private:
  const vk::Context& ctx_;
  gpu::CeilingRk4Push push_{};
  vk::Buffer state_, dofs_;
  vk::Image lut_;
  vk::Handle<VkSampler> sampler_;
  CeilingKernel kernel_;
};

// The RK4 + LUT kernel's parameters for `characters`, `substeps` and `groups`, with the equations'
// constants and the maps' normalization the model's passes use by default (OscillatorParams,
// SynergyLut).
gpu::CeilingRk4Push ceiling_rk4_params(uint32_t characters, uint32_t substeps, uint32_t groups);

// Inputs of the RK4 + LUT measurement: every character's oscillators on the limit cycle of
// amplitude 2 (k = 1) at phases spread by the golden ratio (so that neighbouring invocations read
// different texels), and smooth maps (neighbouring texels differ by at most 0.03).
std::vector<float> ceiling_oscillator_state(uint32_t characters, uint32_t sources, float w0);
std::vector<glm::vec4> ceiling_lut(uint32_t layers, uint32_t resolution);

}  // namespace crowdsynth
