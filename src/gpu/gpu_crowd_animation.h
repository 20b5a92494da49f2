#pragma once
// The crowd animation in Vulkan compute (the GPU implementation of CrowdAnimation,
// src/anim/crowd_animation.h; the CPU reference is CpuCrowdAnimation). Per step, three passes:
//   a. shaders/anim_oscillators.comp: RK4 substeps of every character's Van der Pol oscillators
//      (fused in registers without between-character coupling; one dispatch per RK4 stage over
//      the CSR neighbour graph with it);
//   b. shaders/anim_mix.comp: style blend + LUT lookup (an RGBA32F texture array, four DOFs per
//      texel, bilinear) -> learned DOFs;
//   c. shaders/anim_fk.comp: DOFs -> FK -> skin matrices, foot feedback, bounding centres.
// The skin matrices stay on the GPU for the renderer (skin_buffer()); the feedback is copied to
// a per-slot readback buffer and read when the slot comes round again.
//
// The data is built without Vulkan by build_gpu_animation_layout (anim/gpu_animation_layout.h);
// this class uploads it and records the passes. State per character (measured by
// gpu_state_bytes_per_character): oscillators and RK4 stages,
// DOFs, skin matrices, feedback, bounds, and one control + blend row per frame slot. Nothing is
// allocated per step and nothing waits for the device: set_coupling keeps the graph on the host,
// and each frame slot copies it through its own staging buffer when it records its next step,
// growing its buffers (by half again) only when the graph outgrows them.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <vulkan/vulkan.h>

#include "anim/crowd_animation.h"
#include "anim/gpu_animation_layout.h"
#include "shared/anim_layout.h"
#include "vk/buffer.h"
#include "vk/commands.h"
#include "vk/handle.h"
#include "vk/image.h"

namespace crowdsynth {

namespace vk {
class Context;
class TimestampPool;
}  // namespace vk

struct GpuCrowdAnimationDesc {
  uint32_t frames_in_flight = 2;
};

class GpuCrowdAnimation final : public CrowdAnimation {
 public:
  // Throws what build_gpu_animation_layout throws, with the device's limits (std::invalid_argument
  // as CpuCrowdAnimation does, and when the model exceeds the shader limits or joints are not
  // stored parents first; InputError when the crowd's buffers exceed the device's storage-buffer
  // range or memory, or its body types' joint tables the uniform buffer that holds them), and
  // InputError when the device lacks a feature the passes need, all before allocating anything;
  // VulkanError when an allocation fails.
  GpuCrowdAnimation(const vk::Context& ctx, const SynergyModel& model, std::span<const glm::mat4> inverse_bind,
                    std::span<const CharacterControl> controls, std::span<const float> blends,
                    std::span<const float> phase, const GpuCrowdAnimationDesc& desc = {});
  // The same with several body types (one joint table each) and per-character sizes
  // (anim/crowd_bodies.h, as CpuCrowdAnimation); `bodies` must validate against the model's
  // skeleton (std::invalid_argument otherwise).
  GpuCrowdAnimation(const vk::Context& ctx, const SynergyModel& model, const CrowdBodies& bodies,
                    std::span<const CharacterControl> controls, std::span<const float> blends,
                    std::span<const float> phase, const GpuCrowdAnimationDesc& desc = {});
  ~GpuCrowdAnimation() override;

  int count() const override { return characters_; }
  // The largest size factor of any character's body (CharacterBody: height_scale, times
  // width_scale where it is above 1); 1 without sizes.
  float largest_body_scale() const { return largest_scale_; }
  int style_count() const override { return static_cast<int>(model_.styles.size()); }
  std::span<CharacterControl> controls() override { return controls_; }
  std::span<const CharacterControl> controls() const { return controls_; }
  std::span<float> blends() override { return blends_; }
  // Validates the graph (std::invalid_argument) and keeps a copy for the next recorded steps: no
  // wait, and no allocation once the graph's size has been seen.
  void set_coupling(const CouplingGraph* graph) override;
  // Recorded as a push constant of the coupled oscillator passes: no upload, no wait.
  void set_coupling_strength(float strength) override;
  // Standalone step: records and submits the passes on the animation's own frame slots; the
  // feedback is that of the previous step (the CPU waits for it, never for the current step).
  void step(double dt) override;
  std::span<const CharacterFeedback> feedback() const override { return feedback_; }

  // Frame-loop integration: the caller owns the command buffer of frame slot `slot` (<
  // frames_in_flight) and has waited for that slot's previous submission. Reads the feedback the
  // slot's previous step left, uploads the controls and blends, and records the three passes and
  // the feedback copy. With `timestamps`, writes stamps first_stamp .. first_stamp + 2 (after
  // the oscillators, after the mix, after FK). Returns the number of oscillator substeps recorded.
  int record_step(VkCommandBuffer cmd, uint32_t slot, double dt, vk::TimestampPool* timestamps = nullptr,
                  uint32_t first_stamp = 0);
  // Waits for every standalone step in flight and reads its feedback (then feedback() is current).
  void drain();

