// AnimatedCrowdRenderer's per-frame work: the cull's parameters, the culls and the skinning, the
// draws, and the readbacks of the counts and lists (construction: animated_crowd_renderer.cpp).
#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "render/animated_crowd_renderer.h"
#include "anim/crowd_animation.h"
#include "gpu/gpu_crowd_animation.h"
#include "vk/check.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/timestamps.h"

namespace crowdsynth {

// The ground the characters' shadows can reach: the box of their ground points (the controls as
// the animation last took them), widened by half their reach (limbs, a step ahead of the root,
// the root's own motion within the frame) and by the shadow map's filter (4 x 4 texels and the
// normal offset: 0.5 m covers texels up to 6 cm), and stretched away from the sun by the shadow
// of their highest point (reach_). Anywhere when the sun is at the horizon.
glm::vec4 AnimatedCrowdRenderer::shadow_receivers(glm::vec3 sun_direction) const {
  const glm::vec3 l = glm::normalize(sun_direction);
  if (!(l.y > 1e-3f)) return CrowdRenderer::kAnywhere;
  glm::vec2 lo(INFINITY), hi(-INFINITY);
  for (const CharacterControl& c : animation_.controls()) {
    lo = glm::min(lo, c.position);
    hi = glm::max(hi, c.position);
  }
  if (!(lo.x <= hi.x)) return glm::vec4(1.0f, 1.0f, -1.0f, -1.0f);  // no characters: nowhere
  const float margin = 0.5f * reach_ + 0.5f;
  lo -= margin;
  hi += margin;
  const glm::vec2 offset = -glm::vec2(l.x, l.z) / l.y * reach_;
  return glm::vec4(glm::min(lo, lo + offset), glm::max(hi, hi + offset));
}

void AnimatedCrowdRenderer::set_frame(uint32_t slot, const Camera& camera, uint32_t width, uint32_t height,
                                      const SceneLook& look) {
  const float aspect = float(width) / float(height);
  // Shadows off, or nothing within the shadow distance (AnimatedCrowdOptions::
  // skip_unreached_shadows: every point drawn is farther from the camera than its height above
  // the highest of them): the sun's visibility is 1 everywhere, and the map is not looked up.
  const bool out_of_reach =
      skip_unreached_shadows_ && camera.position.y - reach_ > sun_shadow_distance(camera, look.shadow_distance);
  const bool in_reach = look.shadows && !out_of_reach;
  if (!in_reach && !unshadowed_.plain) unshadowed_ = create_view_pipelines(false);
  slots_.at(slot).shadows_in_reach = in_reach;
  const SunShadow sun = base_.set_frame(slot, camera, width, height, look,
                                        skip_unreached_shadows_ ? shadow_receivers(look.sun_direction)
                                                                : CrowdRenderer::kAnywhere);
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
  p.pool_capacity = skin_pool_.capacity();
  p.discs = glm::uvec4(1u, 0u, 0u, 0u);
  *slots_.at(slot).view.params.mapped_as<gpu::CullParams>() = p;
  p.discs = glm::uvec4(0u);
  // The sun's casters (shadow_caster_rule): inside the shadow map's box, one level coarser.
  const VisibilityRule casters = shadow_caster_rule(rule_, sun.planes);
  for (int i = 0; i < 6; ++i) p.planes[i] = casters.planes[i];
  p.lod = glm::vec4(casters.lod0_px, casters.lod1_px, casters.character_height, casters.radius);
  p.lod2_px = casters.lod2_px;
  p.characters = in_reach ? characters_ : 0;
  *slots_.at(slot).sun.params.mapped_as<gpu::CullParams>() = p;
}

void AnimatedCrowdRenderer::record_cull(VkCommandBuffer cmd, uint32_t slot, vk::TimestampPool* timestamps,
                                        uint32_t culled_stamp) {
  // The previous frame's indirect reads, list and pool reads (draws, skinning) before this frame
  // rewrites them.
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT |
                              VK_PIPELINE_STAGE_2_TRANSFER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                     0, VK_PIPELINE_STAGE_2_TRANSFER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 0);
  const bool pooling = skin_pool_.capacity() > 0;
  const std::span<const gpu::DrawIndexedCommand> pooled =
      pooling ? std::span<const gpu::DrawIndexedCommand>(pooled_template_) : std::span<const gpu::DrawIndexedCommand>();
  view_.record_reset(cmd, draw_template_, pooled);
  sun_.record_reset(cmd, draw_template_, pooled);
  const gpu::DrawCommand no_discs{6, 0, 0, 0};  // six vertices per disc
  vkCmdUpdateBuffer(cmd, discs_.get(), 0, sizeof(no_discs), &no_discs);
  skin_pool_.record_reset(cmd);
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT);
  const FrameSlot& s = slots_.at(slot);
  record_culls(cmd, s);
  if (pooling) {
    // One kind of draw per frame, for the view's lists and the sun's.
    vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT);
    vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, select_pipeline_);
    for (VkDescriptorSet set : {s.view.cull_set, s.sun.cull_set}) {
      vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, cull_pipeline_layout_, 0, 1, &set, 0, nullptr);
      vkCmdDispatch(cmd, 1, 1, 1);
    }
  }
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT |
                         VK_PIPELINE_STAGE_2_TRANSFER_BIT | VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                     VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT | VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_TRANSFER_READ_BIT);
  if (timestamps) timestamps->write(cmd, culled_stamp, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
  skin_pool_.record_skinning(cmd);
}

