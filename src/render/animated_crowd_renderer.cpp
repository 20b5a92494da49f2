#include "render/animated_crowd_renderer.h"

#include <algorithm>
#include <bit>
#include <cstddef>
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
#include "vk/timestamps.h"

namespace crowdsynth {

static_assert(sizeof(gpu::CullParams) == 6 * 16 + 2 * 16 + 16 + 16);
static_assert(sizeof(gpu::DrawCommand) == sizeof(VkDrawIndirectCommand));
static_assert(sizeof(gpu::DrawIndexedCommand) == sizeof(VkDrawIndexedIndirectCommand));
static_assert(sizeof(gpu::AnimatedDrawPush) == 32);
static_assert(offsetof(gpu::AnimatedDrawPush, base_color_factor) == 16);
static_assert(sizeof(gpu::PackedSkinVertex) == 32);
static_assert(sizeof(gpu::SkinCounters) == 16 && sizeof(gpu::SkinJob) == 16);
static_assert(sizeof(gpu::PooledInstance) == 8 && sizeof(gpu::ListInfo) == 8 && sizeof(gpu::SkinPush) == 16);

namespace {

std::vector<CrowdMesh> one_mesh(const std::vector<MeshLod>& lods) {
  std::vector<CrowdMesh> m(1);
  m[0].lods = lods;
  return m;
}

}  // namespace

AnimatedCrowdRenderer::AnimatedCrowdRenderer(const vk::Context& ctx, CrowdRenderer& base,
                                             const std::vector<MeshLod>& lods, const GpuCrowdAnimation& animation,
                                             std::span<const gpu::InstanceData> tints, const CrowdRendererDesc& desc,
                                             const AnimatedCrowdOptions& options)
    : AnimatedCrowdRenderer(ctx, base, one_mesh(lods), animation, tints, desc, options) {}

AnimatedCrowdRenderer::AnimatedCrowdRenderer(const vk::Context& ctx, CrowdRenderer& base,
                                             std::span<const CrowdMesh> meshes, const GpuCrowdAnimation& animation,
                                             std::span<const gpu::InstanceData> tints, const CrowdRendererDesc& desc,
                                             const AnimatedCrowdOptions& options)
    : ctx_(ctx),
      base_(base),
      characters_(static_cast<uint32_t>(animation.count())),
      joint_count_(base.joint_count()),
      vertex_lit_levels_(options.vertex_lit_levels) {
  if (meshes.empty()) throw std::invalid_argument("the animated crowd needs at least one mesh");
  if (tints.size() != characters_) throw std::invalid_argument("one tint per character is needed");
  const uint32_t lists = static_cast<uint32_t>(meshes.size()) * gpu::kLodLevels;
  if (lists >= gpu::kCullListMask) throw std::invalid_argument("the animated crowd has too many mesh types");

  // All meshes' levels in one vertex and one index buffer; list m * kLodLevels + k draws level k
  // of mesh m from its offsets.
  std::vector<gpu::PackedSkinVertex> verts;
  std::vector<uint32_t> indices;
  std::vector<gpu::ListInfo> list_info;
  uint32_t influences = 1;  // weight slots in use (the vertex shader skips the rest)
  for (const CrowdMesh& mesh : meshes) {
    if (mesh.lods.size() != gpu::kLodLevels)
      throw std::invalid_argument("the animated crowd needs " + std::to_string(gpu::kLodLevels) + " levels of detail");
    const bool textured = mesh.texture && !mesh.texture->empty();
    textured_.push_back(textured ? 1 : 0);
    base_color_factors_.push_back(textured ? mesh.texture->factor : glm::vec4(1.0f));
    lod_triangles_.emplace_back();
    for (uint32_t k = 0; k < gpu::kLodLevels; ++k) {
      const SkinnedMesh& m = mesh.lods[k].mesh;
      if (textured && m.uvs.size() != m.vertex_count())
        throw std::invalid_argument("a textured crowd mesh needs texture coordinates");
      draw_template_.push_back({static_cast<uint32_t>(m.indices.size()), 0, static_cast<uint32_t>(indices.size()),
                                static_cast<int32_t>(verts.size()), 0});
      list_info.push_back({static_cast<uint32_t>(verts.size()), static_cast<uint32_t>(m.vertex_count())});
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
  pooled_template_ = draw_template_;
  for (gpu::DrawIndexedCommand& d : pooled_template_) d.vertex_offset = 0;  // the pool holds each character's own copy
  list_info_ = vk::Buffer(ctx, list_info.size() * sizeof(gpu::ListInfo), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                          vk::MemoryUse::DeviceLocal, "LOD list vertices");
  list_info_.upload(ctx, list_info.data(), list_info.size() * sizeof(gpu::ListInfo));

  // The skinned-vertex pool: a character asks for its level's vertices in the view and, one
  // level coarser, in the sun's shadow map; jobs are bounded by capacity / the smallest level.
  if (options.skinning == CrowdSkinning::Compute) {
    uint64_t per_character = 0, smallest = std::numeric_limits<uint32_t>::max();
    for (size_t m = 0; m < meshes.size(); ++m) {
      const gpu::ListInfo* l = &list_info[m * gpu::kLodLevels];
      per_character = std::max<uint64_t>(per_character, uint64_t(l[0].vertex_count) + l[1].vertex_count);
      for (uint32_t k = 0; k < gpu::kLodLevels; ++k) smallest = std::min<uint64_t>(smallest, l[k].vertex_count);
    }
    uint64_t capacity = options.pool_vertices
                            ? options.pool_vertices
                            : std::min<uint64_t>(per_character * characters_, AnimatedCrowdOptions::kDefaultPoolVertices);
    capacity = std::min(capacity, uint64_t(gpu::kMaxSkinJobs) * std::max<uint64_t>(smallest, 1));
    capacity = std::min<uint64_t>(capacity, ctx.info().max_storage_buffer_range / (gpu::kSkinnedFloats * sizeof(float)));
    pool_capacity_ = static_cast<uint32_t>(capacity);
  }
  const bool pooling = pool_capacity_ > 0;
  const VkDeviceSize pooled_entries = pooling ? VkDeviceSize(lists) * characters_ : 1;
  const VkDeviceSize jobs = pooling ? std::min<VkDeviceSize>(gpu::kMaxSkinJobs, 2 * VkDeviceSize(characters_)) : 1;
  pool_ = vk::Buffer(ctx, std::max<VkDeviceSize>(pool_capacity_, 1) * gpu::kSkinnedFloats * sizeof(float),
                     VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUse::DeviceLocal,
                     "skinned-vertex pool");
  skin_jobs_ = vk::Buffer(ctx, jobs * sizeof(gpu::SkinJob), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                          vk::MemoryUse::DeviceLocal, "skin jobs");
  skin_counters_ = vk::Buffer(ctx, sizeof(gpu::SkinCounters),
                              VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                                  VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                              vk::MemoryUse::DeviceLocal, "skin counters");
  for (vk::Buffer* b : {&pooled_draws_, &shadow_pooled_draws_})
    *b = vk::Buffer(ctx, lists * sizeof(gpu::DrawIndexedCommand),
                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                        VK_BUFFER_USAGE_TRANSFER_DST_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                    vk::MemoryUse::DeviceLocal, b == &pooled_draws_ ? "pooled draws" : "shadow pooled draws");
  for (vk::Buffer* b : {&pooled_, &shadow_pooled_})
    *b = vk::Buffer(ctx, pooled_entries * sizeof(gpu::PooledInstance),
                    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUse::DeviceLocal,
                    b == &pooled_ ? "pooled lists" : "shadow pooled lists");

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
  // The cull's scratch, shared by the view's and the sun's culls (one after the other).
  classes_ = vk::Buffer(ctx, std::max<VkDeviceSize>(characters_, 1) * sizeof(uint32_t),
                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "cull classes");
  cull_groups_ = vk::Buffer(ctx, cull_group_bytes(characters_, static_cast<int>(meshes.size())),
                            VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "cull group counts");
  discs_ = vk::Buffer(ctx, sizeof(gpu::DrawCommand) + VkDeviceSize(characters_) * sizeof(uint32_t),
                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                          VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      vk::MemoryUse::DeviceLocal, "contact discs");
  for (uint32_t s = 0; s < desc.frames_in_flight; ++s) {
    cull_params_.emplace_back(ctx, sizeof(gpu::CullParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, vk::MemoryUse::Upload,
                              "cull parameters");
    shadow_cull_params_.emplace_back(ctx, sizeof(gpu::CullParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                     vk::MemoryUse::Upload, "shadow cull parameters");
    stats_.emplace_back(ctx, 2 * lists * sizeof(gpu::DrawIndexedCommand), VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                        vk::MemoryUse::Readback, "LOD counts");
    std::memset(stats_.back().mapped(), 0, stats_.back().size());
  }

  // Culling pass.
  const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
  const std::vector<vk::DescriptorBinding> cull_bindings = {
      {gpu::kCullBindingParams, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cs},
      {gpu::kCullBindingBounds, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kCullBindingDraws, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kCullBindingVisible, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kCullBindingSkinCounters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kCullBindingPooledDraws, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kCullBindingPooled, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kCullBindingSkinJobs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kCullBindingListInfo, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kCullBindingDiscs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kCullBindingClasses, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kCullBindingGroups, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs}};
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
           {gpu::kCullBindingVisible, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, (sun ? shadow_visible_ : visible_).get()},
           {gpu::kCullBindingSkinCounters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, skin_counters_.get()},
           {gpu::kCullBindingPooledDraws, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
            (sun ? shadow_pooled_draws_ : pooled_draws_).get()},
           {gpu::kCullBindingPooled, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, (sun ? shadow_pooled_ : pooled_).get()},
           {gpu::kCullBindingSkinJobs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, skin_jobs_.get()},
           {gpu::kCullBindingListInfo, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, list_info_.get()},
           {gpu::kCullBindingDiscs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, discs_.get()},
           {gpu::kCullBindingClasses, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, classes_.get()},
           {gpu::kCullBindingGroups, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cull_groups_.get()}});
      (sun ? shadow_cull_sets_ : cull_sets_).push_back(set);
    }
  }
  cull_pipeline_layout_ = vk::create_pipeline_layout(ctx, {cull_layout_.get()}, 0, 0);
  cull_pipeline_ = vk::create_compute_pipeline(ctx, "anim_cull.comp", cull_pipeline_layout_);
  cull_scan_pipeline_ = vk::create_compute_pipeline(ctx, "anim_cull_scan.comp", cull_pipeline_layout_);
  cull_scatter_pipeline_ = vk::create_compute_pipeline(ctx, "anim_cull_scatter.comp", cull_pipeline_layout_);
  if (pool_capacity_ > 0)
    select_pipeline_ = vk::create_compute_pipeline(ctx, "anim_skin_select.comp", cull_pipeline_layout_);

  // Compute skinning pass: one set (the pool and the jobs of both culls).
  const std::vector<vk::DescriptorBinding> skin_bindings = {
      {gpu::kSkinBindingVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kSkinBindingSkins, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kSkinBindingJobs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kSkinBindingListInfo, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kSkinBindingPool, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs},
      {gpu::kSkinBindingCounters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs}};
  skin_layout_ = vk::create_descriptor_set_layout(ctx, skin_bindings);
  skin_pool_ = vk::create_descriptor_pool(ctx, skin_bindings, 1);
  skin_set_ = vk::allocate_descriptor_set(ctx, skin_pool_, skin_layout_);
  vk::write_descriptors(ctx, skin_set_,
                        {{gpu::kSkinBindingVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vertices_.get()},
                         {gpu::kSkinBindingSkins, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, animation.skin_buffer()},
                         {gpu::kSkinBindingJobs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, skin_jobs_.get()},
                         {gpu::kSkinBindingListInfo, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, list_info_.get()},
                         {gpu::kSkinBindingPool, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pool_.get()},
                         {gpu::kSkinBindingCounters, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, skin_counters_.get()}});
  skin_pipeline_layout_ = vk::create_pipeline_layout(ctx, {skin_layout_.get()}, sizeof(gpu::SkinPush), cs);

  // Draw pass.
  const VkShaderStageFlags vf = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  const VkShaderStageFlags vs = VK_SHADER_STAGE_VERTEX_BIT;
  const std::vector<vk::DescriptorBinding> draw_bindings = {
      {gpu::kBindingFrameUniforms, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, vf},
      {gpu::kBindingVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vs},
      {gpu::kBindingSkinMatrices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vs},
      {gpu::kBindingInstances, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vs},
      {gpu::kDrawBindingVisible, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vs},
      {gpu::kBindingShadowMap, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, vf},  // vertex: the vertex-lit levels
      {gpu::kDrawBindingBounds, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vs},
      {gpu::kDrawBindingPooled, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vs},
      {gpu::kDrawBindingSkinned, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vs},
      {gpu::kDrawBindingDiscs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vs}};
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
           {gpu::kDrawBindingBounds, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, animation.bounds_buffer()},
           {gpu::kDrawBindingPooled, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, (sun ? shadow_pooled_ : pooled_).get()},
           {gpu::kDrawBindingSkinned, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, pool_.get()},
           {gpu::kDrawBindingDiscs, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, discs_.get()}});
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
  if (pooling) {
    pd.vertex_specialization = {{0, influences}, {3, 1}};
    pooled_pipeline_ = vk::create_graphics_pipeline(ctx, pd);
    skin_pipeline_ = vk::create_compute_pipeline(ctx, "anim_skin.comp", skin_pipeline_layout_, {{0, influences}});
  }
  if (texture_pool_) {
    pd.fragment_shader = "character_textured.frag";
    pd.vertex_specialization = {{0, influences}, {2, 1}};
    textured_pipeline_ = vk::create_graphics_pipeline(ctx, pd);
    if (pooling) {
      pd.vertex_specialization = {{0, influences}, {2, 1}, {3, 1}};
      pooled_textured_pipeline_ = vk::create_graphics_pipeline(ctx, pd);
    }
  }

  // The vertex-lit levels of detail (kVertexLitLevels): [textured][pooled].
  for (uint32_t textured = 0; textured < (texture_pool_ ? 2u : 1u); ++textured) {
    for (uint32_t pooled = 0; pooled < (pooling ? 2u : 1u); ++pooled) {
      pd.fragment_shader = textured ? "character_textured_vertex_lit.frag" : "character_vertex_lit.frag";
      pd.vertex_shader = "character_gpu_lit.vert";
      pd.vertex_specialization = {{0, influences}, {2, textured}, {3, pooled}};
      vertex_lit_pipelines_[textured][pooled] = vk::create_graphics_pipeline(ctx, pd);
    }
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
  if (pooling) {
    sd.vertex_specialization = {{0, influences}, {1, 1}, {3, 1}};
    pooled_shadow_pipeline_ = vk::create_graphics_pipeline(ctx, sd);
  }

  vk::GraphicsPipelineDesc cd;  // contact discs: into the alpha the ground multiplies by, depth not written
  cd.layout = draw_pipeline_layout_;
  cd.color_format = desc.color_format;
  cd.depth_format = desc.depth_format;
  cd.samples = desc.samples;
  cd.vertex_shader = "contact_shadow.vert";
  cd.fragment_shader = "contact_shadow.frag";
  cd.cull_mode = VK_CULL_MODE_NONE;
  cd.depth_write = false;
  cd.blend = vk::GraphicsPipelineDesc::Blend::DarkenAlpha;
  contact_pipeline_ = vk::create_graphics_pipeline(ctx, cd);
  vk::GraphicsPipelineDesc gd = cd;  // the ground (CrowdRenderer's shaders), times the discs' alpha
  gd.vertex_shader = "ground.vert";
  gd.fragment_shader = "ground.frag";
  gd.depth_write = true;
  gd.blend = vk::GraphicsPipelineDesc::Blend::TimesDestAlpha;
  ground_pipeline_ = vk::create_graphics_pipeline(ctx, gd);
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
  p.lod2_px = rule_.lod2_px;
  p.characters = characters_;
  p.meshes = static_cast<uint32_t>(textured_.size());
  p.pool_capacity = pool_capacity_;
  p.discs = glm::uvec4(1u, 0u, 0u, 0u);
  *cull_params_.at(slot).mapped_as<gpu::CullParams>() = p;
  p.discs = glm::uvec4(0u);
  // The sun's casters (shadow_caster_rule): inside the shadow map's box, one level coarser.
  const VisibilityRule casters = shadow_caster_rule(rule_, sun.planes);
  for (int i = 0; i < 6; ++i) p.planes[i] = casters.planes[i];
  p.lod = glm::vec4(casters.lod0_px, casters.lod1_px, casters.character_height, casters.radius);
  p.lod2_px = casters.lod2_px;
  p.characters = look.shadows ? characters_ : 0;
  *shadow_cull_params_.at(slot).mapped_as<gpu::CullParams>() = p;
}

