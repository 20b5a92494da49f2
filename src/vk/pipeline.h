#pragma once
// Shader modules, descriptor/pipeline layouts and pipelines (graphics with dynamic rendering,
// compute with specialization constants).
#include <cstdint>
#include <string_view>
#include <vector>

#include <vulkan/vulkan.h>

#include "vk/handle.h"

namespace crowdsynth::vk {

class Context;

// From the embedded SPIR-V of `name` ("character.vert"); throws std::runtime_error if missing.
Handle<VkShaderModule> create_shader_module(const Context& ctx, std::string_view name);

struct DescriptorBinding {
  uint32_t binding;
  VkDescriptorType type;
  VkShaderStageFlags stages;
  uint32_t count = 1;
};

Handle<VkDescriptorSetLayout> create_descriptor_set_layout(
    const Context& ctx, const std::vector<DescriptorBinding>& bindings);

Handle<VkPipelineLayout> create_pipeline_layout(const Context& ctx,
                                                const std::vector<VkDescriptorSetLayout>& sets,
                                                uint32_t push_constant_bytes,
                                                VkShaderStageFlags push_stages);

// A pool sized for `max_sets` sets of the given bindings.
Handle<VkDescriptorPool> create_descriptor_pool(const Context& ctx,
                                                const std::vector<DescriptorBinding>& bindings,
                                                uint32_t max_sets);
VkDescriptorSet allocate_descriptor_set(const Context& ctx, VkDescriptorPool pool,
                                        VkDescriptorSetLayout layout);

// Writes buffer bindings (whole-buffer ranges) into a set.
struct BufferWrite {
  uint32_t binding;
  VkDescriptorType type;
  VkBuffer buffer;
  VkDeviceSize offset = 0;
  VkDeviceSize range = VK_WHOLE_SIZE;
};
void write_descriptors(const Context& ctx, VkDescriptorSet set,
                       const std::vector<BufferWrite>& buffers);
void write_image_descriptor(const Context& ctx, VkDescriptorSet set, uint32_t binding,
                            VkDescriptorType type, VkImageView view, VkSampler sampler,
                            VkImageLayout layout);

struct SpecializationValue {
  uint32_t constant_id;
  uint32_t value;
};

struct GraphicsPipelineDesc {
  std::string_view vertex_shader;
  std::string_view fragment_shader;
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VkFormat color_format = VK_FORMAT_UNDEFINED;  // UNDEFINED: depth-only pipeline
  VkFormat depth_format = VK_FORMAT_D32_SFLOAT;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
  VkCullModeFlags cull_mode = VK_CULL_MODE_BACK_BIT;
  bool depth_test = true;
  bool depth_write = true;
  // Colour blending. Alpha: src over dst (alpha kept). DarkenAlpha: writes only alpha, the
  // smaller of src and dst (order-independent). TimesDestAlpha: rgb = src x dst alpha, alpha = src.
  enum class Blend { Opaque, Alpha, DarkenAlpha, TimesDestAlpha };
  Blend blend = Blend::Opaque;
  float depth_bias_slope = 0.0f;     // non-zero enables depth bias (shadow maps)
  float depth_bias_constant = 0.0f;
  VkPrimitiveTopology topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  std::vector<SpecializationValue> vertex_specialization;    // constants of the vertex shader
  std::vector<SpecializationValue> fragment_specialization;  // and of the fragment shader
};

// Vertex input is empty: every pipeline pulls its vertices from storage buffers.
Handle<VkPipeline> create_graphics_pipeline(const Context& ctx, const GraphicsPipelineDesc& desc);

Handle<VkPipeline> create_compute_pipeline(const Context& ctx, std::string_view shader,
                                           VkPipelineLayout layout,
                                           const std::vector<SpecializationValue>& specialization = {});

}  // namespace crowdsynth::vk
