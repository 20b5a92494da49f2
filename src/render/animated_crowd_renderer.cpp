#include "render/animated_crowd_renderer.h"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <glm/gtc/packing.hpp>

#include "gpu/gpu_crowd_animation.h"
#include "vk/check.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace crowdsynth {

static_assert(sizeof(gpu::CullParams) == 6 * 16 + 2 * 16 + 16);
static_assert(sizeof(gpu::DrawIndexedCommand) == sizeof(VkDrawIndexedIndirectCommand));
static_assert(sizeof(gpu::AnimatedDrawPush) == 16);
static_assert(sizeof(gpu::PackedSkinVertex) == 32);

namespace {

std::vector<CrowdMesh> one_mesh(const std::vector<MeshLod>& lods) {
  std::vector<CrowdMesh> m(1);
  m[0].lods = lods;
  return m;
}

}  // namespace

AnimatedCrowdRenderer::AnimatedCrowdRenderer(const vk::Context& ctx, CrowdRenderer& base,
                                             const std::vector<MeshLod>& lods, const GpuCrowdAnimation& animation,
                                             std::span<const gpu::InstanceData> tints, const CrowdRendererDesc& desc)
    : AnimatedCrowdRenderer(ctx, base, one_mesh(lods), animation, tints, desc) {}