void AnimatedCrowdRenderer::record_cull(VkCommandBuffer cmd, uint32_t slot, vk::TimestampPool* timestamps,
                                        uint32_t culled_stamp) {
  // The previous frame's indirect reads, list and pool reads (draws, skinning) before this frame
  // rewrites them.
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT |
                              VK_PIPELINE_STAGE_2_TRANSFER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                     0, VK_PIPELINE_STAGE_2_TRANSFER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 0);
  const VkDeviceSize template_bytes = draw_template_.size() * sizeof(gpu::DrawIndexedCommand);
  vkCmdUpdateBuffer(cmd, draws_.get(), 0, template_bytes, draw_template_.data());
  vkCmdUpdateBuffer(cmd, shadow_draws_.get(), 0, template_bytes, draw_template_.data());
  const gpu::DrawCommand no_discs{6, 0, 0, 0};  // six vertices per disc
  vkCmdUpdateBuffer(cmd, discs_.get(), 0, sizeof(no_discs), &no_discs);
  const bool pooling = pool_capacity_ > 0;
  if (pooling) {
    vkCmdUpdateBuffer(cmd, pooled_draws_.get(), 0, template_bytes, pooled_template_.data());
    vkCmdUpdateBuffer(cmd, shadow_pooled_draws_.get(), 0, template_bytes, pooled_template_.data());
    const gpu::SkinCounters zero{0, 1, 1, 0};
    vkCmdUpdateBuffer(cmd, skin_counters_.get(), 0, sizeof(zero), &zero);
  }
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT);
  // The view's cull first, so that it gets the pool's room before the shadow's; the two share
  // the pool's counters and the cull's scratch. Each is three passes (shaders/anim_cull.glsl),
  // each reading what the one before wrote.
  const uint32_t groups = (characters_ + gpu::kCullWorkgroup - 1) / gpu::kCullWorkgroup;
  bool first = true;
  for (VkDescriptorSet set : {cull_sets_.at(slot), shadow_cull_sets_.at(slot)}) {
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, cull_pipeline_layout_, 0, 1, &set, 0, nullptr);
    for (const auto& [pipeline, count] : {std::pair{cull_pipeline_.get(), groups}, std::pair{cull_scan_pipeline_.get(), 1u},
                                          std::pair{cull_scatter_pipeline_.get(), groups}}) {
      if (!first)
        vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                           VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT,
                           VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                           VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT);
      first = false;
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
      vkCmdDispatch(cmd, count, 1, 1);
    }
  }
  if (pooling) {
    // One kind of draw per frame, for the view's lists and the sun's.
    vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, select_pipeline_);
    for (VkDescriptorSet set : {cull_sets_.at(slot), shadow_cull_sets_.at(slot)}) {
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, cull_pipeline_layout_, 0, 1, &set, 0, nullptr);
      vkCmdDispatch(cmd, 1, 1, 1);
    }
  }
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT |
                         VK_PIPELINE_STAGE_2_TRANSFER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                     VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
  if (timestamps) timestamps->write(cmd, culled_stamp, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
  if (pooling) record_skinning(cmd);
}

