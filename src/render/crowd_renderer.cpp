#include "render/crowd_renderer.h"

#include <algorithm>
#include <cstddef>
#include <stdexcept>

#include "base/input_error.h"
#include "vk/check.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace crowdsynth {

static_assert(sizeof(gpu::FrameUniforms) == 64 + 8 * 16 + 64 + 2 * 16 + 64 + 16);
static_assert(offsetof(gpu::FrameUniforms, light_view_proj) == 64 + 8 * 16);
static_assert(sizeof(gpu::SkinVertex) == 80);
static_assert(offsetof(gpu::SkinVertex, joints) == 48);
static_assert(sizeof(gpu::SkinMatrix) == 48);
static_assert(sizeof(gpu::InstanceData) == 32);
static_assert(sizeof(gpu::CharacterPush) == 16);

glm::vec3 tonemap(glm::vec3 c) {
  c *= 0.8f;
  return glm::clamp((c * (2.51f * c + 0.03f)) / (c * (2.43f * c + 0.59f) + 0.14f), 0.0f, 1.0f);
}

uint64_t CrowdRenderer::max_instances(const vk::Context& ctx, int joint_count) {
  return ctx.info().max_storage_buffer_range / (uint64_t(std::max(joint_count, 1)) * sizeof(gpu::SkinMatrix));
}

float fog_density(const SceneLook& look, const Camera& camera) {
  const float distance = glm::length(camera.target - camera.position);
  if (!(distance > look.fog_reference_distance)) return look.fog_density;
  return look.fog_density * look.fog_reference_distance / distance;
}

CrowdRenderer::CrowdRenderer(const vk::Context& ctx, const SkinnedMesh& mesh, int joint_count,
                             const CrowdRendererDesc& desc)
    : desc_(desc), joint_count_(joint_count), shadow_map_(ctx) {
  if (mesh.positions.empty() || mesh.indices.empty())
    throw std::invalid_argument("character mesh is empty");
  if (desc.max_instances == 0) throw std::invalid_argument("max_instances must be > 0");
  if (joint_count <= 0) throw std::invalid_argument("joint_count must be > 0");
  if (desc.max_instances > max_instances(ctx, joint_count))
    throw InputError(std::to_string(desc.max_instances) + " characters of " + std::to_string(joint_count) +
                     " joints exceed the device's storage-buffer range (at most " +
                     std::to_string(max_instances(ctx, joint_count)) + ")");
  upload_mesh(ctx, mesh);
  create_slots(ctx);
  create_pipelines(ctx);
}