  // Results on the GPU (valid after the recorded step has executed).
  VkBuffer skin_buffer() const { return skins_.get(); }
  VkBuffer bounds_buffer() const { return bounds_.get(); }
  // Copies the current device state to the host (waits for the device): oscillator y and y'
  // (characters x sources each), DOFs (characters x dof count), skin matrices.
  struct Snapshot {
    std::vector<float> y, ydot, dofs;
    std::vector<gpu::SkinMatrix> skins;
  };
  Snapshot snapshot() const;
  // Overwrites the oscillator state (characters x sources each), e.g. to start a twin test from
  // a CPU state. Waits for the device.
  void set_oscillator_state(std::span<const float> y, std::span<const float> ydot);
  // Recorded-state replay (render --state, app/scene_run.h): a standalone step of 0 s from the
  // oscillator state y, y' (characters x sources each) instead of the current one, i.e. mix + FK
  // of that state with the current controls and blends, as set_oscillator_state + step(0) but
  // without waiting for the device: the state is copied from a per-slot upload buffer (allocated
  // on first use) at the start of the step's own submission. Throws std::invalid_argument for
  // wrong sizes.
  void replay_step(std::span<const float> y, std::span<const float> ydot);

  const ContactRule& rule() const { return rule_; }
  int64_t substeps() const { return substeps_; }
  // Device bytes per character of the per-character buffers (excludes the shared model data).
  static size_t gpu_state_bytes_per_character(const SynergyModel& model, uint32_t frames_in_flight);
  // The most characters of `model` this device holds: the largest per-character buffer within the
  // storage-buffer range and the total within 3/4 of the device-local heap (the constructor's
  // checks, for callers that refuse a count, naming its flag, before building a crowd).
  static uint64_t max_characters(const vk::Context& ctx, const SynergyModel& model, uint32_t frames_in_flight = 2);
  size_t shared_bytes() const { return shared_bytes_; }

 private:
  // The buffers and descriptor set of one frame slot: written by the host while recording the
  // slot (whose previous submission has completed), read by that slot's passes.
  struct FrameSlotResources {
    vk::Buffer controls, blends, gaits, plants;  // this step's controls, style weights, stride amplitudes, foot plants
    vk::Buffer feedback_readback;        // the feedback copy of the slot's last step
    bool has_feedback = false;           // feedback_readback holds a step not yet read
    VkDescriptorSet set = VK_NULL_HANDLE;
    vk::FrameSlot own;                   // standalone stepping: command buffer and fence
    bool own_in_flight = false;
    vk::Buffer state_upload;             // replay_step: allocated on first use
    vk::Buffer params;                   // AnimParams of the slot's step (uniform, host-written)
    vk::Buffer graph_upload, weights_upload;  // staging of the coupling graph and edge weights
    vk::Buffer graph, edge_weights;      // their device copies, read by the oscillator pass
    uint64_t graph_version = 0;          // the host graph version the device copies hold
  };

  void upload_layout(const GpuAnimationLayout& layout);
  void create_state_buffers();
  void create_pipelines(const GpuAnimationLayout& layout, size_t body_types);
  void upload_graph(VkCommandBuffer cmd, FrameSlotResources& slot);
  void write_descriptors(FrameSlotResources& slot) const;
  void read_feedback(FrameSlotResources& slot);
  void barrier(VkCommandBuffer cmd) const;
  void record_oscillators(VkCommandBuffer cmd, uint32_t groups, int substeps) const;
  void submit_own_step(uint32_t slot);

  const vk::Context& ctx_;
  const SynergyModel& model_;
  GpuCrowdAnimationDesc desc_;
  int characters_ = 0;
  float largest_scale_ = 1.0f;  // the largest body size factor (height x width where wider)
  uint32_t sources_ = 0, groups_ = 0, dof_count_ = 0, joints_ = 0;
  ContactRule rule_;
  std::vector<CharacterControl> controls_;
  std::vector<float> blends_;
  std::vector<uint32_t> dof_slot_;  // DOF -> float index within a character's DOF groups
  std::vector<CharacterFeedback> feedback_;
  double pending_s_ = 0.0;
  int64_t substeps_ = 0;
  size_t shared_bytes_ = 0;
  float coupling_strength_ = 1.0f;
  bool coupled_ = false;
  gpu::AnimParams params_{};  // copied to the slot's params buffer by each recorded step
  // The coupling graph as the GPU reads it (offsets, then neighbours) and its edge weights;
  // graph_version_ counts set_coupling calls that changed them.
  std::vector<int32_t> graph_words_;
  std::vector<float> graph_weights_;
  uint64_t graph_version_ = 0;

  vk::Buffer state_, stage_a_, stage_b_, sums_;
  vk::Buffer style_data_, dofs_, joint_info_, bodies_, skins_, feedback_gpu_, bounds_;
  vk::Image lut_image_;
  vk::Handle<VkSampler> lut_sampler_;

  vk::Handle<VkDescriptorSetLayout> set_layout_;
  vk::Handle<VkDescriptorPool> pool_;
  vk::Handle<VkPipelineLayout> layout_;
  vk::Handle<VkPipeline> oscillators_, mix_, fk_;

  std::vector<FrameSlotResources> slots_;  // one per frame in flight
  uint32_t next_own_slot_ = 0;             // standalone stepping: the slot of the next step
};

}  // namespace crowdsynth