void AnimatedCrowdRenderer::record_skinning(VkCommandBuffer cmd) const {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, skin_pipeline_);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, skin_pipeline_layout_, 0, 1, &skin_set_, 0, nullptr);
  const gpu::SkinPush push{static_cast<uint32_t>(joint_count_), pool_capacity_, 0, 0};
  vkCmdPushConstants(cmd, skin_pipeline_layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
  vkCmdDispatchIndirect(cmd, skin_counters_.get(), 0);
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT | VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                     VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
}

void AnimatedCrowdRenderer::record_draws(VkCommandBuffer cmd, bool shadow) const {
  vkCmdBindIndexBuffer(cmd, indices_.get(), 0, VK_INDEX_TYPE_UINT32);
  const vk::Buffer& draws = shadow ? shadow_draws_ : draws_;
  const vk::Buffer& pooled = shadow ? shadow_pooled_draws_ : pooled_draws_;
  for (uint32_t m = 0; m < textured_.size(); ++m) {
    // Vertex-skinned draws, then (with the pool) the pooled ones; the texture set stays bound
    // across the pipeline change (same layout).
    for (const bool from_pool : {false, true}) {
      if (from_pool && pool_capacity_ == 0) break;
      VkPipeline per_pixel = VK_NULL_HANDLE, per_vertex = VK_NULL_HANDLE;
      if (shadow) {
        per_pixel = per_vertex = from_pool ? pooled_shadow_pipeline_ : shadow_pipeline_;
      } else {
        per_pixel = textured_[m] ? (from_pool ? pooled_textured_pipeline_ : textured_pipeline_)
                                 : (from_pool ? pooled_pipeline_ : draw_pipeline_);
        per_vertex = vertex_lit_pipelines_[textured_[m]][from_pool ? 1 : 0];
      }
      vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, per_pixel);
      if (!shadow && textured_[m] && !from_pool)
        vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, draw_pipeline_layout_, 1, 1, &texture_sets_[m],
                                0, nullptr);
      VkPipeline bound = per_pixel;
      for (uint32_t k = 0; k < gpu::kLodLevels; ++k) {
        const VkPipeline p = (vertex_lit_levels_ >> k) & 1u ? per_vertex : per_pixel;
        if (p != bound) vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, bound = p);
        const uint32_t list = m * gpu::kLodLevels + k;
        const gpu::AnimatedDrawPush push{static_cast<uint32_t>(joint_count_), list * characters_,
                                         static_cast<uint32_t>(draw_template_[list].vertex_offset), 0,
                                         base_color_factors_[m]};
        vkCmdPushConstants(cmd, draw_pipeline_layout_, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(push), &push);
        vkCmdDrawIndexedIndirect(cmd, (from_pool ? pooled : draws).get(), list * sizeof(gpu::DrawIndexedCommand), 1,
                                 sizeof(gpu::DrawIndexedCommand));
      }
    }
  }
}

