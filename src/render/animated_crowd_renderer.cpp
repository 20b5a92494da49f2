#include "render/animated_crowd_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <stdexcept>

#include "gpu/gpu_crowd_animation.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace crowdsynth {

static_assert(sizeof(gpu::CullParams) == 6 * 16 + 2 * 16 + 16 + 16);
static_assert(sizeof(gpu::DrawCommand) == sizeof(VkDrawIndirectCommand));
static_assert(sizeof(gpu::DrawIndexedCommand) == sizeof(VkDrawIndexedIndirectCommand));
static_assert(sizeof(gpu::AnimatedDrawPush) == 32);
static_assert(offsetof(gpu::AnimatedDrawPush, base_color_factor) == 16);
static_assert(sizeof(gpu::PackedSkinVertex) == 32);
static_assert(sizeof(gpu::PooledInstance) == 8 && sizeof(gpu::ListInfo) == 8);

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
      animation_(animation),
      characters_(static_cast<uint32_t>(animation.count())),
      joint_count_(base.joint_count()),
      vertex_lit_levels_(options.vertex_lit_levels),
      desc_(desc),
      skip_unreached_shadows_(options.skip_unreached_shadows) {
  if (tints.size() != characters_) throw std::invalid_argument("one tint per character is needed");
  const PackedCrowdMeshes packed = pack_crowd_meshes(meshes);
  upload_meshes(packed);
  const uint32_t capacity =
      options.skinning == CrowdSkinning::Compute
          ? SkinPool::capacity_for(ctx, packed.lists, characters_, options.pool_vertices,
                                   AnimatedCrowdOptions::kDefaultPoolVertices)
          : 0;
  skin_pool_ = SkinPool(ctx, capacity, characters_, vertices_.get(), list_info_.get(), animation.skin_buffer(),
                        packed.influences, joint_count_);
  const uint32_t lists = static_cast<uint32_t>(packed.lists.size());
  view_ = CullLists(ctx, lists, characters_, capacity > 0, "view");
  sun_ = CullLists(ctx, lists, characters_, capacity > 0, "shadow");
  create_textures(meshes);
  create_cull_buffers(tints, desc.frames_in_flight);
  create_cull_sets(animation);
  create_draw_sets(animation);
  influences_ = packed.influences;
  shadowed_ = create_view_pipelines(true);
  create_shadow_and_ground_pipelines(desc, packed.influences);
  // The highest point a character reaches (AnimatedCrowdOptions::skip_unreached_shadows): its
  // feet are on the ground and its poses stay within its bind pose's height (sole to head) but
  // for the root's rise of a few centimetres; 1.5 x leaves room for any pose the model makes.
  float tallest = 0.0f;
  for (const CrowdMesh& m : meshes)
    for (const MeshLod& lod : m.lods) {
      float lo = INFINITY, hi = -INFINITY;
      for (const glm::vec3& p : lod.mesh.positions) {
        lo = std::min(lo, p.y);
        hi = std::max(hi, p.y);
      }
      if (hi > lo) tallest = std::max(tallest, hi - lo);
    }
  reach_ = 1.5f * tallest * animation.largest_body_scale();
}

// All meshes' levels in one vertex and one index buffer; list m * kLodLevels + k draws level k
// of mesh m from its offsets.
void AnimatedCrowdRenderer::upload_meshes(const PackedCrowdMeshes& packed) {
  textured_ = packed.textured;
  base_color_factors_ = packed.base_color_factors;
  lod_triangles_ = packed.lod_triangles;
  draw_template_ = packed.draws;
  pooled_template_ = draw_template_;
  for (gpu::DrawIndexedCommand& d : pooled_template_) d.vertex_offset = 0;  // the pool holds each character's own copy
  const VkDeviceSize vertex_bytes = packed.vertices.size() * sizeof(gpu::PackedSkinVertex);
  vertices_ = vk::Buffer(ctx_, vertex_bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal,
                         "LOD vertices");
  vertices_.upload(ctx_, packed.vertices.data(), vertex_bytes);
  const VkDeviceSize index_bytes = packed.indices.size() * sizeof(uint32_t);
  indices_ = vk::Buffer(ctx_, index_bytes, VK_BUFFER_USAGE_INDEX_BUFFER_BIT, vk::MemoryUse::DeviceLocal,
                        "LOD indices");
  indices_.upload(ctx_, packed.indices.data(), index_bytes);
  const VkDeviceSize list_bytes = packed.lists.size() * sizeof(gpu::ListInfo);
  list_info_ = vk::Buffer(ctx_, list_bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal,
                          "LOD list vertices");
  list_info_.upload(ctx_, packed.lists.data(), list_bytes);
}