void CrowdRenderer::upload_mesh(const vk::Context& ctx, const SkinnedMesh& mesh) {
  std::vector<gpu::SkinVertex> verts(mesh.vertex_count());
  for (size_t i = 0; i < verts.size(); ++i) {
    verts[i].position = glm::vec4(mesh.positions[i], 1.0f);
    verts[i].normal = glm::vec4(mesh.normals[i], 0.0f);
    verts[i].color = mesh.colors.empty() ? glm::vec4(0.7f) : mesh.colors[i];
    verts[i].joints = glm::uvec4(mesh.joints[i]);
    verts[i].weights = mesh.weights[i];
  }
  vertices_ = vk::Buffer(ctx, verts.size() * sizeof(gpu::SkinVertex),
                         VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "character vertices");
  vertices_.upload(ctx, verts.data(), verts.size() * sizeof(gpu::SkinVertex));
  index_count_ = static_cast<uint32_t>(mesh.indices.size());
  indices_ = vk::Buffer(ctx, mesh.indices.size() * sizeof(uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT,
                        vk::MemoryUse::DeviceLocal, "character indices");
  indices_.upload(ctx, mesh.indices.data(), mesh.indices.size() * sizeof(uint32_t));
}

// Every frame slot's skin matrices, instances, uniforms and descriptor set.
void CrowdRenderer::create_slots(const vk::Context& ctx) {
  const VkShaderStageFlags vf = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  std::vector<vk::DescriptorBinding> bindings = {
      {gpu::kBindingFrameUniforms, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, vf},
      {gpu::kBindingVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT},
      {gpu::kBindingSkinMatrices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT},
      {gpu::kBindingInstances, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, VK_SHADER_STAGE_VERTEX_BIT},
      {gpu::kBindingShadowMap, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT},
  };
  set_layout_ = vk::create_descriptor_set_layout(ctx, bindings);
  pool_ = vk::create_descriptor_pool(ctx, bindings, desc_.frames_in_flight);
  const VkDeviceSize skin_bytes =
      VkDeviceSize(desc_.max_instances) * VkDeviceSize(joint_count_) * sizeof(gpu::SkinMatrix);
  slots_.resize(desc_.frames_in_flight);
  for (Slot& slot : slots_) {
    slot.skins = vk::Buffer(ctx, skin_bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Upload,
                            "skin matrices");
    slot.instances = vk::Buffer(ctx, desc_.max_instances * sizeof(gpu::InstanceData),
                                VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::Upload, "instances");
    slot.uniforms = vk::Buffer(ctx, sizeof(gpu::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                               vk::MemoryUse::Upload, "frame uniforms");
  }
  for (Slot& slot : slots_) {
    slot.set = vk::allocate_descriptor_set(ctx, pool_, set_layout_);
    vk::write_descriptors(ctx, slot.set,
                          {{gpu::kBindingFrameUniforms, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, slot.uniforms.get()},
                           {gpu::kBindingVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vertices_.get()},
                           {gpu::kBindingSkinMatrices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, slot.skins.get()},
                           {gpu::kBindingInstances, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, slot.instances.get()}});
    vk::write_image_descriptor(ctx, slot.set, gpu::kBindingShadowMap, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                               shadow_map_.view(), shadow_map_.sampler(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  }
}

void CrowdRenderer::create_pipelines(const vk::Context& ctx) {
  layout_ = vk::create_pipeline_layout(ctx, {set_layout_.get()}, sizeof(gpu::CharacterPush),
                                       VK_SHADER_STAGE_VERTEX_BIT);
  vk::GraphicsPipelineDesc pd;
  pd.layout = layout_;
  pd.color_format = desc_.color_format;
  pd.depth_format = desc_.depth_format;
  pd.samples = desc_.samples;
  pd.vertex_shader = "character.vert";
  pd.fragment_shader = "character.frag";
  character_pipeline_ = vk::create_graphics_pipeline(ctx, pd);
  pd.vertex_shader = "ground.vert";
  pd.fragment_shader = "ground.frag";
  pd.cull_mode = VK_CULL_MODE_NONE;
  ground_pipeline_ = vk::create_graphics_pipeline(ctx, pd);
  pd.fragment_specialization = {{8, 0}};
  ground_far_pipeline_ = vk::create_graphics_pipeline(ctx, pd);
  pd.fragment_specialization = {};

  vk::GraphicsPipelineDesc sd;  // depth only, both faces (the humanoid's parts are not all closed)
  sd.layout = layout_;
  sd.color_format = VK_FORMAT_UNDEFINED;
  sd.depth_format = ShadowMap::kFormat;
  sd.vertex_shader = "character.vert";
  sd.vertex_specialization = {{1, 1}};
  sd.cull_mode = VK_CULL_MODE_NONE;
  sd.depth_bias_constant = kShadowBiasConstant;
  sd.depth_bias_slope = kShadowBiasSlope;
  shadow_pipeline_ = vk::create_graphics_pipeline(ctx, sd);
}

std::span<gpu::SkinMatrix> CrowdRenderer::skin_matrices(uint32_t slot) {
  return {slots_.at(slot).skins.mapped_as<gpu::SkinMatrix>(), size_t(desc_.max_instances) * joint_count_};
}

std::span<gpu::InstanceData> CrowdRenderer::instances(uint32_t slot) {
  return {slots_.at(slot).instances.mapped_as<gpu::InstanceData>(), desc_.max_instances};
}

SunShadow CrowdRenderer::set_frame(uint32_t slot, const Camera& camera, uint32_t width, uint32_t height,
                                   const SceneLook& look, glm::vec4 receivers) {
  const float aspect = float(width) / float(height);
  const SunShadow sun = fit_sun_shadow(camera, aspect, look.sun_direction, look.shadow_distance, shadow_map_.size());
  gpu::FrameUniforms u{};
  u.view_proj = camera.view_projection(aspect);
  u.inverse_view_proj = glm::inverse(u.view_proj);
  u.viewport = glm::vec4(float(width), float(height), 0.0f, 0.0f);
  u.camera_position = glm::vec4(camera.position, 1.0f);
  u.sun_direction = glm::vec4(glm::normalize(look.sun_direction), 0.0f);
  u.sun_color = glm::vec4(look.sun_color, 0.0f);
  u.sky_color = glm::vec4(look.sky_color, 0.0f);
  u.ground_bounce = glm::vec4(look.ground_bounce, 0.0f);
  u.fog_color = glm::vec4(look.fog_color, fog_density(look, camera));
  u.ground_params = glm::vec4(look.grid_spacing, look.grid_line_width, look.ground_half_extent, 0.0f);
  u.ground_color = glm::vec4(look.ground_color, 1.0f);
  u.light_view_proj = sun.view_proj;
  u.shadow_receivers = receivers;
  u.shadow_params = glm::vec4(sun.texel_metres, sun.max_distance, look.shadows ? look.shadow_strength : 0.0f,
                              look.shadows ? look.contact_shadow_strength : 0.0f);
  *slots_.at(slot).uniforms.mapped_as<gpu::FrameUniforms>() = u;
  return sun;
}

void draw_ground(VkCommandBuffer cmd, VkPipeline shadowed, VkPipeline far) {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, shadowed);
  vkCmdDraw(cmd, 6, 1, 0, 0);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, far);
  vkCmdDraw(cmd, 48, 1, 6, 0);
}

void CrowdRenderer::draw(VkCommandBuffer cmd, uint32_t slot, uint32_t instance_count) const {
  if (instance_count > desc_.max_instances) throw std::out_of_range("instance_count > max_instances");
  VkDescriptorSet set = slots_.at(slot).set;
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, 1, &set, 0, nullptr);
  draw_ground(cmd, ground_pipeline_, ground_far_pipeline_);
  if (instance_count == 0) return;
  gpu::CharacterPush push{static_cast<uint32_t>(joint_count_), 0, 0, 0};
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, character_pipeline_);
  vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(push), &push);
  vkCmdBindIndexBuffer(cmd, indices_.get(), 0, VK_INDEX_TYPE_UINT32);
  vkCmdDrawIndexed(cmd, index_count_, instance_count, 0, 0, 0);
}

void CrowdRenderer::draw_shadow(VkCommandBuffer cmd, uint32_t slot, uint32_t instance_count) const {
  if (instance_count > desc_.max_instances) throw std::out_of_range("instance_count > max_instances");
  if (instance_count == 0) return;
  VkDescriptorSet set = slots_.at(slot).set;
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, 1, &set, 0, nullptr);
  gpu::CharacterPush push{static_cast<uint32_t>(joint_count_), 0, 0, 0};
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, shadow_pipeline_);
  vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(push), &push);
  vkCmdBindIndexBuffer(cmd, indices_.get(), 0, VK_INDEX_TYPE_UINT32);
  vkCmdDrawIndexed(cmd, index_count_, instance_count, 0, 0, 0);
}

}  // namespace crowdsynth
