#include "render/gpu_crowd_pipeline.h"

namespace crowdsynth {

GpuCrowdPipeline::GpuCrowdPipeline(const vk::Context& ctx, const SynergyModel& model, const SkinnedMesh& mesh,
                                   std::span<const CharacterControl> controls, std::span<const float> blends,
                                   std::span<const float> phase, std::span<const gpu::InstanceData> tints,
                                   const GpuCrowdPipelineDesc& desc)
    : lods_(build_mesh_lods(mesh)) {
  offscreen_ = std::make_unique<OffscreenRenderer>(
      ctx, lods_[0].mesh, model.skeleton.joint_count(),
      OffscreenRendererDesc{desc.width, desc.height, desc.samples, 1});
  animation_ = std::make_unique<GpuCrowdAnimation>(ctx, model, mesh.inverse_bind, controls, blends, phase,
                                                   GpuCrowdAnimationDesc{OffscreenRenderer::kFramesInFlight});
  renderer_ = std::make_unique<AnimatedCrowdRenderer>(ctx, offscreen_->crowd(), lods_, *animation_, tints,
                                                      offscreen_->crowd_desc());
}

std::optional<FinishedFrame> GpuCrowdPipeline::frame(int64_t index, double dt, const Camera& camera,
                                                     const SceneLook& look) {
  std::optional<FinishedFrame> done = offscreen_->begin_frame(index);
  const uint32_t slot = offscreen_->slot();
  if (done) last_counts_ = renderer_->lod_counts(slot);
  renderer_->set_frame(slot, camera, offscreen_->width(), offscreen_->height(), look);
  FramePasses passes;
  passes.compute = [&](VkCommandBuffer cmd, uint32_t s, vk::TimestampPool& ts) {
    animation_->record_step(cmd, s, dt, &ts, kStampOscillators);
    renderer_->record_cull(cmd, s);
    renderer_->record_stats(cmd, s);
    ts.write(cmd, kStampCulled, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
  };
  passes.shadow = [&](VkCommandBuffer cmd, uint32_t s) { renderer_->draw_shadow(cmd, s); };
  passes.draw = [&](VkCommandBuffer cmd, uint32_t s) { renderer_->draw(cmd, s); };
  offscreen_->submit_frame(look, passes);
  return done;
}

std::vector<FinishedFrame> GpuCrowdPipeline::finish() {
  std::vector<FinishedFrame> frames = offscreen_->finish();
  if (!frames.empty())
    last_counts_ = renderer_->lod_counts(static_cast<uint32_t>(frames.back().index % OffscreenRenderer::kFramesInFlight));
  return frames;
}

}  // namespace crowdsynth