// The view's cull first, so that it gets the pool's room before the shadow's; the two share the
// pool's counters and the cull's scratch. Each is three passes (shaders/anim_cull.glsl), each
// reading what the one before wrote.
void AnimatedCrowdRenderer::record_culls(VkCommandBuffer cmd, const FrameSlot& slot) const {
  const uint32_t groups = (characters_ + gpu::kCullWorkgroup - 1) / gpu::kCullWorkgroup;
  const std::pair<VkPipeline, uint32_t> passes[] = {
      {cull_pipeline_.get(), groups}, {cull_scan_pipeline_.get(), 1u}, {cull_scatter_pipeline_.get(), groups}};
  bool first = true;
  for (VkDescriptorSet set : {slot.view.cull_set, slot.sun.cull_set}) {
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, cull_pipeline_layout_, 0, 1, &set, 0, nullptr);
    for (const auto& [pipeline, count] : passes) {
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
}

void AnimatedCrowdRenderer::record_draws(VkCommandBuffer cmd, bool shadow, bool shadowed) const {
  const ViewPipelines& view = shadowed ? shadowed_ : unshadowed_;
  vkCmdBindIndexBuffer(cmd, indices_.get(), 0, VK_INDEX_TYPE_UINT32);
  const vk::Buffer& draws = lists(shadow).draws;
  const vk::Buffer& pooled = lists(shadow).pooled_draws;
  for (uint32_t m = 0; m < textured_.size(); ++m) {
    // Vertex-skinned draws, then (with the pool) the pooled ones; the texture set stays bound
    // across the pipeline change (same layout).
    for (const bool from_pool : {false, true}) {
      if (from_pool && skin_pool_.capacity() == 0) break;
      VkPipeline per_pixel = VK_NULL_HANDLE, per_vertex = VK_NULL_HANDLE;
      if (shadow) {
        per_pixel = per_vertex = from_pool ? pooled_shadow_pipeline_ : shadow_pipeline_;
      } else {
        per_pixel = textured_[m] ? (from_pool ? view.pooled_textured : view.textured)
                                 : (from_pool ? view.pooled : view.plain);
        per_vertex = view.vertex_lit[textured_[m]][from_pool ? 1 : 0];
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
  VkDescriptorSet set = slots_.at(slot).view.draw_set;
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, draw_pipeline_layout_, 0, 1, &set, 0, nullptr);
  // The view's contact discs (its cull listed them) into the cleared alpha (1), then the ground
  // times that alpha, then the characters.
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, contact_pipeline_);
  vkCmdDrawIndirect(cmd, discs_.get(), 0, 1, sizeof(gpu::DrawCommand));
  // Out of the shadows' reach the ground's near cell too is drawn without the lookups (its cells
  // stay where they are, so that every pixel is the same).
  const bool in_reach = slots_.at(slot).shadows_in_reach;
  draw_ground(cmd, in_reach ? ground_pipeline_ : ground_far_pipeline_, ground_far_pipeline_);
  record_draws(cmd, false, in_reach);
}

void AnimatedCrowdRenderer::draw_shadow(VkCommandBuffer cmd, uint32_t slot) const {
  VkDescriptorSet set = slots_.at(slot).sun.draw_set;
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, draw_pipeline_layout_, 0, 1, &set, 0, nullptr);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, shadow_pipeline_);
  record_draws(cmd, true);
}

void AnimatedCrowdRenderer::record_stats(VkCommandBuffer cmd, uint32_t slot) {
  const VkBuffer stats = slots_.at(slot).stats.get();
  const VkBufferCopy copy{0, 0, view_.draws.size()}, pooled{0, view_.draws.size(), view_.pooled_draws.size()};
  vkCmdCopyBuffer(cmd, view_.draws.get(), stats, 1, &copy);
  if (skin_pool_.capacity() > 0) vkCmdCopyBuffer(cmd, view_.pooled_draws.get(), stats, 1, &pooled);
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                     VK_ACCESS_2_HOST_READ_BIT);
}

// The stats hold the view's vertex-skinned draws, then its pooled ones (zero from the memset at
// creation when the pool is off; anim_skin_select.comp empties one kind every frame).
std::array<uint32_t, gpu::kLodLevels> AnimatedCrowdRenderer::lod_counts(uint32_t slot) const {
  std::array<uint32_t, gpu::kLodLevels> out = pooled_counts(slot);
  const auto* d = slots_.at(slot).stats.mapped_as<const gpu::DrawIndexedCommand>();
  for (uint32_t list = 0; list < textured_.size() * gpu::kLodLevels; ++list)
    out[list % gpu::kLodLevels] += d[list].instance_count;
  return out;
}

std::array<uint32_t, gpu::kLodLevels> AnimatedCrowdRenderer::pooled_counts(uint32_t slot) const {
  const vk::Buffer& b = slots_.at(slot).stats;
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
  const auto b = read_back(ctx_, {&view_.visible, &view_.draws, &view_.pooled, &view_.pooled_draws});
  const size_t list = size_t(mesh) * gpu::kLodLevels + size_t(lod);
  const uint32_t* v = as<uint32_t>(b[0]) + list * characters_;
  std::vector<uint32_t> out(v, v + as<gpu::DrawIndexedCommand>(b[1])[list].instance_count);
  if (skin_pool_.capacity() > 0) {
    const gpu::PooledInstance* p = as<gpu::PooledInstance>(b[2]) + list * characters_;
    for (uint32_t k = 0; k < as<gpu::DrawIndexedCommand>(b[3])[list].instance_count; ++k) out.push_back(p[k].character);
  }
  return out;
}

AnimatedCrowdRenderer::PooledSnapshot AnimatedCrowdRenderer::pooled_snapshot() const {
  PooledSnapshot s;
  if (skin_pool_.capacity() == 0) return s;
  const auto b = read_back(ctx_, {&view_.pooled, &view_.pooled_draws, &skin_pool_.vertices()});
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

}  // namespace crowdsynth
