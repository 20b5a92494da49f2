#pragma once
// The GPU crowd animation's data, built without Vulkan (the builder of GpuCrowdAnimation, which
// then only uploads it and records the passes): the model, the crowd's bodies and its controls
// turned into the layouts of shaders/shared/anim_layout.h.
//
// DOF groups: one vec4 group per joint with DOFs, in DOF order of first use; xyz = the joint's
// rotation vector, w of the root's group = the root height. A fixed DOF is a mean with zero
// weights and maps.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "anim/crowd_animation.h"
#include "anim/crowd_bodies.h"
#include "anim/synergy_model.h"
#include "shared/anim_layout.h"

namespace crowdsynth {

// The device limits the layout is checked against (vk::Context's, as plain numbers).
// device_local_bytes = 0: unknown, the memory check is skipped.
struct GpuAnimationLimits {
  uint64_t max_storage_buffer_range = UINT64_MAX;
  uint64_t device_local_bytes = 0;
  uint64_t max_uniform_buffer_range = UINT64_MAX;
};

// Bytes per character of each per-character buffer.
struct GpuAnimationSizes {
  uint64_t controls, blends, state, dofs, skins, feedback, bounds, bodies, gaits, plants;
};
GpuAnimationSizes gpu_animation_sizes(const SynergyModel& model);
// Device bytes per character of all per-character buffers: oscillator state, RK4 stages and sums,
// DOFs, skin matrices, feedback, bounds, bodies, and per frame slot the controls, blends,
// stride amplitudes, foot plants and feedback readback.
uint64_t gpu_animation_bytes_per_character(const SynergyModel& model, uint32_t frames_in_flight);
// The most characters whose largest buffer fits the storage-buffer range and whose total fits
// 3/4 of the device-local heap (where known).
uint64_t gpu_animation_max_characters(const SynergyModel& model, uint32_t frames_in_flight,
                                      const GpuAnimationLimits& limits);

struct GpuAnimationLayout {
  uint32_t characters = 0, sources = 0, styles = 0, learned = 0, groups = 0, dof_count = 0,
           joints = 0;
  uint32_t lut_resolution = 0;
  uint32_t root_joint = 0;                 // the joint of the root rotation (and height) DOFs
  uint32_t root_height_dof = 0;            // DOF group + 1 whose w is the root height, 0 = none
  uint32_t left_foot = 0, right_foot = 0;  // joints "lfoot", "rfoot"
  // The plants' legs (leg_or_none): "lfemur", "ltibia", "rfemur", "rtibia"; -1 without legs.
  int32_t left_hip = -1, left_knee = -1, right_hip = -1, right_knee = -1;
  // The swing clearance's toe points (toe_points): balls and toe tips, -1 where missing.
  int32_t left_ball = -1, left_tip = -1, right_ball = -1, right_tip = -1;
  ContactRule rule;                        // contact_rule(model)
  std::vector<int> group_of_joint;         // joint -> DOF group, -1 where the joint has no DOFs
  std::vector<uint32_t> dof_slot;  // DOF d -> float index group * 4 + channel in a character's DOFs
  // Weights [(s * groups + g) * sources + j], means [styles * groups * sources + s * groups + g],
  // then per style s its standing root rise (standing_root_offsets) in x of
  // [styles * groups * (sources + 1) + s].
  std::vector<glm::vec4> style_data;
  // The LUT as texture layers: texel t of layer j * groups + g at [(j * groups + g) * res^2 + t],
  // channel = the DOF's channel in group g (the model's map of learned DOF i and source j).
  std::vector<glm::vec4> lut;
  std::vector<gpu::JointInfo> joint_info;     // [type * joints + k]: one table per body type
  std::vector<gpu::CharacterBodyGpu> bodies;  // one per character
  gpu::AnimParams params{};                   // coupled = weighted = 0
  // Oscillators on the limit cycle at each character's phase (limit_cycle_start): y
  // [c * sources + j], then y' at [characters * sources + c * sources + j].
  std::vector<float> initial_state;
};

// Builds the layout of `controls.size()` characters. Throws std::invalid_argument when the model
// has no LUT, no DOFs, a DOF's joint or axis out of range, root DOFs off the root joint, joints
// not stored parents first, or exceeds the shader limits (kAnimMax* of shaders/shared/anim_layout.h
// or its style data the uniform-buffer range); when there are no characters, phases, blends or
// bodies (CrowdBodies::validate) do not match them, a cadence is not > 0, or frames_in_flight is
// 0. Throws InputError when the crowd exceeds `limits` (a buffer over the storage-buffer range,
// the total over 3/4 of the device-local heap) or its body types the joint table.
GpuAnimationLayout build_gpu_animation_layout(const SynergyModel& model, const CrowdBodies& bodies,
                                              std::span<const CharacterControl> controls,
                                              std::span<const float> blends,
                                              std::span<const float> phase,
                                              uint32_t frames_in_flight,
                                              const GpuAnimationLimits& limits);

}  // namespace crowdsynth
