#pragma once
// Draws a crowd animated on the GPU (GpuCrowdAnimation): per frame a culling pass sorts the
// characters into per-LOD visible lists, each in ascending character order, and writes the
// instance counts of the indirect draws (shaders/anim_cull*.comp, CPU twin classify_character).
// With compute skinning (an option, see CrowdSkinning) a visible character also gets room in a
// pool of skinned vertices, one compute dispatch skins every such character's level once
// (shaders/anim_skin.comp) and the draws only fetch the results. With vertex skinning, and in a
// frame whose characters do not all fit into the pool, every character is skinned in the vertex
// shader of every draw (shaders/character_gpu.vert; all or nothing, chosen on the GPU by
// anim_skin_select.comp: shaders/shared/cull_layout.h). Both paths skin with the same function.
// The ground, frame uniforms and light come from the CrowdRenderer it is given.
//
// The sun's shadow pass culls the characters a second time against the shadow map's box (so
// characters outside the view still cast into it; levels of detail by the camera distance as in
// the view) and draws those lists depth-only; draw() adds a soft contact disc under every
// character whose disc is in view (shaders/contact_shadow.*), which darkens the ground.
//
// Per frame: set_frame(), then record_cull() (and optionally record_stats()) before rendering
// starts, draw_shadow() inside the shadow map's pass and draw() inside the main one;
// lod_counts(slot) reads the counts of the slot's last frame once its fence has been waited for.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>

#include "anim/crowd_visibility.h"
#include "anim/mesh_lod.h"
#include "render/camera.h"
#include "render/crowd_mesh_pack.h"
#include "render/crowd_renderer.h"
#include "render/cull_lists.h"
#include "render/skin_pool.h"
#include "shared/cull_layout.h"
#include "vk/buffer.h"
#include "vk/handle.h"
#include "vk/image.h"

namespace crowdsynth {

namespace vk {
class TimestampPool;
}  // namespace vk
class GpuCrowdAnimation;

// How the visible characters are skinned (both measured by `crowdsynth bench`, README).
// Vertex is the default: on lavapipe it is as fast as compute skinning at 10,000 and 100,000
// characters and a few per cent faster at 1,000. Its frames are bound by triangle setup and
// fragments; the vertex shader's skinning is a small part of that. The compute pass costs
// 5-50 ms and the draws do not win it back.
enum class CrowdSkinning {
  Compute,  // once per frame and character into the skinned-vertex pool; the draws fetch them
  Vertex,   // in the vertex shader of every draw (the view's and the shadow map's)
};

struct AnimatedCrowdOptions {
  CrowdSkinning skinning = CrowdSkinning::Vertex;
  // Vertices of the pool; 0: room for every character at its view and shadow levels, at most
  // kDefaultPoolVertices. Always capped so that a frame's skin jobs fit one dispatch
  // (kMaxSkinJobs) and the pool one storage buffer. A frame whose visible characters (view and
  // shadow) need more is skinned in the vertex shader.
  uint32_t pool_vertices = 0;
  static constexpr uint32_t kDefaultPoolVertices = 4u << 20;  // 96 MiB of skinned vertices
  // The levels lit per vertex, bit k for level k (gpu::kVertexLitLevels, README "Benchmark");
  // 0: every level per pixel.
  uint32_t vertex_lit_levels = gpu::kVertexLitLevels;
  // A frame whose camera is higher above the ground than the shadow distance plus the highest
  // point a character can reach (the tallest mesh's bind-pose top x the largest body size x 1.5)
  // has nothing within the shadow distance: its characters and ground are drawn by pipelines that
  // do not look the sun's map up (kShadowed 0, shaders/lighting.glsl) and the sun's cull lists no
  // casters. The image is the same (tests/render/animated_crowd_test.cpp); false: always look up.
  bool skip_unreached_shadows = true;
};

class AnimatedCrowdRenderer {
 public:
  // `lods`: kLodLevels meshes bound to the animation's skeleton (build_mesh_lods); `tints`: one
  // per character. Throws std::invalid_argument for a wrong number of levels or tints.
  AnimatedCrowdRenderer(const vk::Context& ctx, CrowdRenderer& base, const std::vector<MeshLod>& lods,
                        const GpuCrowdAnimation& animation, std::span<const gpu::InstanceData> tints,
                        const CrowdRendererDesc& desc, const AnimatedCrowdOptions& options = {});
  // Several mesh types: character c is drawn with meshes[its body type] (the FK pass writes the
  // type to bounds[c].w; types past the last mesh use the last), one set of indirect draws per
  // mesh. Textured meshes are shaded with character_textured.frag and are not tinted.
  // Throws std::invalid_argument as above, for no meshes, or a texture without uvs.
  AnimatedCrowdRenderer(const vk::Context& ctx, CrowdRenderer& base, std::span<const CrowdMesh> meshes,
                        const GpuCrowdAnimation& animation, std::span<const gpu::InstanceData> tints,
                        const CrowdRendererDesc& desc, const AnimatedCrowdOptions& options = {});

