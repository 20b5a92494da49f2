#include "render/gpu_crowd_pipeline.h"

#include <stdexcept>

namespace crowdsynth {

GpuCrowdPipeline::GpuCrowdPipeline(const vk::Context& ctx, const SynergyModel& model, const SkinnedMesh& mesh,
                                   std::span<const CharacterControl> controls, std::span<const float> blends,
                                   std::span<const float> phase, std::span<const gpu::InstanceData> tints,
                                   const GpuCrowdPipelineDesc& desc)
    : GpuCrowdPipeline(ctx, model, uniform_bodies(mesh_body_type(model.skeleton, mesh), controls.size()),
                       std::span<const SkinnedMesh>(&mesh, 1), std::vector<TextureImage>(1), controls, blends, phase,
                       tints, desc) {}

GpuCrowdPipeline::GpuCrowdPipeline(const vk::Context& ctx, const SynergyModel& model, const CrowdBodies& bodies,
                                   std::span<const SkinnedMesh> meshes, std::span<const TextureImage> textures,
                                   std::span<const CharacterControl> controls, std::span<const float> blends,
                                   std::span<const float> phase, std::span<const gpu::InstanceData> tints,
                                   const GpuCrowdPipelineDesc& desc)
    : textures_(textures.begin(), textures.end()) {
  if (meshes.size() != bodies.types.size() || textures.size() != bodies.types.size())
    throw std::invalid_argument("one mesh and one texture per body type are needed");
  for (size_t t = 0; t < meshes.size(); ++t) meshes_.push_back({build_mesh_lods(meshes[t]), &textures_[t]});
  offscreen_ = std::make_unique<OffscreenRenderer>(
      ctx, meshes_[0].lods[0].mesh, model.skeleton.joint_count(),
      OffscreenRendererDesc{desc.width, desc.height, desc.samples, 1});
  animation_ = std::make_unique<GpuCrowdAnimation>(ctx, model, bodies, controls, blends, phase,
                                                   GpuCrowdAnimationDesc{OffscreenRenderer::kFramesInFlight});
  renderer_ = std::make_unique<AnimatedCrowdRenderer>(ctx, offscreen_->crowd(), meshes_, *animation_, tints,
                                                      offscreen_->crowd_desc(), desc.crowd);
}

std::optional<FinishedFrame> GpuCrowdPipeline::frame(int64_t index, double dt, const Camera& camera,
                                                     const SceneLook& look) {
  std::optional<FinishedFrame> done = offscreen_->begin_frame(index);
  const uint32_t slot = offscreen_->slot();
  if (done) read_counts(slot);
  renderer_->set_frame(slot, camera, offscreen_->width(), offscreen_->height(), look);
  FramePasses passes;
  passes.compute = [&](VkCommandBuffer cmd, uint32_t s, vk::TimestampPool& ts) {
    animation_->record_step(cmd, s, dt, &ts, kStampOscillators);
    renderer_->record_cull(cmd, s, &ts, kStampCulled);
    renderer_->record_stats(cmd, s);
    ts.write(cmd, kStampSkinned, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
  };
  passes.shadow = [&](VkCommandBuffer cmd, uint32_t s) { renderer_->draw_shadow(cmd, s); };
  passes.draw = [&](VkCommandBuffer cmd, uint32_t s) { renderer_->draw(cmd, s); };
  offscreen_->submit_frame(look, passes);
  return done;
}

std::vector<FinishedFrame> GpuCrowdPipeline::finish() {
  std::vector<FinishedFrame> frames = offscreen_->finish();
  if (!frames.empty()) read_counts(static_cast<uint32_t>(frames.back().index % OffscreenRenderer::kFramesInFlight));
  return frames;
}

void GpuCrowdPipeline::read_counts(uint32_t slot) {
  last_counts_ = renderer_->lod_counts(slot);
  last_pooled_ = renderer_->pooled_counts(slot);
}

}  // namespace crowdsynth