void AnimatedCrowdRenderer::draw(VkCommandBuffer cmd, uint32_t slot) const {
  VkDescriptorSet set = draw_sets_.at(slot);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, draw_pipeline_layout_, 0, 1, &set, 0, nullptr);
  // The view's contact discs (its cull listed them) into the cleared alpha (1), then the ground
  // times that alpha, then the characters.
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, contact_pipeline_);
  vkCmdDrawIndirect(cmd, discs_.get(), 0, 1, sizeof(gpu::DrawCommand));
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, ground_pipeline_);
  vkCmdDraw(cmd, 6, 1, 0, 0);
  record_draws(cmd, false);
}

void AnimatedCrowdRenderer::draw_shadow(VkCommandBuffer cmd, uint32_t slot) const {
  VkDescriptorSet set = shadow_draw_sets_.at(slot);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, draw_pipeline_layout_, 0, 1, &set, 0, nullptr);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, shadow_pipeline_);
  record_draws(cmd, true);
}

void AnimatedCrowdRenderer::record_stats(VkCommandBuffer cmd, uint32_t slot) {
  const VkBufferCopy copy{0, 0, draws_.size()}, pooled{0, draws_.size(), pooled_draws_.size()};
  vkCmdCopyBuffer(cmd, draws_.get(), stats_.at(slot).get(), 1, &copy);
  if (pool_capacity_ > 0) vkCmdCopyBuffer(cmd, pooled_draws_.get(), stats_.at(slot).get(), 1, &pooled);
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                     VK_ACCESS_2_HOST_READ_BIT);
}

