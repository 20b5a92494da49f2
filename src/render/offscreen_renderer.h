#pragma once
// The offscreen frame loop: a CrowdRenderer drawing into an OffscreenTarget with two frames in
// flight. Per frame: begin_frame() waits for the slot's previous submission and hands back its
// pixels; the caller fills the slot's skin matrices / instances; submit_frame() records the
// ground, characters and readback with GPU timestamps and submits. finish() drains.
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "render/crowd_renderer.h"
#include "vk/commands.h"
#include "vk/offscreen_target.h"
#include "vk/timestamps.h"

namespace crowdsynth {

struct OffscreenRendererDesc {
  uint32_t width = 1280;
  uint32_t height = 720;
  uint32_t samples = 1;          // MSAA sample count (1, 2, 4, 8)
  uint32_t max_instances = 1;
  // false (crowdsynth view): no copy to host memory; each frame ends with resolved_image() in
  // TRANSFER_SRC_OPTIMAL for the caller's own transfer commands, and FinishedFrame::rgba is empty.
  bool readback = true;
};

// GPU time of one frame's passes, from timestamps (milliseconds).
struct GpuFrameTimes {
  // Passes recorded by FramePasses::compute (0 when there are none): GPU animation and culling.
  double oscillators_ms = 0.0, mix_ms = 0.0, fk_ms = 0.0, cull_ms = 0.0;
  double skin_ms = 0.0;      // compute skinning of the visible characters (0 with vertex skinning)
  double shadow_ms = 0.0;    // the sun's shadow map: clear + shadow casters
  double draw_ms = 0.0;      // ground + characters, including the MSAA resolve
  double readback_ms = 0.0;  // image -> buffer copy
};

// A completed frame: its index, pixels (tight RGBA8) and GPU timings.
struct FinishedFrame {
  int64_t index = -1;
  std::vector<uint8_t> rgba;
  GpuFrameTimes gpu;
  double cpu_readback_ms = 0.0;  // unpadding the mapped buffer
};

// Timestamp indices within a frame. FramePasses::compute writes kStampOscillators ..
// kStampSkinned (in that order) after kStampStart.
enum : uint32_t {
  kStampStart,
  kStampOscillators,
  kStampMixed,
  kStampPosed,
  kStampCulled,
  kStampSkinned,
  kStampShadowed,
  kStampDrawn,
  kStampCopied,
  kStampCount
};

// What a frame records besides the readback: compute work before rendering (it writes the
// stamps kStampOscillators .. kStampSkinned of `timestamps`), the shadow casters (depth only,
// into the crowd renderer's shadow map; skipped when SceneLook::shadows is off) and the draws of
// the main pass.
struct FramePasses {
  std::function<void(VkCommandBuffer, uint32_t slot, vk::TimestampPool& timestamps)> compute;
  std::function<void(VkCommandBuffer, uint32_t slot)> shadow;
  std::function<void(VkCommandBuffer, uint32_t slot)> draw;
};

class OffscreenRenderer {
 public:
  static constexpr uint32_t kFramesInFlight = 2;

  OffscreenRenderer(const vk::Context& ctx, const SkinnedMesh& mesh, int joint_count,
                    const OffscreenRendererDesc& desc);

  // Starts frame `index`: waits for the slot it will use and returns the frame previously
  // rendered in that slot, if any. Then fill crowd().skin_matrices(slot()) etc.
  std::optional<FinishedFrame> begin_frame(int64_t index);
  uint32_t slot() const { return current_slot_; }
  CrowdRenderer& crowd() { return crowd_; }
  // Records and submits the current frame.
  void submit_frame(const Camera& camera, const SceneLook& look, uint32_t instance_count);
  // Records and submits the current frame with the caller's passes (frame uniforms are the
  // caller's to set, e.g. through AnimatedCrowdRenderer::set_frame).
  void submit_frame(const SceneLook& look, const FramePasses& passes);
  CrowdRendererDesc crowd_desc() const;
  // Waits for all frames in flight and returns them in submission order.
  std::vector<FinishedFrame> finish();

  // The single-sample image each frame ends in (TRANSFER_SRC_OPTIMAL after submit_frame).
  VkImage resolved_image() const { return target_.resolved_image(); }
  uint32_t width() const { return desc_.width; }
  uint32_t height() const { return desc_.height; }

 private:
  FinishedFrame collect(uint32_t slot);

  const vk::Context& ctx_;
  OffscreenRendererDesc desc_;
  vk::OffscreenTarget target_;
  CrowdRenderer crowd_;
  std::vector<vk::FrameSlot> slots_;
  std::vector<vk::TimestampPool> timestamps_;
  std::vector<int64_t> in_flight_;  // frame index per slot, -1 when empty
  uint32_t current_slot_ = 0;
};

}  // namespace crowdsynth