AnimatedCrowdRenderer::AnimatedCrowdRenderer(const vk::Context& ctx, CrowdRenderer& base,
                                             std::span<const CrowdMesh> meshes, const GpuCrowdAnimation& animation,
                                             std::span<const gpu::InstanceData> tints, const CrowdRendererDesc& desc)
    : ctx_(ctx), base_(base), characters_(static_cast<uint32_t>(animation.count())), joint_count_(base.joint_count()) {
  if (meshes.empty()) throw std::invalid_argument("the animated crowd needs at least one mesh");
  if (tints.size() != characters_) throw std::invalid_argument("one tint per character is needed");
  const uint32_t lists = static_cast<uint32_t>(meshes.size()) * gpu::kLodLevels;

  // All meshes' levels in one vertex and one index buffer; list m * kLodLevels + k draws level k
  // of mesh m from its offsets.
  std::vector<gpu::PackedSkinVertex> verts;
  std::vector<uint32_t> indices;
  uint32_t influences = 1;  // weight slots in use (the vertex shader skips the rest)
  for (const CrowdMesh& mesh : meshes) {
    if (mesh.lods.size() != gpu::kLodLevels)
      throw std::invalid_argument("the animated crowd needs " + std::to_string(gpu::kLodLevels) + " levels of detail");
    const bool textured = mesh.texture && !mesh.texture->empty();
    textured_.push_back(textured ? 1 : 0);
    lod_triangles_.emplace_back();
    for (uint32_t k = 0; k < gpu::kLodLevels; ++k) {
      const SkinnedMesh& m = mesh.lods[k].mesh;
      if (textured && m.uvs.size() != m.vertex_count())
        throw std::invalid_argument("a textured crowd mesh needs texture coordinates");
      draw_template_.push_back({static_cast<uint32_t>(m.indices.size()), 0, static_cast<uint32_t>(indices.size()),
                                static_cast<int32_t>(verts.size()), 0});
      lod_triangles_.back()[k] = static_cast<uint32_t>(m.triangle_count());
      for (size_t i = 0; i < m.vertex_count(); ++i) {
        const glm::vec4 color = m.colors.empty() ? glm::vec4(0.7f) : m.colors[i];
        const glm::vec4 w = m.weights[i];
        uint32_t joints = 0;
        for (int c = 0; c < 4; ++c) {
          if (m.joints[i][c] > 255) throw std::invalid_argument("the animated crowd supports at most 256 joints");
          joints |= uint32_t(m.joints[i][c]) << (8 * c);
          if (w[c] != 0.0f) influences = std::max(influences, uint32_t(c + 1));
        }
        const uint32_t look = textured ? glm::packHalf2x16(m.uvs[i]) : glm::packUnorm4x8(color);
        gpu::PackedSkinVertex v;
        v.position_color = glm::vec4(m.positions[i], std::bit_cast<float>(look));
        v.packed = glm::uvec4(glm::packSnorm4x8(glm::vec4(m.normals[i], 0.0f)), joints,
                              glm::packUnorm2x16(glm::vec2(w.x, w.y)), glm::packUnorm2x16(glm::vec2(w.z, w.w)));
        verts.push_back(v);
      }
      indices.insert(indices.end(), m.indices.begin(), m.indices.end());
    }
  }
  vertices_ = vk::Buffer(ctx, verts.size() * sizeof(gpu::PackedSkinVertex), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                         vk::MemoryUse::DeviceLocal, "LOD vertices");
  vertices_.upload(ctx, verts.data(), verts.size() * sizeof(gpu::PackedSkinVertex));
  indices_ = vk::Buffer(ctx, indices.size() * sizeof(uint32_t), VK_BUFFER_USAGE_INDEX_BUFFER_BIT,
                        vk::MemoryUse::DeviceLocal, "LOD indices");
  indices_.upload(ctx, indices.data(), indices.size() * sizeof(uint32_t));

  // Base-colour textures: set 1 of the textured draws, one set per textured mesh.
  const std::vector<vk::DescriptorBinding> texture_bindings = {
      {gpu::kBindingBaseColor, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT}};
  texture_layout_ = vk::create_descriptor_set_layout(ctx, texture_bindings);
  texture_sets_.assign(meshes.size(), VK_NULL_HANDLE);
  textures_.resize(meshes.size());
  if (std::find(textured_.begin(), textured_.end(), 1) != textured_.end()) {
    texture_pool_ = vk::create_descriptor_pool(ctx, texture_bindings, static_cast<uint32_t>(meshes.size()));
    texture_sampler_ = vk::create_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_REPEAT);
    for (size_t m = 0; m < meshes.size(); ++m) {
      if (!textured_[m]) continue;
      const TextureImage& t = *meshes[m].texture;
      vk::ImageDesc id;
      id.width = t.width;
      id.height = t.height;
      id.format = VK_FORMAT_R8G8B8A8_SRGB;
      id.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
      id.debug_name = "character base colour";
      textures_[m] = vk::Image(ctx, id);
      vk::upload_image(ctx, textures_[m], t.rgba.data(), t.rgba.size());
      texture_sets_[m] = vk::allocate_descriptor_set(ctx, texture_pool_, texture_layout_);
      vk::write_image_descriptor(ctx, texture_sets_[m], gpu::kBindingBaseColor,
                                 VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, textures_[m].view(), texture_sampler_,
                                 VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
    }
  }
  tints_ = vk::Buffer(ctx, tints.size() * sizeof(gpu::InstanceData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                      vk::MemoryUse::DeviceLocal, "character tints");
  tints_.upload(ctx, tints.data(), tints.size() * sizeof(gpu::InstanceData));
  draws_ = vk::Buffer(ctx, lists * sizeof(gpu::DrawIndexedCommand),
                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                          VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                      vk::MemoryUse::DeviceLocal, "indirect draws");
  visible_ = vk::Buffer(ctx, VkDeviceSize(lists) * characters_ * sizeof(uint32_t),
                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                        vk::MemoryUse::DeviceLocal, "visible lists");
  shadow_draws_ = vk::Buffer(ctx, draws_.size(),
                             VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                                 VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                             vk::MemoryUse::DeviceLocal, "shadow indirect draws");
  shadow_visible_ = vk::Buffer(ctx, visible_.size(), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal,
                               "shadow caster lists");
  for (uint32_t s = 0; s < desc.frames_in_flight; ++s) {
    cull_params_.emplace_back(ctx, sizeof(gpu::CullParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, vk::MemoryUse::Upload,
                              "cull parameters");
    shadow_cull_params_.emplace_back(ctx, sizeof(gpu::CullParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                     vk::MemoryUse::Upload, "shadow cull parameters");
    stats_.emplace_back(ctx, lists * sizeof(gpu::DrawIndexedCommand), VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                        vk::MemoryUse::Readback, "LOD counts");
    std::memset(stats_.back().mapped(), 0, stats_.back().size());
  }

  // Culling pass.
  const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
  const std::vector<vk::DescriptorBinding> cull_bindings = {
      {gpu::kCullBindingParams, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cs},
      {gpu::kCullBindingBounds, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kCullBindingDraws, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kCullBindingVisible, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs}};
  cull_layout_ = vk::create_descriptor_set_layout(ctx, cull_bindings);
  cull_pool_ = vk::create_descriptor_pool(ctx, cull_bindings, 2 * desc.frames_in_flight);
  for (uint32_t s = 0; s < desc.frames_in_flight; ++s) {
    for (const bool sun : {false, true}) {
      VkDescriptorSet set = vk::allocate_descriptor_set(ctx, cull_pool_, cull_layout_);
      vk::write_descriptors(
          ctx, set,
          {{gpu::kCullBindingParams, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, (sun ? shadow_cull_params_ : cull_params_)[s].get()},
           {gpu::kCullBindingBounds, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, animation.bounds_buffer()},
           {gpu::kCullBindingDraws, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, (sun ? shadow_draws_ : draws_).get()},
           {gpu::kCullBindingVisible, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, (sun ? shadow_visible_ : visible_).get()}});
      (sun ? shadow_cull_sets_ : cull_sets_).push_back(set);
    }
  }
  cull_pipeline_layout_ = vk::create_pipeline_layout(ctx, {cull_layout_.get()}, 0, 0);
  cull_pipeline_ = vk::create_compute_pipeline(ctx, "anim_cull.comp", cull_pipeline_layout_);

  // Draw pass.
  const VkShaderStageFlags vf = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  const VkShaderStageFlags vs = VK_SHADER_STAGE_VERTEX_BIT;
  const std::vector<vk::DescriptorBinding> draw_bindings = {
      {gpu::kBindingFrameUniforms, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, vf},
      {gpu::kBindingVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vs},
      {gpu::kBindingSkinMatrices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vs},
      {gpu::kBindingInstances, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vs},
      {gpu::kDrawBindingVisible, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vs},
      {gpu::kBindingShadowMap, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT},
      {gpu::kDrawBindingBounds, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vs}};
  draw_layout_ = vk::create_descriptor_set_layout(ctx, draw_bindings);
  draw_pool_ = vk::create_descriptor_pool(ctx, draw_bindings, 2 * desc.frames_in_flight);
  const ShadowMap& shadow = base.shadow_map();
  for (uint32_t s = 0; s < desc.frames_in_flight; ++s) {
    for (const bool sun : {false, true}) {
      VkDescriptorSet set = vk::allocate_descriptor_set(ctx, draw_pool_, draw_layout_);
      vk::write_descriptors(
          ctx, set,
          {{gpu::kBindingFrameUniforms, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, base.uniform_buffer(s)},
           {gpu::kBindingVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vertices_.get()},
           {gpu::kBindingSkinMatrices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, animation.skin_buffer()},
           {gpu::kBindingInstances, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, tints_.get()},
           {gpu::kDrawBindingVisible, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, (sun ? shadow_visible_ : visible_).get()},
           {gpu::kDrawBindingBounds, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, animation.bounds_buffer()}});
      vk::write_image_descriptor(ctx, set, gpu::kBindingShadowMap, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                                 shadow.view(), shadow.sampler(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
      (sun ? shadow_draw_sets_ : draw_sets_).push_back(set);
    }
  }
  draw_pipeline_layout_ = vk::create_pipeline_layout(ctx, {draw_layout_.get(), texture_layout_.get()},
                                                     sizeof(gpu::AnimatedDrawPush), vs);
  vk::GraphicsPipelineDesc pd;
  pd.layout = draw_pipeline_layout_;
  pd.color_format = desc.color_format;
  pd.depth_format = desc.depth_format;
  pd.samples = desc.samples;
  pd.vertex_shader = "character_gpu.vert";
  pd.vertex_specialization = {{0, influences}};
  pd.fragment_shader = "character.frag";
  draw_pipeline_ = vk::create_graphics_pipeline(ctx, pd);
  if (texture_pool_) {
    pd.fragment_shader = "character_textured.frag";
    pd.vertex_specialization = {{0, influences}, {2, 1}};
    textured_pipeline_ = vk::create_graphics_pipeline(ctx, pd);
  }

  vk::GraphicsPipelineDesc sd;  // the sun's depth pass (as CrowdRenderer's)
  sd.layout = draw_pipeline_layout_;
  sd.color_format = VK_FORMAT_UNDEFINED;
  sd.depth_format = ShadowMap::kFormat;
  sd.vertex_shader = "character_gpu.vert";
  sd.vertex_specialization = {{0, influences}, {1, 1}};
  sd.cull_mode = VK_CULL_MODE_NONE;
  sd.depth_bias_constant = kShadowBiasConstant;
  sd.depth_bias_slope = kShadowBiasSlope;
  shadow_pipeline_ = vk::create_graphics_pipeline(ctx, sd);

  vk::GraphicsPipelineDesc cd;  // contact discs: blended over the ground, depth tested, not written
  cd.layout = draw_pipeline_layout_;
  cd.color_format = desc.color_format;
  cd.depth_format = desc.depth_format;
  cd.samples = desc.samples;
  cd.vertex_shader = "contact_shadow.vert";
  cd.fragment_shader = "contact_shadow.frag";
  cd.cull_mode = VK_CULL_MODE_NONE;
  cd.depth_write = false;
  cd.alpha_blend = true;
  contact_pipeline_ = vk::create_graphics_pipeline(ctx, cd);
}

void AnimatedCrowdRenderer::set_frame(uint32_t slot, const Camera& camera, uint32_t width, uint32_t height,
                                      const SceneLook& look) {
  const float aspect = float(width) / float(height);
  const SunShadow sun = base_.set_frame(slot, camera, aspect, look);
  const glm::mat4 proj = camera.projection(aspect);
  const VisibilityRule fresh = visibility_rule(proj * camera.view(), camera.position, proj, float(height));
  rule_.planes = fresh.planes;
  rule_.camera = fresh.camera;
  rule_.pixels_per_metre = fresh.pixels_per_metre;
  gpu::CullParams p{};
  for (int i = 0; i < 6; ++i) p.planes[i] = rule_.planes[i];
  p.camera = glm::vec4(rule_.camera, rule_.pixels_per_metre);
  p.lod = glm::vec4(rule_.lod0_px, rule_.lod1_px, rule_.character_height, rule_.radius);
  p.characters = characters_;
  p.meshes = static_cast<uint32_t>(textured_.size());
  *cull_params_.at(slot).mapped_as<gpu::CullParams>() = p;
  // The sun's casters: inside the shadow map's box, one level coarser than the camera gives them
  // (a shadow is a blurred silhouette on the ground; the shadow pass costs as much as the main
  // one per triangle): figures that are drawn at level 0 cast with level 1, all others with 2.
  for (int i = 0; i < 6; ++i) p.planes[i] = sun.planes[i];
  p.lod.x = std::numeric_limits<float>::infinity();
  p.lod.y = rule_.lod0_px;
  p.characters = look.shadows ? characters_ : 0;
  *shadow_cull_params_.at(slot).mapped_as<gpu::CullParams>() = p;
}

void AnimatedCrowdRenderer::record_cull(VkCommandBuffer cmd, uint32_t slot) {
  // The previous frame's indirect reads and visible-list reads before this frame rewrites them.
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT |
                              VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                     0, VK_PIPELINE_STAGE_2_TRANSFER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 0);
  vkCmdUpdateBuffer(cmd, draws_.get(), 0, draw_template_.size() * sizeof(gpu::DrawIndexedCommand),
                    draw_template_.data());
  vkCmdUpdateBuffer(cmd, shadow_draws_.get(), 0, draw_template_.size() * sizeof(gpu::DrawIndexedCommand),
                    draw_template_.data());
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, cull_pipeline_);
  for (VkDescriptorSet set : {cull_sets_.at(slot), shadow_cull_sets_.at(slot)}) {
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, cull_pipeline_layout_, 0, 1, &set, 0, nullptr);
    vkCmdDispatch(cmd, (characters_ + gpu::kCullWorkgroup - 1) / gpu::kCullWorkgroup, 1, 1);
  }
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT |
                         VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                     VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
}

void AnimatedCrowdRenderer::record_draws(VkCommandBuffer cmd, const vk::Buffer& draws, bool shadow) const {
  vkCmdBindIndexBuffer(cmd, indices_.get(), 0, VK_INDEX_TYPE_UINT32);
  for (uint32_t m = 0; m < textured_.size(); ++m) {
    if (!shadow) {
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, textured_[m] ? textured_pipeline_ : draw_pipeline_);
      if (textured_[m])
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, draw_pipeline_layout_, 1, 1, &texture_sets_[m],
                                0, nullptr);
    }
    for (uint32_t k = 0; k < gpu::kLodLevels; ++k) {
      const uint32_t list = m * gpu::kLodLevels + k;
      const gpu::AnimatedDrawPush push{static_cast<uint32_t>(joint_count_), list * characters_, 0, 0};
      vkCmdPushConstants(cmd, draw_pipeline_layout_, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(push), &push);
      vkCmdDrawIndexedIndirect(cmd, draws.get(), list * sizeof(gpu::DrawIndexedCommand), 1,
                               sizeof(gpu::DrawIndexedCommand));
    }
  }
}

