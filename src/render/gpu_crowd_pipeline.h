#pragma once
// The whole GPU crowd frame: GpuCrowdAnimation (oscillators, mix, FK) -> AnimatedCrowdRenderer
// (cull + LOD, indirect draws skinned in the vertex shader or from the compute-skinned pool) -> OffscreenRenderer (MSAA target,
// readback, two frames in flight). One command buffer per frame; the CPU waits only for the
// frame whose slot it reuses.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "anim/mesh_lod.h"
#include "gpu/gpu_crowd_animation.h"
#include "render/animated_crowd_renderer.h"
#include "render/offscreen_renderer.h"

namespace crowdsynth {

struct GpuCrowdPipelineDesc {
  uint32_t width = 1280, height = 720, samples = 1;
  AnimatedCrowdOptions crowd;  // compute or vertex skinning, the pool's size
};

class GpuCrowdPipeline {
 public:
  // `mesh`: the full-detail character bound to the model's skeleton (levels 1 and 2 are made
  // from it with build_mesh_lods). Sizes as GpuCrowdAnimation; one tint per character.
  GpuCrowdPipeline(const vk::Context& ctx, const SynergyModel& model, const SkinnedMesh& mesh,
                   std::span<const CharacterControl> controls, std::span<const float> blends,
                   std::span<const float> phase, std::span<const gpu::InstanceData> tints,
                   const GpuCrowdPipelineDesc& desc);
  // Several body types (anim/crowd_bodies.h): `meshes[t]` is the full-detail mesh of type t
  // (bound to the model's skeleton, levels made here) and `textures[t]` its base colour (empty:
  // vertex colours); one set of indirect draws per type. Throws std::invalid_argument when the
  // counts differ from bodies.types.
  GpuCrowdPipeline(const vk::Context& ctx, const SynergyModel& model, const CrowdBodies& bodies,
                   std::span<const SkinnedMesh> meshes, std::span<const TextureImage> textures,
                   std::span<const CharacterControl> controls, std::span<const float> blends,
                   std::span<const float> phase, std::span<const gpu::InstanceData> tints,
                   const GpuCrowdPipelineDesc& desc);

  GpuCrowdAnimation& animation() { return *animation_; }
  AnimatedCrowdRenderer& renderer() { return *renderer_; }
  OffscreenRenderer& offscreen() { return *offscreen_; }
  const std::vector<MeshLod>& lods() const { return meshes_.front().lods; }  // of type 0

  // Frame `index`: advances the animation by dt (after the controls and blends were set), culls
  // and draws from `camera`. Returns the frame previously rendered in the slot, if any, with
  // last_lod_counts() then describing it.
  std::optional<FinishedFrame> frame(int64_t index, double dt, const Camera& camera, const SceneLook& look);
  std::vector<FinishedFrame> finish();
  std::array<uint32_t, gpu::kLodLevels> last_lod_counts() const { return last_counts_; }
  // Of those, the compute-skinned ones.
  std::array<uint32_t, gpu::kLodLevels> last_pooled_counts() const { return last_pooled_; }

 private:
  std::vector<TextureImage> textures_;
  std::vector<CrowdMesh> meshes_;  // textures point into textures_
  std::unique_ptr<OffscreenRenderer> offscreen_;
  std::unique_ptr<GpuCrowdAnimation> animation_;
  std::unique_ptr<AnimatedCrowdRenderer> renderer_;
  std::array<uint32_t, gpu::kLodLevels> last_counts_{}, last_pooled_{};
  void read_counts(uint32_t slot);
};

}  // namespace crowdsynth
