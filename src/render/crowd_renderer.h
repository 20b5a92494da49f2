#pragma once
// Draws the ground and N instanced, skinned characters into the current dynamic-rendering pass.
// Per frame the caller fills a slot's skin matrices and instance data (persistently mapped
// upload buffers, one set per frame in flight) and its FrameUniforms, then records draw().
#include <cstdint>
#include <span>
#include <vector>

#include <vulkan/vulkan.h>

#include "anim/skinned_mesh.h"
#include "render/camera.h"
#include "render/shadow_map.h"
#include "render/sun_shadow.h"
#include "shared/render_layout.h"
#include "vk/buffer.h"
#include "vk/handle.h"

namespace crowdsynth::vk {
class Context;
}

namespace crowdsynth {

// Scene-wide look: light, sky, fog and ground. Colours are linear RGB.
struct SceneLook {
  glm::vec3 sun_direction = glm::normalize(glm::vec3(-0.45f, 0.8f, -0.35f));  // towards the sun
  glm::vec3 sun_color{2.0f, 1.9f, 1.7f};
  glm::vec3 sky_color{0.42f, 0.50f, 0.62f};
  glm::vec3 ground_bounce{0.20f, 0.18f, 0.16f};
  glm::vec3 fog_color{0.70f, 0.76f, 0.84f};   // also the clear colour (horizon)
  // Exponential-squared fog, per metre, for a camera up to fog_reference_distance from what it
  // looks at (Camera::target); a camera further away gets density x reference / distance, so
  // its target always keeps exp(-(0.012 x 32)^2) = 86 % of its colour and the crowd it frames
  // stays visible (a stadium shot from 230 m was fog-grey at the fixed density). See fog_density.
  float fog_density = 0.012f;
  float fog_reference_distance = 32.0f;       // metres: the shipped scenes' street-level cameras
  glm::vec3 ground_color{0.34f, 0.33f, 0.30f};
  float grid_spacing = 1.0f;                  // metres
  float grid_line_width = 0.03f;              // metres
  float ground_half_extent = 400.0f;          // metres
  // Shadows (values chosen by looking at the golden scenes, tests/golden/*.png):
  bool shadows = true;                        // sun shadow map and contact shadows
  float shadow_distance = 60.0f;              // metres from the camera the sun's map covers (then fades)
  float shadow_strength = 0.8f;               // 1: shadowed points get no direct sun (ambient only)
  float contact_shadow_strength = 0.45f;      // darkening at the centre of a character's contact disc
};

// The fog density for `camera` under `look` (see SceneLook::fog_density).
float fog_density(const SceneLook& look, const Camera& camera);

// C++ twin of tonemap() in shaders/tonemap.glsl: the clear colour goes through the same curve
// as fogged geometry, so the horizon has no seam.
glm::vec3 tonemap(glm::vec3 c);

// Depth bias of the shadow passes (with the normal offset in lighting.glsl): the smallest values
// without acne on the ground and the characters' flanks in the golden scenes.
inline constexpr float kShadowBiasConstant = 1.0f;
inline constexpr float kShadowBiasSlope = 1.5f;

// Records the ground (ground.vert): its cell within the shadow distance and the casters' reach
// (FrameUniforms::shadow_receivers) with `shadowed`, the eight around it with `far` (the same
// shaders without the shadow lookups), frame uniforms and pipeline layout already bound.
void draw_ground(VkCommandBuffer cmd, VkPipeline shadowed, VkPipeline far);

struct CrowdRendererDesc {
  uint32_t max_instances = 1;
  uint32_t frames_in_flight = 2;
  VkFormat color_format = VK_FORMAT_R8G8B8A8_SRGB;
  VkFormat depth_format = VK_FORMAT_D32_SFLOAT;
  VkSampleCountFlagBits samples = VK_SAMPLE_COUNT_1_BIT;
};

class CrowdRenderer {
 public:
  // Uploads the mesh; allocates max_instances x joint_count skin matrices per frame slot.
  // Throws std::invalid_argument for an empty mesh or zero instances, InputError (before
  // allocating) when the skin matrices exceed the storage-buffer range (max_instances);
  // VulkanError on allocation failure.
  CrowdRenderer(const vk::Context& ctx, const SkinnedMesh& mesh, int joint_count,
                const CrowdRendererDesc& desc);

  // The most instances of `joint_count` joints whose skin matrices fit one storage buffer.
  static uint64_t max_instances(const vk::Context& ctx, int joint_count);

  int joint_count() const { return joint_count_; }
  uint32_t max_instances() const { return desc_.max_instances; }
  size_t triangle_count() const { return index_count_ / 3; }

  // Host-mapped per-slot arrays to fill before draw(): [instance * joint_count + joint].
  std::span<gpu::SkinMatrix> skin_matrices(uint32_t slot);
  std::span<gpu::InstanceData> instances(uint32_t slot);
  // Writes camera, lighting and the sun's shadow projection (fitted to the camera) for `slot`;
  // returns that projection (its planes cull the shadow casters).
  // `receivers`: the ground (x, z) box outside which no caster's shadow falls this frame (min x,
  // min z, max x, max z): the ground is looked up in the sun's map only inside it; anywhere by
  // default.
  SunShadow set_frame(uint32_t slot, const Camera& camera, uint32_t width, uint32_t height, const SceneLook& look,
                      glm::vec4 receivers = kAnywhere);
  static constexpr glm::vec4 kAnywhere{-1e30f, -1e30f, 1e30f, 1e30f};

  // The slot's frame uniforms (for other passes drawing into the same frame).
  VkBuffer uniform_buffer(uint32_t slot) const { return slots_.at(slot).uniforms.get(); }
  const CrowdRendererDesc& desc() const { return desc_; }

  // Records the ground and `instance_count` characters (<= max_instances).
  void draw(VkCommandBuffer cmd, uint32_t slot, uint32_t instance_count) const;
  // Records `instance_count` characters into the shadow map (inside ShadowMap::begin/end).
  void draw_shadow(VkCommandBuffer cmd, uint32_t slot, uint32_t instance_count) const;

  // The sun's shadow map every lit pass samples (binding kBindingShadowMap).
  const ShadowMap& shadow_map() const { return shadow_map_; }

 private:
  // Everything one frame in flight owns.
  struct Slot {
    vk::Buffer skins;      // SkinMatrix[instance * joint_count + joint]
    vk::Buffer instances;  // InstanceData[instance]
    vk::Buffer uniforms;   // FrameUniforms
    VkDescriptorSet set = VK_NULL_HANDLE;
  };
  void upload_mesh(const vk::Context& ctx, const SkinnedMesh& mesh);
  void create_slots(const vk::Context& ctx);
  void create_pipelines(const vk::Context& ctx);

  CrowdRendererDesc desc_;
  int joint_count_ = 0;
  uint32_t index_count_ = 0;
  vk::Buffer vertices_;
  vk::Buffer indices_;
  std::vector<Slot> slots_;
  vk::Handle<VkDescriptorSetLayout> set_layout_;
  vk::Handle<VkDescriptorPool> pool_;
  vk::Handle<VkPipelineLayout> layout_;
  vk::Handle<VkPipeline> character_pipeline_;
  vk::Handle<VkPipeline> ground_pipeline_, ground_far_pipeline_;  // within / beyond the shadow distance
  vk::Handle<VkPipeline> shadow_pipeline_;
  ShadowMap shadow_map_;
};

}  // namespace crowdsynth
