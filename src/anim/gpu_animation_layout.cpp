#include "anim/gpu_animation_layout.h"

#include <algorithm>
#include <bit>
#include <numbers>
#include <stdexcept>
#include <string>

#include "anim/leg_ik.h"
#include "anim/oscillator_drive.h"
#include "base/input_error.h"

namespace crowdsynth {
namespace {

uint32_t find_joint(const Skeleton& skeleton, const char* name) {
  for (int j = 0; j < skeleton.joint_count(); ++j)
    if (skeleton.names[j] == name) return static_cast<uint32_t>(j);
  throw std::invalid_argument(std::string("the model's skeleton has no joint \"") + name + "\"");
}

// Joints with DOFs (one vec4 group each in the GPU layout).
size_t joint_groups(const SynergyModel& model) {
  std::vector<bool> used(static_cast<size_t>(model.skeleton.joint_count()), false);
  for (const DofChannel& ch : model.dofs)
    if (ch.kind != DofKind::RootHeight && ch.joint >= 0 && ch.joint < model.skeleton.joint_count())
      used[ch.joint] = true;
  size_t groups = 0;
  for (bool u : used) groups += u;
  return std::max<size_t>(groups, 1);
}

void check_inputs(const SynergyModel& model, const CrowdBodies& bodies,
                  std::span<const CharacterControl> controls, std::span<const float> blends,
                  std::span<const float> phase, uint32_t frames_in_flight) {
  if (model.lut.resolution == 0)
    throw std::invalid_argument("the model has no baked lookup table (LUTS section)");
  if (controls.empty()) throw std::invalid_argument("the crowd needs at least one character");
  if (phase.size() != controls.size())
    throw std::invalid_argument("one phase per character is needed");
  if (blends.size() != controls.size() * model.styles.size())
    throw std::invalid_argument("blends must hold one weight per character and style");
  bodies.validate(model.skeleton, controls.size());
  const auto joints = static_cast<uint32_t>(model.skeleton.joint_count());
  if (model.sources == 0 || model.sources > gpu::kAnimMaxSources || model.styles.empty() ||
      model.styles.size() > gpu::kAnimMaxStyles || joints > gpu::kAnimMaxJoints)
    throw std::invalid_argument("the model exceeds the GPU animation limits (" +
                                std::to_string(gpu::kAnimMaxSources) + " sources, " +
                                std::to_string(gpu::kAnimMaxStyles) + " styles, " +
                                std::to_string(gpu::kAnimMaxJoints) + " joints)");
  if (frames_in_flight == 0) throw std::invalid_argument("frames_in_flight must be > 0");
  for (int j = 0; j < static_cast<int>(joints); ++j)
    if (model.skeleton.parents[j] >= j)
      throw std::invalid_argument("skeleton joints must be stored parents first");
  for (const CharacterControl& c : controls)
    if (!(c.cadence_hz > 0.0f)) throw std::invalid_argument("cadence must be > 0");
}

// The largest buffer against the storage-buffer range, the total against the device-local heap.
void check_capacity(const SynergyModel& model, uint64_t characters, uint32_t frames_in_flight,
                    const GpuAnimationLimits& limits) {
  const GpuAnimationSizes sz = gpu_animation_sizes(model);
  const uint64_t widest = std::max({sz.skins, sz.dofs, sz.state});
  const uint64_t largest = characters * widest;
  const uint64_t total = characters * gpu_animation_bytes_per_character(model, frames_in_flight);
  if (largest > limits.max_storage_buffer_range)
    throw InputError(std::to_string(characters) + " characters need a " +
                     std::to_string(largest >> 20) + " MiB buffer; the device allows " +
                     std::to_string(limits.max_storage_buffer_range >> 20) +
                     " MiB per storage buffer (at most " +
                     std::to_string(limits.max_storage_buffer_range / widest) + " characters)");
  if (limits.device_local_bytes > 0 && total > limits.device_local_bytes * 3 / 4)
    throw InputError(std::to_string(characters) + " characters need " +
                     std::to_string(total >> 20) + " MiB of GPU memory; the device has " +
                     std::to_string(limits.device_local_bytes >> 20) +
                     " MiB (at most 3/4 of it is used)");
}

// DOF groups in DOF order of first use, the root joint and the root height's group.
void assign_dof_groups(const SynergyModel& model, GpuAnimationLayout& out) {
  bool has_root_height = false;
  for (const DofChannel& ch : model.dofs) {
    if (ch.kind == DofKind::RootRotation) out.root_joint = static_cast<uint32_t>(ch.joint);
    if (ch.kind == DofKind::RootHeight) {
      has_root_height = true;
      out.root_joint = static_cast<uint32_t>(std::max(ch.joint, 0));
    }
  }
  if (out.root_joint >= out.joints || model.skeleton.parents[out.root_joint] >= 0)
    throw std::invalid_argument("the root rotation and height DOFs must be on the root joint");
  out.group_of_joint.assign(out.joints, -1);
  out.dof_slot.resize(out.dof_count);
  for (uint32_t d = 0; d < out.dof_count; ++d) {
    const DofChannel& ch = model.dofs[d];
    const int joint = ch.kind == DofKind::RootHeight ? static_cast<int>(out.root_joint) : ch.joint;
    if (joint < 0 || joint >= static_cast<int>(out.joints) || ch.axis > 2)
      throw std::invalid_argument("DOF " + std::to_string(d) +
                                  " names a joint or axis out of range");
    if (out.group_of_joint[joint] < 0) out.group_of_joint[joint] = static_cast<int>(out.groups++);
    const uint32_t channel = ch.kind == DofKind::RootHeight ? 3u : static_cast<uint32_t>(ch.axis);
    out.dof_slot[d] = static_cast<uint32_t>(out.group_of_joint[joint]) * 4 + channel;
  }
  if (out.groups == 0) throw std::invalid_argument("the model has no DOFs");
  out.root_height_dof =
      has_root_height ? static_cast<uint32_t>(out.group_of_joint[out.root_joint] + 1) : 0u;
}

// Style weights, means and standing rises; the LUT's maps repacked into texture layers.
void pack_style_data_and_lut(const SynergyModel& model, const GpuAnimationLimits& limits,
                             GpuAnimationLayout& out) {
  const size_t sources = out.sources, groups = out.groups, styles = out.styles;
  const size_t texels = size_t(out.lut_resolution) * out.lut_resolution;
  out.style_data.assign(styles * groups * (sources + 1) + styles, glm::vec4(0.0f));
  const std::vector<float> rise = standing_root_offsets(model, out.rule);
  for (size_t s = 0; s < styles; ++s)
    out.style_data[styles * groups * (sources + 1) + s].x = rise[s];
  out.lut.assign(sources * groups * texels, glm::vec4(0.0f));
  uint32_t learned = 0;  // learned index of DOF d
  for (uint32_t d = 0; d < out.dof_count; ++d) {
    const DofChannel& ch = model.dofs[d];
    const size_t group = out.dof_slot[d] / 4, channel = out.dof_slot[d] % 4;
    for (size_t s = 0; s < styles; ++s) {
      out.style_data[styles * groups * sources + s * groups + group][channel] =
          ch.learned ? model.styles[s].means[learned] : ch.fill;
      if (!ch.learned) continue;
      for (size_t j = 0; j < sources; ++j)
        out.style_data[(s * groups + group) * sources + j][channel] =
            model.styles[s].weights[learned * sources + j];
    }
    if (!ch.learned) continue;
    // File layout [i * sources + j][row][col] -> layer j * groups + group, the DOF's channel.
    for (size_t j = 0; j < sources; ++j)
      for (size_t t = 0; t < texels; ++t)
        out.lut[(j * groups + group) * texels + t][channel] =
            model.lut.data[(learned * sources + j) * texels + t];
    ++learned;
  }
  if (out.style_data.size() > gpu::kAnimMaxStyleData ||
      out.style_data.size() * sizeof(glm::vec4) > limits.max_uniform_buffer_range)
    throw std::invalid_argument("the model's style data (" + std::to_string(styles) + " styles x " +
                                std::to_string(groups) +
                                " DOF groups) exceeds the GPU animation's uniform buffer");
}

// One joint table per body type (offsets = the type's bone lengths, its inverse binds), and
// per character its type, size and stance threshold.
void pack_bodies(const SynergyModel& model, const CrowdBodies& bodies,
                 const GpuAnimationLimits& limits, GpuAnimationLayout& out) {
  const uint64_t joints = out.joints, types = bodies.types.size();
  const uint64_t info_bytes = sizeof(gpu::JointInfo);
  if (types * joints > gpu::kAnimMaxJointInfos ||
      types * joints * info_bytes > limits.max_uniform_buffer_range)
    throw InputError(std::to_string(types) + " body types of " + std::to_string(joints) +
                     " joints exceed the GPU animation's joint table (at most " +
                     std::to_string(std::min<uint64_t>(gpu::kAnimMaxJointInfos * info_bytes,
                                                       limits.max_uniform_buffer_range) /
                                    (joints * info_bytes)) +
                     " types)");
  out.joint_info.resize(types * joints);
  for (size_t t = 0; t < types; ++t) {
    const BodyType& type = bodies.types[t];
    for (uint32_t k = 0; k < out.joints; ++k) {
      gpu::JointInfo& info = out.joint_info[t * joints + k];
      info.offset = glm::vec4(type.skeleton.offsets[k], 0.0f);
      info.rotation = glm::ivec4(out.group_of_joint[k] + 1, 0, 0, model.skeleton.parents[k]);
      for (int f = 0; f < 2; ++f) {  // the heel and toe (anim_layout.h: JointInfo)
        if (k == uint32_t(f == 0 ? out.left_foot : out.right_foot)) {
          info.offset.w = type.heel[size_t(f)].x;
          info.rotation.y = std::bit_cast<int32_t>(type.heel[size_t(f)].y);
        }
        if (int(k) == (f == 0 ? out.left_ball : out.right_ball)) {
          info.offset.w = type.toe[size_t(f)].x;
          info.rotation.y = std::bit_cast<int32_t>(type.toe[size_t(f)].y);
        }
      }
      const glm::mat4& ib = type.inverse_bind[k];
      for (int r = 0; r < 3; ++r)
        info.inverse_bind[r] = glm::vec4(ib[0][r], ib[1][r], ib[2][r], ib[3][r]);
    }
  }
  out.bodies.resize(out.characters);
  for (size_t c = 0; c < out.characters; ++c) {
    const CharacterBody& body = bodies.characters[c];
    const BodyType& type = bodies.types[body.type];
    out.bodies[c] = {body.type * out.joints,
                     body.type,
                     body.height_scale,
                     body.width_scale,
                     type.root_height_scale,
                     type.root_height_offset,
                     body_stance_height(type, body, out.rule.stance_height),
                     (body.height_scale != 1.0f || body.width_scale != 1.0f) ? 1u : 0u};
  }
}

// The passes' parameters: the model's, with w0 from the cadence; uncoupled.
gpu::AnimParams make_params(const SynergyModel& model, const GpuAnimationLayout& layout) {
  gpu::AnimParams p{};
  p.characters = layout.characters;
  p.sources = layout.sources;
  p.styles = layout.styles;
  p.learned = layout.learned;
  p.groups = layout.groups;
  p.joint_count = layout.joints;
  p.lut_resolution = layout.lut_resolution;
  p.lut_extent = model.lut.extent;
  p.lut_amplitude = model.lut.amplitude;
  p.w0_per_hz = static_cast<float>(2.0 * std::numbers::pi * model.lut.period_factor);
  p.lambda = static_cast<float>(model.oscillator.lambda);
  p.k = static_cast<float>(model.oscillator.k);
  p.alpha = static_cast<float>(model.oscillator.alpha);
  p.beta = static_cast<float>(model.oscillator.beta);
  p.dt = static_cast<float>(model.oscillator.dt);
  p.stance_height = layout.rule.stance_height;
  p.ankle_height = layout.rule.ankle_height;
  p.left_foot = layout.left_foot;
  p.right_foot = layout.right_foot;
  p.root_height_dof = layout.root_height_dof;
  p.root_height_fill = 0.0f;
  p.root_joint = layout.root_joint;
  return p;
}

}  // namespace

GpuAnimationSizes gpu_animation_sizes(const SynergyModel& model) {
  const uint64_t sources = model.sources,
                 joints = static_cast<uint64_t>(model.skeleton.joint_count());
  return {sizeof(glm::vec4),
          model.styles.size() * sizeof(float),
          2 * sources * sizeof(float),
          joint_groups(model) * sizeof(glm::vec4),
          joints * sizeof(gpu::SkinMatrix),
          sizeof(gpu::FeedbackGpu),
          sizeof(glm::vec4),
          sizeof(gpu::CharacterBodyGpu),
          sizeof(float),
          2 * sizeof(glm::vec4)};
}

uint64_t gpu_animation_bytes_per_character(const SynergyModel& model, uint32_t frames_in_flight) {
  const GpuAnimationSizes s = gpu_animation_sizes(model);
  // state + stage A + stage B + sums (same size each), per-slot controls/blends/readback.
  return 4 * s.state + s.dofs + s.skins + s.feedback + s.bounds + s.bodies +
         frames_in_flight * (s.controls + s.blends + s.gaits + s.plants + s.feedback);
}

uint64_t gpu_animation_max_characters(const SynergyModel& model, uint32_t frames_in_flight,
                                      const GpuAnimationLimits& limits) {
  const GpuAnimationSizes sz = gpu_animation_sizes(model);
  uint64_t most =
      limits.max_storage_buffer_range / std::max<uint64_t>({sz.skins, sz.dofs, sz.state, 1});
  if (limits.device_local_bytes > 0)
    most = std::min<uint64_t>(
        most,
        limits.device_local_bytes * 3 / 4 /
            std::max<uint64_t>(gpu_animation_bytes_per_character(model, frames_in_flight), 1));
  return most;
}

GpuAnimationLayout build_gpu_animation_layout(const SynergyModel& model, const CrowdBodies& bodies,
                                              std::span<const CharacterControl> controls,
                                              std::span<const float> blends,
                                              std::span<const float> phase,
                                              uint32_t frames_in_flight,
                                              const GpuAnimationLimits& limits) {
  check_inputs(model, bodies, controls, blends, phase, frames_in_flight);
  GpuAnimationLayout out;
  out.characters = static_cast<uint32_t>(controls.size());
  out.sources = model.sources;
  out.styles = static_cast<uint32_t>(model.styles.size());
  out.learned = static_cast<uint32_t>(model.learned_count());
  out.dof_count = static_cast<uint32_t>(model.dofs.size());
  out.joints = static_cast<uint32_t>(model.skeleton.joint_count());
  out.lut_resolution = model.lut.resolution;
  out.rule = contact_rule(model);
  check_capacity(model, out.characters, frames_in_flight, limits);
  assign_dof_groups(model, out);
  pack_style_data_and_lut(model, limits, out);
  out.left_foot = find_joint(model.skeleton, "lfoot");
  out.right_foot = find_joint(model.skeleton, "rfoot");
  const LegJoints left = leg_or_none(model.skeleton, 0), right = leg_or_none(model.skeleton, 1);
  out.left_hip = left.hip;
  out.left_knee = left.knee;
  out.right_hip = right.hip;
  out.right_knee = right.knee;
  const ToePoints left_toe = toe_points(model.skeleton, left), right_toe = toe_points(model.skeleton, right);
  out.left_ball = left_toe.ball;
  out.left_tip = left_toe.tip;
  out.right_ball = right_toe.ball;
  out.right_tip = right_toe.tip;
  pack_bodies(model, bodies, limits, out);  // after the feet and balls: their joints carry the heels and toes
  out.params = make_params(model, out);

  // y then y', on the limit cycle at the character's phase (the CPU drive's start; the GPU
  // computes w0 from the controls every step).
  const size_t n = out.characters, sources = out.sources;
  std::vector<float> cadence(n), w0(n);
  for (size_t c = 0; c < n; ++c) cadence[c] = controls[c].cadence_hz;
  out.initial_state.resize(2 * n * sources);
  const std::span<float> state(out.initial_state);
  limit_cycle_start(model, cadence, phase, static_cast<int>(sources), w0, state.first(n * sources),
                    state.subspan(n * sources));
  return out;
}

}  // namespace crowdsynth