// The stats hold the view's vertex-skinned draws, then its pooled ones (zero from the memset at
// creation when the pool is off; anim_skin_select.comp empties one kind every frame).
std::array<uint32_t, gpu::kLodLevels> AnimatedCrowdRenderer::lod_counts(uint32_t slot) const {
  std::array<uint32_t, gpu::kLodLevels> out = pooled_counts(slot);
  const auto* d = stats_.at(slot).mapped_as<const gpu::DrawIndexedCommand>();
  for (uint32_t list = 0; list < textured_.size() * gpu::kLodLevels; ++list)
    out[list % gpu::kLodLevels] += d[list].instance_count;
  return out;
}

std::array<uint32_t, gpu::kLodLevels> AnimatedCrowdRenderer::pooled_counts(uint32_t slot) const {
  const vk::Buffer& b = stats_.at(slot);
  b.invalidate(ctx_);
  const uint32_t lists = static_cast<uint32_t>(textured_.size()) * gpu::kLodLevels;
  const auto* d = b.mapped_as<const gpu::DrawIndexedCommand>() + lists;
  std::array<uint32_t, gpu::kLodLevels> out{};
  for (uint32_t list = 0; list < lists; ++list) out[list % gpu::kLodLevels] += d[list].instance_count;
  return out;
}