  // Camera and light of `slot` (the base renderer's uniforms) and the culling rule; `rule`
  // overrides the LOD thresholds, radius and character height (its planes/camera are replaced).
  void set_frame(uint32_t slot, const Camera& camera, uint32_t width, uint32_t height, const SceneLook& look);
  VisibilityRule& rule() { return rule_; }
  const VisibilityRule& rule() const { return rule_; }
  // Whether the slot's frame (set_frame) has shadows on and may have something within the shadow
  // distance; false: drawn without the shadow lookups (AnimatedCrowdOptions::skip_unreached_shadows).
  bool shadows_in_reach(uint32_t slot) const { return slots_.at(slot).shadows_in_reach; }

  // Culls (and, with the pool, skins the pooled characters). With `timestamps`, writes stamp
  // `culled_stamp` between the cull and the skinning.
  void record_cull(VkCommandBuffer cmd, uint32_t slot, vk::TimestampPool* timestamps = nullptr,
                   uint32_t culled_stamp = 0);
  void draw(VkCommandBuffer cmd, uint32_t slot) const;
  void draw_shadow(VkCommandBuffer cmd, uint32_t slot) const;
  // Copies the instance counts to the slot's readback buffer (record after record_cull).
  void record_stats(VkCommandBuffer cmd, uint32_t slot);
  // Instances per level in the view in the slot's last frame, summed over the mesh types and
  // both kinds of skinning.
  std::array<uint32_t, gpu::kLodLevels> lod_counts(uint32_t slot) const;
  // Of those, the compute-skinned (pooled) ones per level; all 0 when the frame overflowed the
  // pool (then all were skinned in the vertex shader).
  std::array<uint32_t, gpu::kLodLevels> pooled_counts(uint32_t slot) const;
  // The characters drawn at level `lod` of mesh `mesh` in the view in the last frame, both
  // kinds of skinning (waits for the device; tests).
  std::vector<uint32_t> visible(int lod, int mesh = 0) const;
  // The pooled vertices of the last frame (waits for the device; tests): for each pooled
  // character of the view, its character index, list and kSkinnedFloats floats per vertex.
  struct PooledSnapshot {
    std::vector<gpu::PooledInstance> instances;
    std::vector<uint32_t> lists;  // per instance
    std::vector<float> skinned;   // the whole pool
  };
  PooledSnapshot pooled_snapshot() const;

  CrowdSkinning skinning() const { return skin_pool_.capacity() > 0 ? CrowdSkinning::Compute : CrowdSkinning::Vertex; }
  uint32_t pool_capacity() const { return skin_pool_.capacity(); }
  // Device bytes per character of the renderer's own buffers (visible and pooled lists of the
  // view and the sun, tints, contact discs, the cull's classes and group counts), for `meshes`
  // mesh types.
  static size_t bytes_per_character(int meshes);

  // Triangles per level of mesh 0, and of mesh `mesh`.
  std::array<uint32_t, gpu::kLodLevels> lod_triangles() const { return lod_triangles_.at(0); }
  std::array<uint32_t, gpu::kLodLevels> lod_triangles(int mesh) const { return lod_triangles_.at(mesh); }
  // Mesh types drawn (one set of indirect draws each).
  int mesh_count() const { return static_cast<int>(textured_.size()); }

