#include "render/offscreen_renderer.h"

#include <chrono>

#include "vk/context.h"

namespace crowdsynth {
namespace {
VkSampleCountFlagBits sample_bits(uint32_t samples) {
  switch (samples) {
    case 1: return VK_SAMPLE_COUNT_1_BIT;
    case 2: return VK_SAMPLE_COUNT_2_BIT;
    case 4: return VK_SAMPLE_COUNT_4_BIT;
    case 8: return VK_SAMPLE_COUNT_8_BIT;
    default: throw std::invalid_argument("MSAA samples must be 1, 2, 4 or 8, not " + std::to_string(samples));
  }
}
}  // namespace

OffscreenRenderer::OffscreenRenderer(const vk::Context& ctx, const SkinnedMesh& mesh, int joint_count,
                                     const OffscreenRendererDesc& desc)
    : ctx_(ctx),
      desc_(desc),
      target_(ctx, vk::OffscreenTargetDesc{desc.width, desc.height, sample_bits(desc.samples),
                                           VK_FORMAT_R8G8B8A8_SRGB, VK_FORMAT_D32_SFLOAT, kFramesInFlight}),
      crowd_(ctx, mesh, joint_count,
             CrowdRendererDesc{desc.max_instances, kFramesInFlight, VK_FORMAT_R8G8B8A8_SRGB,
                               VK_FORMAT_D32_SFLOAT, sample_bits(desc.samples)}) {
  for (uint32_t i = 0; i < kFramesInFlight; ++i) {
    slots_.emplace_back(ctx);
    timestamps_.emplace_back(ctx, kStampCount);
  }
  in_flight_.assign(kFramesInFlight, -1);
}

FinishedFrame OffscreenRenderer::collect(uint32_t slot) {
  FinishedFrame f;
  f.index = in_flight_[slot];
  slots_[slot].wait(ctx_);
  std::vector<double> ns = timestamps_[slot].read_ns(ctx_, kStampCount);
  f.gpu.oscillators_ms = (ns[kStampOscillators] - ns[kStampStart]) * 1e-6;
  f.gpu.mix_ms = (ns[kStampMixed] - ns[kStampOscillators]) * 1e-6;
  f.gpu.fk_ms = (ns[kStampPosed] - ns[kStampMixed]) * 1e-6;
  f.gpu.cull_ms = (ns[kStampCulled] - ns[kStampPosed]) * 1e-6;
  f.gpu.skin_ms = (ns[kStampSkinned] - ns[kStampCulled]) * 1e-6;
  f.gpu.shadow_ms = (ns[kStampShadowed] - ns[kStampSkinned]) * 1e-6;
  f.gpu.draw_ms = (ns[kStampDrawn] - ns[kStampShadowed]) * 1e-6;
  f.gpu.readback_ms = (ns[kStampCopied] - ns[kStampDrawn]) * 1e-6;
  if (!desc_.readback) {
    in_flight_[slot] = -1;
    return f;
  }
  auto t0 = std::chrono::steady_clock::now();
  f.rgba.resize(size_t(desc_.width) * desc_.height * 4);
  target_.read_pixels(ctx_, slot, f.rgba);
  f.cpu_readback_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  in_flight_[slot] = -1;
  return f;
}

std::optional<FinishedFrame> OffscreenRenderer::begin_frame(int64_t index) {
  current_slot_ = static_cast<uint32_t>(index % kFramesInFlight);
  std::optional<FinishedFrame> done;
  if (in_flight_[current_slot_] >= 0) done = collect(current_slot_);
  in_flight_[current_slot_] = index;
  return done;
}

void OffscreenRenderer::submit_frame(const Camera& camera, const SceneLook& look, uint32_t instance_count) {
  crowd_.set_frame(current_slot_, camera, desc_.width, desc_.height, look);
  FramePasses passes;
  passes.shadow = [&](VkCommandBuffer cmd, uint32_t slot) { crowd_.draw_shadow(cmd, slot, instance_count); };
  passes.draw = [&](VkCommandBuffer cmd, uint32_t slot) { crowd_.draw(cmd, slot, instance_count); };
  submit_frame(look, passes);
}

void OffscreenRenderer::submit_frame(const SceneLook& look, const FramePasses& passes) {
  const uint32_t s = current_slot_;
  VkCommandBuffer cmd = slots_[s].begin(ctx_);
  timestamps_[s].reset(cmd);
  // After all earlier work: lavapipe then also finishes the previous frame's rasterization first,
  // which would otherwise be counted in the first pass of this frame.
  timestamps_[s].write(cmd, kStampStart, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
  if (passes.compute) {
    passes.compute(cmd, s, timestamps_[s]);
  } else {
    for (uint32_t k = kStampOscillators; k <= kStampSkinned; ++k)
      timestamps_[s].write(cmd, k, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT);
  }
  // The shadow map is cleared every frame (lit), so it is valid even without casters.
  crowd_.shadow_map().begin(cmd);
  if (passes.shadow && look.shadows) passes.shadow(cmd, s);
  crowd_.shadow_map().end(cmd);
  timestamps_[s].write(cmd, kStampShadowed, VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT);
  const glm::vec3 sky = tonemap(look.fog_color);
  const float clear[4] = {sky.r, sky.g, sky.b, 1.0f};
  target_.begin_rendering(cmd, clear);
  if (passes.draw) passes.draw(cmd, s);
  target_.end_rendering(cmd);
  timestamps_[s].write(cmd, kStampDrawn, VK_PIPELINE_STAGE_2_ALL_GRAPHICS_BIT);
  if (desc_.readback)
    target_.record_readback(cmd, s);
  else
    target_.record_transfer_source(cmd);
  timestamps_[s].write(cmd, kStampCopied, VK_PIPELINE_STAGE_2_ALL_TRANSFER_BIT);
  slots_[s].submit(ctx_);
}

CrowdRendererDesc OffscreenRenderer::crowd_desc() const { return crowd_.desc(); }

std::vector<FinishedFrame> OffscreenRenderer::finish() {
  std::vector<FinishedFrame> out;
  // Slots in submission order: the oldest frame index first.
  for (uint32_t k = 0; k < kFramesInFlight; ++k) {
    uint32_t oldest = kFramesInFlight;
    for (uint32_t s = 0; s < kFramesInFlight; ++s)
      if (in_flight_[s] >= 0 && (oldest == kFramesInFlight || in_flight_[s] < in_flight_[oldest])) oldest = s;
    if (oldest == kFramesInFlight) break;
    out.push_back(collect(oldest));
  }
  return out;
}

}  // namespace crowdsynth