namespace {

// Copies `buffers` (whole) to the host after the device is idle.
std::vector<std::vector<uint8_t>> read_back(const vk::Context& ctx, std::initializer_list<const vk::Buffer*> buffers) {
  VK_CHECK(vkDeviceWaitIdle(ctx.device()));
  VkDeviceSize total = 0;
  for (const vk::Buffer* b : buffers) total += b->size();
  vk::Buffer rb(ctx, total, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUse::Readback, "renderer readback");
  vk::submit_one_shot(ctx, [&](VkCommandBuffer cmd) {
    VkDeviceSize at = 0;
    for (const vk::Buffer* b : buffers) {
      const VkBufferCopy c{0, at, b->size()};
      vkCmdCopyBuffer(cmd, b->get(), rb.get(), 1, &c);
      at += b->size();
    }
    vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  });
  rb.invalidate(ctx);
  std::vector<std::vector<uint8_t>> out;
  const auto* bytes = rb.mapped_as<const uint8_t>();
  for (const vk::Buffer* b : buffers) {
    out.emplace_back(bytes, bytes + b->size());
    bytes += b->size();
  }
  return out;
}

template <class T>
const T* as(const std::vector<uint8_t>& bytes) {
  return reinterpret_cast<const T*>(bytes.data());
}

}  // namespace