 private:
  // One cull's state in one frame slot: its parameters and the descriptor sets of the cull and
  // of its draws.
  struct CullSlot {
    vk::Buffer params;  // CullParams
    VkDescriptorSet cull_set = VK_NULL_HANDLE, draw_set = VK_NULL_HANDLE;
  };
  // Everything one frame in flight owns.
  struct FrameSlot {
    CullSlot view, sun;
    vk::Buffer stats;  // the view's draws, then its pooled draws (record_stats)
    bool shadows_in_reach = true;  // set_frame: shadows on, something drawn may be within their distance
  };
  // The view's character pipelines of one kind (with the shadow lookups or without: kShadowed).
  struct ViewPipelines {
    vk::Handle<VkPipeline> plain, textured, pooled, pooled_textured;  // per pixel
    vk::Handle<VkPipeline> vertex_lit[2][2];  // [textured][pooled]: the levels of vertex_lit_levels_
  };

  void upload_meshes(const PackedCrowdMeshes& packed);
  void create_textures(std::span<const CrowdMesh> meshes);
  void create_cull_buffers(std::span<const gpu::InstanceData> tints, uint32_t frames_in_flight);
  void create_cull_sets(const GpuCrowdAnimation& animation);
  void create_draw_sets(const GpuCrowdAnimation& animation);
  void write_cull_set(VkDescriptorSet set, const vk::Buffer& params, const CullLists& lists,
                      const GpuCrowdAnimation& animation) const;
  ViewPipelines create_view_pipelines(bool shadowed) const;
  glm::vec4 shadow_receivers(glm::vec3 sun_direction) const;
  void create_shadow_and_ground_pipelines(const CrowdRendererDesc& desc, uint32_t influences);
  void record_culls(VkCommandBuffer cmd, const FrameSlot& slot) const;
  // shadow: the sun's pass; else the view's, `shadowed` choosing the pipelines with the lookups.
  void record_draws(VkCommandBuffer cmd, bool shadow, bool shadowed = true) const;
  const CullLists& lists(bool sun) const { return sun ? sun_ : view_; }
  static VkDeviceSize cull_group_bytes(uint32_t characters, int meshes);

  const vk::Context& ctx_;
  CrowdRenderer& base_;
  const GpuCrowdAnimation& animation_;  // its controls: where the characters stand (set_frame)
  uint32_t characters_ = 0;
  int joint_count_ = 0;
  VisibilityRule rule_;
  std::vector<std::array<uint32_t, gpu::kLodLevels>> lod_triangles_;
  std::vector<uint8_t> textured_;  // per mesh
  std::vector<glm::vec4> base_color_factors_;  // per mesh: TextureImage::factor (white if untextured)
  std::vector<vk::Image> textures_;
  vk::Handle<VkSampler> texture_sampler_;
  vk::Handle<VkDescriptorSetLayout> texture_layout_;
  vk::Handle<VkDescriptorPool> texture_pool_;
  std::vector<VkDescriptorSet> texture_sets_;  // per mesh (VK_NULL_HANDLE when untextured)
  std::vector<gpu::DrawIndexedCommand> draw_template_, pooled_template_;
  uint32_t vertex_lit_levels_ = gpu::kVertexLitLevels;
  CrowdRendererDesc desc_;
  uint32_t influences_ = 0;
  bool skip_unreached_shadows_ = true;
  float reach_ = 0.0f;  // metres: no point of a character is higher (AnimatedCrowdOptions)
  vk::Buffer vertices_, indices_, list_info_, tints_;
  SkinPool skin_pool_;
  CullLists view_, sun_;  // the view's lists and the sun's (its shadow casters: a second cull)
  vk::Buffer classes_, cull_groups_;  // the cull's scratch (shaders/anim_cull.glsl), shared by both culls
  vk::Buffer discs_;  // the view's contact discs: a DrawCommand, then the characters (the view's cull)
  std::vector<FrameSlot> slots_;
  vk::Handle<VkDescriptorSetLayout> cull_layout_, draw_layout_;
  vk::Handle<VkDescriptorPool> cull_pool_, draw_pool_;
  vk::Handle<VkPipelineLayout> cull_pipeline_layout_, draw_pipeline_layout_;
  vk::Handle<VkPipeline> cull_pipeline_, cull_scan_pipeline_, cull_scatter_pipeline_, select_pipeline_;
  ViewPipelines shadowed_, unshadowed_;  // unshadowed_: created at the first frame that needs it
  vk::Handle<VkPipeline> shadow_pipeline_, pooled_shadow_pipeline_, contact_pipeline_;
  vk::Handle<VkPipeline> ground_pipeline_;  // ground.vert/.frag times the contact discs' alpha
  vk::Handle<VkPipeline> ground_far_pipeline_;  // the same beyond the shadow distance (no lookups)
};

}  // namespace crowdsynth