// Base-colour textures: set 1 of the textured draws, one set per textured mesh.
void AnimatedCrowdRenderer::create_textures(std::span<const CrowdMesh> meshes) {
  const std::vector<vk::DescriptorBinding> texture_bindings = {
      {gpu::kBindingBaseColor, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, VK_SHADER_STAGE_FRAGMENT_BIT}};
  texture_layout_ = vk::create_descriptor_set_layout(ctx_, texture_bindings);
  texture_sets_.assign(meshes.size(), VK_NULL_HANDLE);
  textures_.resize(meshes.size());
  if (std::find(textured_.begin(), textured_.end(), 1) == textured_.end()) return;
  texture_pool_ = vk::create_descriptor_pool(ctx_, texture_bindings, static_cast<uint32_t>(meshes.size()));
  texture_sampler_ = vk::create_sampler(ctx_, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_REPEAT);
  for (size_t m = 0; m < meshes.size(); ++m) {
    if (!textured_[m]) continue;
    const TextureImage& t = *meshes[m].texture;
    vk::ImageDesc id;
    id.width = t.width;
    id.height = t.height;
    id.format = VK_FORMAT_R8G8B8A8_SRGB;
    id.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    id.debug_name = "character base colour";
    textures_[m] = vk::Image(ctx_, id);
    vk::upload_image(ctx_, textures_[m], t.rgba.data(), t.rgba.size());
    texture_sets_[m] = vk::allocate_descriptor_set(ctx_, texture_pool_, texture_layout_);
    vk::write_image_descriptor(ctx_, texture_sets_[m], gpu::kBindingBaseColor, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                               textures_[m].view(), texture_sampler_, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  }
}

// The tints, the cull's scratch (shared by the view's and the sun's culls, one after the other),
// the contact discs and every frame slot's parameters and counts.
void AnimatedCrowdRenderer::create_cull_buffers(std::span<const gpu::InstanceData> tints, uint32_t frames_in_flight) {
  tints_ = vk::Buffer(ctx_, tints.size() * sizeof(gpu::InstanceData), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                      vk::MemoryUse::DeviceLocal, "character tints");
  tints_.upload(ctx_, tints.data(), tints.size() * sizeof(gpu::InstanceData));
  classes_ = vk::Buffer(ctx_, std::max<VkDeviceSize>(characters_, 1) * sizeof(uint32_t),
                        VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, vk::MemoryUse::DeviceLocal, "cull classes");
  cull_groups_ = vk::Buffer(ctx_, cull_group_bytes(characters_, mesh_count()), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                            vk::MemoryUse::DeviceLocal, "cull group counts");
  discs_ = vk::Buffer(ctx_, sizeof(gpu::DrawCommand) + VkDeviceSize(characters_) * sizeof(uint32_t),
                      VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT |
                          VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      vk::MemoryUse::DeviceLocal, "contact discs");
  slots_.resize(frames_in_flight);
  for (FrameSlot& slot : slots_) {
    slot.view.params = vk::Buffer(ctx_, sizeof(gpu::CullParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                  vk::MemoryUse::Upload, "cull parameters");
    slot.sun.params = vk::Buffer(ctx_, sizeof(gpu::CullParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                 vk::MemoryUse::Upload, "shadow cull parameters");
    slot.stats = vk::Buffer(ctx_, 2 * draw_template_.size() * sizeof(gpu::DrawIndexedCommand),
                            VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUse::Readback, "LOD counts");
    std::memset(slot.stats.mapped(), 0, slot.stats.size());
  }
}

// The cull's passes: one set per slot and cull, one layout for the three passes and the selection.
void AnimatedCrowdRenderer::create_cull_sets(const GpuCrowdAnimation& animation) {
  const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
  std::vector<vk::DescriptorBinding> bindings = {{gpu::kCullBindingParams, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cs}};
  for (uint32_t b : {gpu::kCullBindingBounds, gpu::kCullBindingDraws, gpu::kCullBindingVisible,
                     gpu::kCullBindingSkinCounters, gpu::kCullBindingPooledDraws, gpu::kCullBindingPooled,
                     gpu::kCullBindingSkinJobs, gpu::kCullBindingListInfo, gpu::kCullBindingDiscs,
                     gpu::kCullBindingClasses, gpu::kCullBindingGroups})
    bindings.push_back({b, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs});
  cull_layout_ = vk::create_descriptor_set_layout(ctx_, bindings);
  cull_pool_ = vk::create_descriptor_pool(ctx_, bindings, 2 * static_cast<uint32_t>(slots_.size()));
  for (FrameSlot& slot : slots_) {
    for (const bool sun : {false, true}) {
      CullSlot& cull = sun ? slot.sun : slot.view;
      cull.cull_set = vk::allocate_descriptor_set(ctx_, cull_pool_, cull_layout_);
      write_cull_set(cull.cull_set, cull.params, lists(sun), animation);
    }
  }
  cull_pipeline_layout_ = vk::create_pipeline_layout(ctx_, {cull_layout_.get()}, 0, 0);
  cull_pipeline_ = vk::create_compute_pipeline(ctx_, "anim_cull.comp", cull_pipeline_layout_);
  cull_scan_pipeline_ = vk::create_compute_pipeline(ctx_, "anim_cull_scan.comp", cull_pipeline_layout_);
  cull_scatter_pipeline_ = vk::create_compute_pipeline(ctx_, "anim_cull_scatter.comp", cull_pipeline_layout_);
  if (skin_pool_.capacity() > 0)
    select_pipeline_ = vk::create_compute_pipeline(ctx_, "anim_skin_select.comp", cull_pipeline_layout_);
}

void AnimatedCrowdRenderer::write_cull_set(VkDescriptorSet set, const vk::Buffer& params, const CullLists& l,
                                           const GpuCrowdAnimation& animation) const {
  const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  vk::write_descriptors(ctx_, set,
                        {{gpu::kCullBindingParams, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, params.get()},
                         {gpu::kCullBindingBounds, storage, animation.bounds_buffer()},
                         {gpu::kCullBindingDraws, storage, l.draws.get()},
                         {gpu::kCullBindingVisible, storage, l.visible.get()},
                         {gpu::kCullBindingSkinCounters, storage, skin_pool_.counters()},
                         {gpu::kCullBindingPooledDraws, storage, l.pooled_draws.get()},
                         {gpu::kCullBindingPooled, storage, l.pooled.get()},
                         {gpu::kCullBindingSkinJobs, storage, skin_pool_.jobs()},
                         {gpu::kCullBindingListInfo, storage, list_info_.get()},
                         {gpu::kCullBindingDiscs, storage, discs_.get()},
                         {gpu::kCullBindingClasses, storage, classes_.get()},
                         {gpu::kCullBindingGroups, storage, cull_groups_.get()}});
}

// The draws: one set per slot and cull (the view's lists or the sun's).
void AnimatedCrowdRenderer::create_draw_sets(const GpuCrowdAnimation& animation) {
  const VkShaderStageFlags vf = VK_SHADER_STAGE_VERTEX_BIT | VK_SHADER_STAGE_FRAGMENT_BIT;
  const VkShaderStageFlags vs = VK_SHADER_STAGE_VERTEX_BIT;
  const VkDescriptorType storage = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  const std::vector<vk::DescriptorBinding> bindings = {
      {gpu::kBindingFrameUniforms, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, vf},
      {gpu::kBindingVertices, storage, vs},
      {gpu::kBindingSkinMatrices, storage, vs},
      {gpu::kBindingInstances, storage, vs},
      {gpu::kDrawBindingVisible, storage, vs},
      {gpu::kBindingShadowMap, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, vf},  // vertex: the vertex-lit levels
      {gpu::kDrawBindingBounds, storage, vs},
      {gpu::kDrawBindingPooled, storage, vs},
      {gpu::kDrawBindingSkinned, storage, vs},
      {gpu::kDrawBindingDiscs, storage, vs}};
  draw_layout_ = vk::create_descriptor_set_layout(ctx_, bindings);
  draw_pool_ = vk::create_descriptor_pool(ctx_, bindings, 2 * static_cast<uint32_t>(slots_.size()));
  const ShadowMap& shadow = base_.shadow_map();
  for (uint32_t s = 0; s < slots_.size(); ++s) {
    for (const bool sun : {false, true}) {
      VkDescriptorSet set = vk::allocate_descriptor_set(ctx_, draw_pool_, draw_layout_);
      vk::write_descriptors(ctx_, set,
                            {{gpu::kBindingFrameUniforms, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, base_.uniform_buffer(s)},
                             {gpu::kBindingVertices, storage, vertices_.get()},
                             {gpu::kBindingSkinMatrices, storage, animation.skin_buffer()},
                             {gpu::kBindingInstances, storage, tints_.get()},
                             {gpu::kDrawBindingVisible, storage, lists(sun).visible.get()},
                             {gpu::kDrawBindingBounds, storage, animation.bounds_buffer()},
                             {gpu::kDrawBindingPooled, storage, lists(sun).pooled.get()},
                             {gpu::kDrawBindingSkinned, storage, skin_pool_.vertices().get()},
                             {gpu::kDrawBindingDiscs, storage, discs_.get()}});
      vk::write_image_descriptor(ctx_, set, gpu::kBindingShadowMap, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                                 shadow.view(), shadow.sampler(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
      (sun ? slots_[s].sun : slots_[s].view).draw_set = set;
    }
  }
  draw_pipeline_layout_ =
      vk::create_pipeline_layout(ctx_, {draw_layout_.get(), texture_layout_.get()}, sizeof(gpu::AnimatedDrawPush), vs);
}

// The view's character pipelines: per pixel (plain and textured, vertex-skinned and pooled) and
// the vertex-lit levels of detail (kVertexLitLevels): [textured][pooled]; `shadowed` false: the
// same without the shadow map's lookups (kShadowed = 0 in the stage that lights).
AnimatedCrowdRenderer::ViewPipelines AnimatedCrowdRenderer::create_view_pipelines(bool shadowed) const {
  const bool pooling = skin_pool_.capacity() > 0;
  const std::vector<vk::SpecializationValue> lookups =
      shadowed ? std::vector<vk::SpecializationValue>{} : std::vector<vk::SpecializationValue>{{8, 0}};
  ViewPipelines v;
  vk::GraphicsPipelineDesc pd;
  pd.layout = draw_pipeline_layout_;
  pd.color_format = desc_.color_format;
  pd.depth_format = desc_.depth_format;
  pd.samples = desc_.samples;
  pd.vertex_shader = "character_gpu.vert";
  pd.vertex_specialization = {{0, influences_}};
  pd.fragment_shader = "character.frag";
  pd.fragment_specialization = lookups;
  v.plain = vk::create_graphics_pipeline(ctx_, pd);
  if (pooling) {
    pd.vertex_specialization = {{0, influences_}, {3, 1}};
    v.pooled = vk::create_graphics_pipeline(ctx_, pd);
  }
  if (texture_pool_) {
    pd.fragment_shader = "character_textured.frag";
    pd.vertex_specialization = {{0, influences_}, {2, 1}};
    v.textured = vk::create_graphics_pipeline(ctx_, pd);
    if (pooling) {
      pd.vertex_specialization = {{0, influences_}, {2, 1}, {3, 1}};
      v.pooled_textured = vk::create_graphics_pipeline(ctx_, pd);
    }
  }
  pd.fragment_specialization = {};  // the vertex-lit levels light in the vertex stage
  for (uint32_t textured = 0; textured < (texture_pool_ ? 2u : 1u); ++textured) {
    for (uint32_t pooled = 0; pooled < (pooling ? 2u : 1u); ++pooled) {
      pd.fragment_shader = textured ? "character_textured_vertex_lit.frag" : "character_vertex_lit.frag";
      pd.vertex_shader = "character_gpu_lit.vert";
      pd.vertex_specialization = {{0, influences_}, {2, textured}, {3, pooled}};
      pd.vertex_specialization.insert(pd.vertex_specialization.end(), lookups.begin(), lookups.end());
      v.vertex_lit[textured][pooled] = vk::create_graphics_pipeline(ctx_, pd);
    }
  }
  return v;
}

void AnimatedCrowdRenderer::create_shadow_and_ground_pipelines(const CrowdRendererDesc& desc, uint32_t influences) {
  vk::GraphicsPipelineDesc sd;
  sd.layout = draw_pipeline_layout_;
  sd.color_format = VK_FORMAT_UNDEFINED;
  sd.depth_format = ShadowMap::kFormat;
  sd.vertex_shader = "character_gpu.vert";
  sd.vertex_specialization = {{0, influences}, {1, 1}};
  sd.cull_mode = VK_CULL_MODE_NONE;
  sd.depth_bias_constant = kShadowBiasConstant;
  sd.depth_bias_slope = kShadowBiasSlope;
  shadow_pipeline_ = vk::create_graphics_pipeline(ctx_, sd);
  if (skin_pool_.capacity() > 0) {
    sd.vertex_specialization = {{0, influences}, {1, 1}, {3, 1}};
    pooled_shadow_pipeline_ = vk::create_graphics_pipeline(ctx_, sd);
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
  contact_pipeline_ = vk::create_graphics_pipeline(ctx_, cd);
  vk::GraphicsPipelineDesc gd = cd;  // the ground (CrowdRenderer's shaders), times the discs' alpha
  gd.vertex_shader = "ground.vert";
  gd.fragment_shader = "ground.frag";
  gd.depth_write = true;
  gd.blend = vk::GraphicsPipelineDesc::Blend::TimesDestAlpha;
  ground_pipeline_ = vk::create_graphics_pipeline(ctx_, gd);
  gd.fragment_specialization = {{8, 0}};
  ground_far_pipeline_ = vk::create_graphics_pipeline(ctx_, gd);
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