std::vector<uint32_t> AnimatedCrowdRenderer::visible(int lod, int mesh) const {
  const auto b = read_back(ctx_, {&visible_, &draws_, &pooled_, &pooled_draws_});
  const size_t list = size_t(mesh) * gpu::kLodLevels + size_t(lod);
  const uint32_t* v = as<uint32_t>(b[0]) + list * characters_;
  std::vector<uint32_t> out(v, v + as<gpu::DrawIndexedCommand>(b[1])[list].instance_count);
  if (pool_capacity_ > 0) {
    const gpu::PooledInstance* p = as<gpu::PooledInstance>(b[2]) + list * characters_;
    for (uint32_t k = 0; k < as<gpu::DrawIndexedCommand>(b[3])[list].instance_count; ++k) out.push_back(p[k].character);
  }
  return out;
}

AnimatedCrowdRenderer::PooledSnapshot AnimatedCrowdRenderer::pooled_snapshot() const {
  PooledSnapshot s;
  if (pool_capacity_ == 0) return s;
  const auto b = read_back(ctx_, {&pooled_, &pooled_draws_, &pool_});
  for (uint32_t list = 0; list < textured_.size() * gpu::kLodLevels; ++list) {
    const gpu::PooledInstance* p = as<gpu::PooledInstance>(b[0]) + size_t(list) * characters_;
    for (uint32_t k = 0; k < as<gpu::DrawIndexedCommand>(b[1])[list].instance_count; ++k) {
      s.instances.push_back(p[k]);
      s.lists.push_back(list);
    }
  }
  const float* f = as<float>(b[2]);
  s.skinned.assign(f, f + b[2].size() / sizeof(float));
  return s;
}

VkDeviceSize AnimatedCrowdRenderer::cull_group_bytes(uint32_t characters, int meshes) {
  const VkDeviceSize groups = (VkDeviceSize(characters) + gpu::kCullWorkgroup - 1) / gpu::kCullWorkgroup;
  const VkDeviceSize columns = VkDeviceSize(meshes) * gpu::kLodLevels + gpu::kCullExtraColumns;
  return sizeof(glm::uvec4) + std::max<VkDeviceSize>(groups, 1) * columns * sizeof(uint32_t);
}

size_t AnimatedCrowdRenderer::bytes_per_character(int meshes) {
  const size_t lists = size_t(meshes) * gpu::kLodLevels;
  return 2 * lists * (sizeof(uint32_t) + sizeof(gpu::PooledInstance)) + sizeof(gpu::InstanceData) +
         sizeof(uint32_t) +  // the contact disc list
         sizeof(uint32_t) +  // the cull's classes
         ((lists + gpu::kCullExtraColumns) * sizeof(uint32_t) + gpu::kCullWorkgroup - 1) /
             gpu::kCullWorkgroup;  // its group counts, rounded up
}

}  // namespace crowdsynth