void AnimatedCrowdRenderer::draw(VkCommandBuffer cmd, uint32_t slot) const {
  base_.draw(cmd, slot, 0);  // ground
  VkDescriptorSet set = draw_sets_.at(slot);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, draw_pipeline_layout_, 0, 1, &set, 0, nullptr);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, contact_pipeline_);
  vkCmdDraw(cmd, 6, characters_, 0, 0);  // off-screen discs are clipped; the strength 0 when shadows are off
  record_draws(cmd, draws_, false);
}

void AnimatedCrowdRenderer::draw_shadow(VkCommandBuffer cmd, uint32_t slot) const {
  VkDescriptorSet set = shadow_draw_sets_.at(slot);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, draw_pipeline_layout_, 0, 1, &set, 0, nullptr);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, shadow_pipeline_);
  record_draws(cmd, shadow_draws_, true);
}

void AnimatedCrowdRenderer::record_stats(VkCommandBuffer cmd, uint32_t slot) {
  const VkBufferCopy copy{0, 0, draws_.size()};
  vkCmdCopyBuffer(cmd, draws_.get(), stats_.at(slot).get(), 1, &copy);
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                     VK_ACCESS_2_HOST_READ_BIT);
}

std::array<uint32_t, gpu::kLodLevels> AnimatedCrowdRenderer::lod_counts(uint32_t slot) const {
  const vk::Buffer& b = stats_.at(slot);
  b.invalidate(ctx_);
  const auto* d = b.mapped_as<const gpu::DrawIndexedCommand>();
  std::array<uint32_t, gpu::kLodLevels> out{};
  for (uint32_t list = 0; list < textured_.size() * gpu::kLodLevels; ++list)
    out[list % gpu::kLodLevels] += d[list].instance_count;
  return out;
}

std::vector<uint32_t> AnimatedCrowdRenderer::visible(int lod, int mesh) const {
  VK_CHECK(vkDeviceWaitIdle(ctx_.device()));
  vk::Buffer rb(ctx_, visible_.size() + draws_.size(), VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUse::Readback,
                "visible readback");
  vk::submit_one_shot(ctx_, [&](VkCommandBuffer cmd) {
    const VkBufferCopy a{0, 0, visible_.size()}, b{0, visible_.size(), draws_.size()};
    vkCmdCopyBuffer(cmd, visible_.get(), rb.get(), 1, &a);
    vkCmdCopyBuffer(cmd, draws_.get(), rb.get(), 1, &b);
    vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  });
  rb.invalidate(ctx_);
  const auto* bytes = rb.mapped_as<const uint8_t>();
  const auto* draws = reinterpret_cast<const gpu::DrawIndexedCommand*>(bytes + visible_.size());
  const size_t index = size_t(mesh) * gpu::kLodLevels + size_t(lod);
  const auto* list = reinterpret_cast<const uint32_t*>(bytes) + index * characters_;
  return std::vector<uint32_t>(list, list + draws[index].instance_count);
}

}  // namespace crowdsynth
