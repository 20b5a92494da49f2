#include "vk/pipeline.h"

#include <map>
#include <stdexcept>
#include <string>

#include "vk/check.h"
#include "vk/context.h"
#include "vk/spirv_modules.h"

namespace crowdsynth::vk {

Handle<VkShaderModule> create_shader_module(const Context& ctx, std::string_view name) {
  std::span<const uint32_t> code = spirv_module(name);
  if (code.empty()) throw std::runtime_error("no SPIR-V module named '" + std::string(name) + "' was built");
  VkShaderModuleCreateInfo ci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  ci.codeSize = code.size_bytes();
  ci.pCode = code.data();
  VkDevice device = ctx.device();
  VkShaderModule module = VK_NULL_HANDLE;
  VK_CHECK(vkCreateShaderModule(device, &ci, nullptr, &module));
  return Handle<VkShaderModule>(module, [device](VkShaderModule m) { vkDestroyShaderModule(device, m, nullptr); });
}

Handle<VkDescriptorSetLayout> create_descriptor_set_layout(
    const Context& ctx, const std::vector<DescriptorBinding>& bindings) {
  std::vector<VkDescriptorSetLayoutBinding> b;
  for (const auto& d : bindings) b.push_back({d.binding, d.type, d.count, d.stages, nullptr});
  VkDescriptorSetLayoutCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  ci.bindingCount = static_cast<uint32_t>(b.size());
  ci.pBindings = b.data();
  VkDevice device = ctx.device();
  VkDescriptorSetLayout layout = VK_NULL_HANDLE;
  VK_CHECK(vkCreateDescriptorSetLayout(device, &ci, nullptr, &layout));
  return Handle<VkDescriptorSetLayout>(
      layout, [device](VkDescriptorSetLayout l) { vkDestroyDescriptorSetLayout(device, l, nullptr); });
}

Handle<VkPipelineLayout> create_pipeline_layout(const Context& ctx,
                                                const std::vector<VkDescriptorSetLayout>& sets,
                                                uint32_t push_constant_bytes,
                                                VkShaderStageFlags push_stages) {
  VkPushConstantRange range{push_stages, 0, push_constant_bytes};
  VkPipelineLayoutCreateInfo ci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  ci.setLayoutCount = static_cast<uint32_t>(sets.size());
  ci.pSetLayouts = sets.data();
  ci.pushConstantRangeCount = push_constant_bytes ? 1 : 0;
  ci.pPushConstantRanges = push_constant_bytes ? &range : nullptr;
  VkDevice device = ctx.device();
  VkPipelineLayout layout = VK_NULL_HANDLE;
  VK_CHECK(vkCreatePipelineLayout(device, &ci, nullptr, &layout));
  return Handle<VkPipelineLayout>(layout, [device](VkPipelineLayout l) { vkDestroyPipelineLayout(device, l, nullptr); });
}

Handle<VkDescriptorPool> create_descriptor_pool(const Context& ctx,
                                                const std::vector<DescriptorBinding>& bindings,
                                                uint32_t max_sets) {
  std::map<VkDescriptorType, uint32_t> counts;
  for (const auto& b : bindings) counts[b.type] += b.count * max_sets;
  std::vector<VkDescriptorPoolSize> sizes;
  for (auto [type, n] : counts) sizes.push_back({type, n});
  VkDescriptorPoolCreateInfo ci{VK_STRUCTURE_TYPE_DESCRIPTOR_POOL_CREATE_INFO};
  ci.maxSets = max_sets;
  ci.poolSizeCount = static_cast<uint32_t>(sizes.size());
  ci.pPoolSizes = sizes.data();
  VkDevice device = ctx.device();
  VkDescriptorPool pool = VK_NULL_HANDLE;
  VK_CHECK(vkCreateDescriptorPool(device, &ci, nullptr, &pool));
  return Handle<VkDescriptorPool>(pool, [device](VkDescriptorPool p) { vkDestroyDescriptorPool(device, p, nullptr); });
}

VkDescriptorSet allocate_descriptor_set(const Context& ctx, VkDescriptorPool pool,
                                        VkDescriptorSetLayout layout) {
  VkDescriptorSetAllocateInfo ai{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_ALLOCATE_INFO};
  ai.descriptorPool = pool;
  ai.descriptorSetCount = 1;
  ai.pSetLayouts = &layout;
  VkDescriptorSet set = VK_NULL_HANDLE;
  VK_CHECK(vkAllocateDescriptorSets(ctx.device(), &ai, &set));
  return set;
}

void write_descriptors(const Context& ctx, VkDescriptorSet set, const std::vector<BufferWrite>& buffers) {
  std::vector<VkDescriptorBufferInfo> infos(buffers.size());
  std::vector<VkWriteDescriptorSet> writes(buffers.size());
  for (size_t i = 0; i < buffers.size(); ++i) {
    infos[i] = {buffers[i].buffer, buffers[i].offset, buffers[i].range};
    writes[i] = {VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    writes[i].dstSet = set;
    writes[i].dstBinding = buffers[i].binding;
    writes[i].descriptorCount = 1;
    writes[i].descriptorType = buffers[i].type;
    writes[i].pBufferInfo = &infos[i];
  }
  vkUpdateDescriptorSets(ctx.device(), static_cast<uint32_t>(writes.size()), writes.data(), 0, nullptr);
}

void write_image_descriptor(const Context& ctx, VkDescriptorSet set, uint32_t binding,
                            VkDescriptorType type, VkImageView view, VkSampler sampler,
                            VkImageLayout layout) {
  VkDescriptorImageInfo info{sampler, view, layout};
  VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
  w.dstSet = set;
  w.dstBinding = binding;
  w.descriptorCount = 1;
  w.descriptorType = type;
  w.pImageInfo = &info;
  vkUpdateDescriptorSets(ctx.device(), 1, &w, 0, nullptr);
}

namespace {
// Specialization entries and data for `values` (one uint32_t each); info() is null when empty.
struct Specialization {
  explicit Specialization(const std::vector<SpecializationValue>& values) {
    for (const auto& s : values) {
      entries.push_back({s.constant_id, static_cast<uint32_t>(data.size() * sizeof(uint32_t)), sizeof(uint32_t)});
      data.push_back(s.value);
    }
    spec = {static_cast<uint32_t>(entries.size()), entries.data(), data.size() * sizeof(uint32_t), data.data()};
  }
  const VkSpecializationInfo* info() const { return entries.empty() ? nullptr : &spec; }
  std::vector<VkSpecializationMapEntry> entries;
  std::vector<uint32_t> data;
  VkSpecializationInfo spec{};
};
// The colour attachment's write mask and blend factors of a blend mode.
VkPipelineColorBlendAttachmentState blend_attachment_of(GraphicsPipelineDesc::Blend mode) {
  using Blend = GraphicsPipelineDesc::Blend;
  VkPipelineColorBlendAttachmentState blend_attachment{};
  blend_attachment.colorWriteMask = VK_COLOR_COMPONENT_R_BIT | VK_COLOR_COMPONENT_G_BIT |
                                    VK_COLOR_COMPONENT_B_BIT | VK_COLOR_COMPONENT_A_BIT;
  if (mode != Blend::Opaque) {
    blend_attachment.blendEnable = VK_TRUE;
    blend_attachment.colorBlendOp = VK_BLEND_OP_ADD;
    blend_attachment.alphaBlendOp = VK_BLEND_OP_ADD;
  }
  switch (mode) {
    case Blend::Opaque:
      break;
    case Blend::Alpha:
      blend_attachment.srcColorBlendFactor = VK_BLEND_FACTOR_SRC_ALPHA;
      blend_attachment.dstColorBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
      blend_attachment.srcAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
      blend_attachment.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
      break;
    case Blend::DarkenAlpha:  // the factors do not apply to MIN
      blend_attachment.colorWriteMask = VK_COLOR_COMPONENT_A_BIT;
      blend_attachment.alphaBlendOp = VK_BLEND_OP_MIN;
      blend_attachment.srcAlphaBlendFactor = blend_attachment.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
      blend_attachment.srcColorBlendFactor = blend_attachment.dstColorBlendFactor = VK_BLEND_FACTOR_ONE;
      break;
    case Blend::TimesDestAlpha:
      blend_attachment.srcColorBlendFactor = VK_BLEND_FACTOR_DST_ALPHA;
      blend_attachment.dstColorBlendFactor = VK_BLEND_FACTOR_ZERO;
      blend_attachment.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
      blend_attachment.dstAlphaBlendFactor = VK_BLEND_FACTOR_ZERO;
      break;
  }
  return blend_attachment;
}

// Filled triangles, counter-clockwise in front, with the description's cull mode and depth bias.
VkPipelineRasterizationStateCreateInfo rasterization_of(const GraphicsPipelineDesc& desc) {
  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = desc.cull_mode;
  raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  raster.lineWidth = 1.0f;
  if (desc.depth_bias_slope != 0.0f || desc.depth_bias_constant != 0.0f) {
    raster.depthBiasEnable = VK_TRUE;
    raster.depthBiasSlopeFactor = desc.depth_bias_slope;
    raster.depthBiasConstantFactor = desc.depth_bias_constant;
  }
  return raster;
}
}  // namespace

Handle<VkPipeline> create_graphics_pipeline(const Context& ctx, const GraphicsPipelineDesc& desc) {
  Handle<VkShaderModule> vs = create_shader_module(ctx, desc.vertex_shader);
  Handle<VkShaderModule> fs;
  const Specialization vertex_spec(desc.vertex_specialization);
  const Specialization fragment_spec(desc.fragment_specialization);
  std::vector<VkPipelineShaderStageCreateInfo> stages;
  stages.push_back({VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0,
                    VK_SHADER_STAGE_VERTEX_BIT, vs.get(), "main", vertex_spec.info()});
  if (!desc.fragment_shader.empty()) {
    fs = create_shader_module(ctx, desc.fragment_shader);
    stages.push_back({VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0,
                      VK_SHADER_STAGE_FRAGMENT_BIT, fs.get(), "main", fragment_spec.info()});
  }

  VkPipelineVertexInputStateCreateInfo vertex_input{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = desc.topology;
  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  const VkPipelineRasterizationStateCreateInfo raster = rasterization_of(desc);
  VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = desc.samples;
  VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  depth.depthTestEnable = desc.depth_test;
  depth.depthWriteEnable = desc.depth_write;
  depth.depthCompareOp = VK_COMPARE_OP_LESS_OR_EQUAL;
  const VkPipelineColorBlendAttachmentState blend_attachment = blend_attachment_of(desc.blend);
  const bool has_color = desc.color_format != VK_FORMAT_UNDEFINED;
  VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blend.attachmentCount = has_color ? 1 : 0;
  blend.pAttachments = has_color ? &blend_attachment : nullptr;
  VkDynamicState dynamic_states[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = 2;
  dynamic.pDynamicStates = dynamic_states;

  VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  rendering.colorAttachmentCount = has_color ? 1 : 0;
  rendering.pColorAttachmentFormats = has_color ? &desc.color_format : nullptr;
  rendering.depthAttachmentFormat = desc.depth_format;

  VkGraphicsPipelineCreateInfo ci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &rendering};
  ci.stageCount = static_cast<uint32_t>(stages.size());
  ci.pStages = stages.data();
  ci.pVertexInputState = &vertex_input;
  ci.pInputAssemblyState = &assembly;
  ci.pViewportState = &viewport;
  ci.pRasterizationState = &raster;
  ci.pMultisampleState = &multisample;
  ci.pDepthStencilState = &depth;
  ci.pColorBlendState = &blend;
  ci.pDynamicState = &dynamic;
  ci.layout = desc.layout;
  VkDevice device = ctx.device();
  VkPipeline pipeline = VK_NULL_HANDLE;
  VK_CHECK(vkCreateGraphicsPipelines(device, VK_NULL_HANDLE, 1, &ci, nullptr, &pipeline));
  return Handle<VkPipeline>(pipeline, [device](VkPipeline p) { vkDestroyPipeline(device, p, nullptr); });
}

Handle<VkPipeline> create_compute_pipeline(const Context& ctx, std::string_view shader,
                                           VkPipelineLayout layout,
                                           const std::vector<SpecializationValue>& specialization) {
  Handle<VkShaderModule> module = create_shader_module(ctx, shader);
  const Specialization spec(specialization);
  VkComputePipelineCreateInfo ci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  ci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO, nullptr, 0, VK_SHADER_STAGE_COMPUTE_BIT,
              module.get(), "main", spec.info()};
  ci.layout = layout;
  VkDevice device = ctx.device();
  VkPipeline pipeline = VK_NULL_HANDLE;
  VK_CHECK(vkCreateComputePipelines(device, VK_NULL_HANDLE, 1, &ci, nullptr, &pipeline));
  return Handle<VkPipeline>(pipeline, [device](VkPipeline p) { vkDestroyPipeline(device, p, nullptr); });
}

}  // namespace crowdsynth::vk
