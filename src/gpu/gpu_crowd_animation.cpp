#include "gpu/gpu_crowd_animation.h"

#include <algorithm>
#include <bit>
#include <cassert>
#include <cstddef>
#include <cmath>
#include <cstring>
#include <numbers>
#include <stdexcept>
#include <string>

#include "anim/oscillator_drive.h"
#include "anim/oscillator_network.h"
#include "base/input_error.h"
#include "vk/check.h"
#include "vk/context.h"
#include "vk/image.h"
#include "vk/pipeline.h"
#include "vk/timestamps.h"

namespace crowdsynth {

static_assert(sizeof(gpu::AnimParams) == 24 * 4);
static_assert(sizeof(gpu::JointInfo) == 80);
static_assert(sizeof(gpu::FeedbackGpu) == 32);
static_assert(sizeof(gpu::CharacterBodyGpu) == 32);
static_assert(offsetof(gpu::CharacterBodyGpu, stance_height) == 24);

namespace {


constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
constexpr VkBufferUsageFlags kStorageCopy =
    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;

int find_joint(const Skeleton& s, const char* name) {
  for (int j = 0; j < s.joint_count(); ++j)
    if (s.names[j] == name) return j;
  throw std::invalid_argument(std::string("the model's skeleton has no joint \"") + name + "\"");
}

struct Sizes {
  VkDeviceSize controls, blends, state, dofs, skins, feedback, bounds, bodies, gaits;
};

// Joints with DOFs (one vec4 group each in the GPU layout).
size_t joint_groups(const SynergyModel& m) {
  std::vector<bool> used(static_cast<size_t>(m.skeleton.joint_count()), false);
  for (const DofChannel& ch : m.dofs)
    if (ch.kind != DofKind::RootHeight && ch.joint >= 0 && ch.joint < m.skeleton.joint_count()) used[ch.joint] = true;
  size_t n = 0;
  for (bool u : used) n += u;
  return std::max<size_t>(n, 1);
}

Sizes per_character_sizes(const SynergyModel& m) {
  const VkDeviceSize S = m.sources, J = static_cast<VkDeviceSize>(m.skeleton.joint_count());
  return {sizeof(glm::vec4),
          m.styles.size() * sizeof(float),
          2 * S * sizeof(float),
          joint_groups(m) * sizeof(glm::vec4),
          J * sizeof(gpu::SkinMatrix),
          sizeof(gpu::FeedbackGpu),
          sizeof(glm::vec4),
          sizeof(gpu::CharacterBodyGpu),
          sizeof(float)};
}

}  // namespace

uint64_t GpuCrowdAnimation::max_characters(const vk::Context& ctx, const SynergyModel& m,
                                           uint32_t frames_in_flight) {
  const Sizes sz = per_character_sizes(m);
  const auto& info = ctx.info();
  uint64_t n = info.max_storage_buffer_range / std::max<uint64_t>({sz.skins, sz.dofs, sz.state, 1});
  if (info.device_local_bytes > 0)
    n = std::min<uint64_t>(n, info.device_local_bytes * 3 / 4 /
                                  std::max<uint64_t>(gpu_state_bytes_per_character(m, frames_in_flight), 1));
  return n;
}

size_t GpuCrowdAnimation::gpu_state_bytes_per_character(const SynergyModel& m, uint32_t frames_in_flight) {
  const Sizes s = per_character_sizes(m);
  // state + stage A + stage B + sums (same size each), per-slot controls/blends/readback.
  return size_t(4 * s.state + s.dofs + s.skins + s.feedback + s.bounds + s.bodies +
                frames_in_flight * (s.controls + s.blends + s.gaits + s.feedback));
}

GpuCrowdAnimation::GpuCrowdAnimation(const vk::Context& ctx, const SynergyModel& model,
                                     std::span<const glm::mat4> inverse_bind,
                                     std::span<const CharacterControl> controls, std::span<const float> blends,
                                     std::span<const float> phase, const GpuCrowdAnimationDesc& desc)
    : GpuCrowdAnimation(ctx, model, [&] {
        if (inverse_bind.size() != static_cast<size_t>(model.skeleton.joint_count()))
          throw std::invalid_argument("mesh is bound to " + std::to_string(inverse_bind.size()) +
                                      " joints, the model's skeleton has " +
                                      std::to_string(model.skeleton.joint_count()));
        return uniform_bodies(model.skeleton, inverse_bind, controls.size());
      }(), controls, blends, phase, desc) {}

GpuCrowdAnimation::GpuCrowdAnimation(const vk::Context& ctx, const SynergyModel& model, const CrowdBodies& bodies,
                                     std::span<const CharacterControl> controls, std::span<const float> blends,
                                     std::span<const float> phase, const GpuCrowdAnimationDesc& desc)
    : ctx_(ctx),
      model_(model),
      desc_(desc),
      characters_(static_cast<int>(controls.size())),
      sources_(model.sources),
      learned_(static_cast<uint32_t>(model.learned_count())),

      dof_count_(static_cast<uint32_t>(model.dofs.size())),
      joints_(static_cast<uint32_t>(model.skeleton.joint_count())),
      controls_(controls.begin(), controls.end()),
      blends_(blends.begin(), blends.end()) {
  if (model.lut.resolution == 0) throw std::invalid_argument("the model has no baked lookup table (LUTS section)");
  if (characters_ == 0) throw std::invalid_argument("the crowd needs at least one character");
  if (phase.size() != controls.size()) throw std::invalid_argument("one phase per character is needed");
  if (blends_.size() != controls_.size() * model.styles.size())
    throw std::invalid_argument("blends must hold one weight per character and style");
  bodies.validate(model.skeleton, controls.size());
  if (sources_ == 0 || sources_ > gpu::kAnimMaxSources || model.styles.empty() ||
      model.styles.size() > gpu::kAnimMaxStyles || joints_ > gpu::kAnimMaxJoints)
    throw std::invalid_argument("the model exceeds the GPU animation limits (" + std::to_string(gpu::kAnimMaxSources) +
                                " sources, " + std::to_string(gpu::kAnimMaxStyles) + " styles, " +
                                std::to_string(gpu::kAnimMaxJoints) + " joints)");
  if (desc.frames_in_flight == 0) throw std::invalid_argument("frames_in_flight must be > 0");
  for (int j = 0; j < static_cast<int>(joints_); ++j)
    if (model.skeleton.parents[j] >= j) throw std::invalid_argument("skeleton joints must be stored parents first");
  for (const CharacterControl& c : controls_)
    if (!(c.cadence_hz > 0.0f)) throw std::invalid_argument("cadence must be > 0");
  rule_ = contact_rule(model);

  // The FK pass stores the skin matrices as 64-bit words in a scalar-layout block (anim_fk.comp).
  {
    VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
    VkPhysicalDeviceFeatures2 f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
    vkGetPhysicalDeviceFeatures2(ctx.physical_device(), &f);
    if (!f.features.shaderInt64 || !f12.scalarBlockLayout)
      throw InputError("the Vulkan device lacks shaderInt64 or scalarBlockLayout (needed by the FK pass)");
  }
  // Capacity check before any allocation: the largest buffer against the storage-buffer range,
  // the total against the device-local heap.
  const Sizes sz = per_character_sizes(model);
  const VkDeviceSize n = static_cast<VkDeviceSize>(characters_);
  const VkDeviceSize largest = n * std::max({sz.skins, sz.dofs, sz.state});
  const VkDeviceSize total = n * gpu_state_bytes_per_character(model, desc.frames_in_flight);
  const auto& info = ctx.info();
  if (largest > info.max_storage_buffer_range)
    throw InputError(std::to_string(characters_) + " characters need a " + std::to_string(largest >> 20) +
                     " MiB buffer; the device allows " + std::to_string(info.max_storage_buffer_range >> 20) +
                     " MiB per storage buffer (at most " +
                     std::to_string(info.max_storage_buffer_range / std::max({sz.skins, sz.dofs, sz.state})) +
                     " characters)");
  if (info.device_local_bytes > 0 && total > info.device_local_bytes * 3 / 4)
    throw InputError(std::to_string(characters_) + " characters need " + std::to_string(total >> 20) +
                     " MiB of GPU memory; the device has " + std::to_string(info.device_local_bytes >> 20) +
                     " MiB (at most 3/4 of it is used)");

  // --- shared model data -------------------------------------------------------------------
  // GPU DOF layout: one vec4 group per joint that has DOFs (xyz = its rotation vector; the root
  // group's w = the root height). A fixed DOF is a mean with zero weights and maps.
  const uint32_t S = sources_, res = model.lut.resolution;
  const size_t styles = model.styles.size();
  std::vector<int> group_of_joint(joints_, -1);
  struct Slot {
    int group = -1, channel = 0;
  };
  std::vector<Slot> slot_of_dof(dof_count_);
  uint32_t root_joint = 0;
  bool has_root_height = false;
  for (const DofChannel& ch : model.dofs) {
    if (ch.kind == DofKind::RootRotation) root_joint = static_cast<uint32_t>(ch.joint);
    if (ch.kind == DofKind::RootHeight) {
      has_root_height = true;
      root_joint = static_cast<uint32_t>(std::max(ch.joint, 0));
    }
  }
  if (root_joint >= joints_ || model.skeleton.parents[root_joint] >= 0)
    throw std::invalid_argument("the root rotation and height DOFs must be on the root joint");
  for (uint32_t d = 0; d < dof_count_; ++d) {
    const DofChannel& ch = model.dofs[d];
    const int joint = ch.kind == DofKind::RootHeight ? static_cast<int>(root_joint) : ch.joint;
    if (joint < 0 || joint >= static_cast<int>(joints_) || ch.axis > 2)
      throw std::invalid_argument("DOF " + std::to_string(d) + " names a joint or axis out of range");
    if (group_of_joint[joint] < 0) group_of_joint[joint] = static_cast<int>(groups_++);
    slot_of_dof[d] = {group_of_joint[joint], ch.kind == DofKind::RootHeight ? 3 : ch.axis};
  }
  if (groups_ == 0) throw std::invalid_argument("the model has no DOFs");
  const uint32_t G = groups_;
  gpu_slot_.resize(dof_count_);
  for (uint32_t d = 0; d < dof_count_; ++d) gpu_slot_[d] = static_cast<uint32_t>(slot_of_dof[d].group * 4 + slot_of_dof[d].channel);
  // Weights, means, then per style its standing root rise (standing_root_offsets) in x.
  std::vector<glm::vec4> style_data(styles * G * (S + 1) + styles, glm::vec4(0.0f));
  {
    const std::vector<float> rise = standing_root_offsets(model, contact_rule(model));
    for (size_t s = 0; s < styles; ++s) style_data[styles * G * (S + 1) + s].x = rise[s];
  }
  std::vector<glm::vec4> lut(size_t(S) * G * res * res, glm::vec4(0.0f));
  {
    uint32_t i = 0;  // learned index
    for (uint32_t d = 0; d < dof_count_; ++d) {
      const DofChannel& ch = model.dofs[d];
      const Slot sl = slot_of_dof[d];
      for (size_t s = 0; s < styles; ++s) {
        glm::vec4& mean = style_data[styles * G * S + s * G + sl.group];
        mean[sl.channel] = ch.learned ? model.styles[s].means[i] : ch.fill;
        if (!ch.learned) continue;
        for (uint32_t j = 0; j < S; ++j) style_data[(s * G + sl.group) * S + j][sl.channel] = model.styles[s].weights[i * S + j];
      }
      if (!ch.learned) continue;
      // LUT: file layout [i * S + j][row][col] -> texture layer j * G + group, the DOF's channel.
      for (uint32_t j = 0; j < S; ++j)
        for (uint32_t t = 0; t < res * res; ++t)
          lut[(size_t(j) * G + sl.group) * res * res + t][sl.channel] = model.lut.data[(size_t(i) * S + j) * res * res + t];
      ++i;
    }
  }
  // One joint table per body type (offsets = the type's bone lengths, its inverse binds).
  // Both are uniform buffers (shaders/shared/anim_layout.h): their sizes against the shaders'
  // arrays and the device's uniform-buffer range.
  const VkDeviceSize uniform_range = ctx.properties().limits.maxUniformBufferRange;
  if (style_data.size() > gpu::kAnimMaxStyleData || style_data.size() * sizeof(glm::vec4) > uniform_range)
    throw std::invalid_argument("the model's style data (" + std::to_string(styles) + " styles x " +
                                std::to_string(G) + " DOF groups) exceeds the GPU animation's uniform buffer");
  if (bodies.types.size() * joints_ > gpu::kAnimMaxJointInfos ||
      bodies.types.size() * joints_ * sizeof(gpu::JointInfo) > uniform_range)
    throw InputError(std::to_string(bodies.types.size()) + " body types of " + std::to_string(joints_) +
                     " joints exceed the GPU animation's joint table (at most " +
                     std::to_string(std::min<VkDeviceSize>(gpu::kAnimMaxJointInfos * sizeof(gpu::JointInfo), uniform_range) /
                                    (joints_ * sizeof(gpu::JointInfo))) +
                     " types)");
  std::vector<gpu::JointInfo> joint_info(bodies.types.size() * joints_);
  for (size_t t = 0; t < bodies.types.size(); ++t) {
    const BodyType& type = bodies.types[t];
    for (uint32_t k = 0; k < joints_; ++k) {
      gpu::JointInfo& info = joint_info[t * joints_ + k];
      info.offset = glm::vec4(type.skeleton.offsets[k], 0.0f);
      info.rotation = glm::ivec4(group_of_joint[k] + 1, 0, 0, model.skeleton.parents[k]);
      const glm::mat4& ib = type.inverse_bind[k];
      for (int r = 0; r < 3; ++r) info.inverse_bind[r] = glm::vec4(ib[0][r], ib[1][r], ib[2][r], ib[3][r]);
    }
  }
  std::vector<gpu::CharacterBodyGpu> body_data(n);
  for (VkDeviceSize c = 0; c < n; ++c) {
    const CharacterBody& b = bodies.characters[c];
    const BodyType& type = bodies.types[b.type];
    body_data[c] = {b.type * joints_,
                    b.type,
                    b.height_scale,
                    b.width_scale,
                    type.root_height_scale,
                    type.root_height_offset,
                    body_stance_height(type, b, rule_.stance_height),
                    (b.height_scale != 1.0f || b.width_scale != 1.0f) ? 1u : 0u};
  }
  const uint32_t root_height_dof = has_root_height ? static_cast<uint32_t>(group_of_joint[root_joint] + 1) : 0u;
  const float root_height_fill = 0.0f;

  // The maps as an RGBA32F texture array sampled with bilinear filtering.
  {
    VkFormatProperties fp;
    vkGetPhysicalDeviceFormatProperties(ctx.physical_device(), VK_FORMAT_R32G32B32A32_SFLOAT, &fp);
    if (!(fp.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT))
      throw InputError("the Vulkan device cannot filter RGBA32F textures linearly (needed for the source maps)");
    vk::ImageDesc id;
    id.width = res;
    id.height = res;
    id.layers = S * G;
    id.array_view = true;
    id.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    id.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    id.debug_name = "source lookup table";
    lut_image_ = vk::Image(ctx, id);
    vk::upload_image(ctx, lut_image_, lut.data(), lut.size() * sizeof(glm::vec4));
    lut_sampler_ = vk::create_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
    shared_bytes_ += lut.size() * sizeof(glm::vec4);
  }

  auto device_buffer = [&](const void* data, VkDeviceSize bytes, const char* name,
                           VkBufferUsageFlags usage = kStorageCopy) {
    vk::Buffer b(ctx, std::max<VkDeviceSize>(bytes, 16), usage, vk::MemoryUse::DeviceLocal, name);
    if (data) b.upload(ctx, data, bytes);
    shared_bytes_ += bytes;
    return b;
  };
  style_data_ = device_buffer(style_data.data(), style_data.size() * sizeof(glm::vec4), "style weights and means",
                              VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  joint_info_ = device_buffer(joint_info.data(), joint_info.size() * sizeof(gpu::JointInfo), "joint info",
                              VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT);
  bodies_ = device_buffer(body_data.data(), body_data.size() * sizeof(gpu::CharacterBodyGpu), "character bodies");
  shared_bytes_ -= body_data.size() * sizeof(gpu::CharacterBodyGpu);  // per character, not shared
  const int32_t empty_graph[2] = {0, 0};
  graph_ = device_buffer(empty_graph, sizeof(empty_graph), "coupling graph");
  edge_weights_ = device_buffer(nullptr, 16, "coupling edge weights");

  // --- per-character buffers ---------------------------------------------------------------
  state_ = vk::Buffer(ctx, n * sz.state, kStorageCopy, vk::MemoryUse::DeviceLocal, "oscillator state");
  stage_a_ = vk::Buffer(ctx, n * sz.state, kStorage, vk::MemoryUse::DeviceLocal, "oscillator stage A");
  stage_b_ = vk::Buffer(ctx, n * sz.state, kStorage, vk::MemoryUse::DeviceLocal, "oscillator stage B");
  sums_ = vk::Buffer(ctx, n * sz.state, kStorage, vk::MemoryUse::DeviceLocal, "oscillator RK4 sums");
  dofs_ = vk::Buffer(ctx, n * sz.dofs, kStorageCopy, vk::MemoryUse::DeviceLocal, "dofs");
  skins_ = vk::Buffer(ctx, n * sz.skins, kStorageCopy, vk::MemoryUse::DeviceLocal, "animated skin matrices");
  feedback_gpu_ = vk::Buffer(ctx, n * sz.feedback, kStorageCopy, vk::MemoryUse::DeviceLocal, "foot feedback");
  bounds_ = vk::Buffer(ctx, n * sz.bounds, kStorageCopy, vk::MemoryUse::DeviceLocal, "character bounds");
  params_ = vk::Buffer(ctx, sizeof(gpu::AnimParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, vk::MemoryUse::Upload,
                       "animation parameters");
  for (uint32_t s = 0; s < desc.frames_in_flight; ++s) {
    control_slots_.emplace_back(ctx, n * sz.controls, kStorage, vk::MemoryUse::Upload, "controls");
    blend_slots_.emplace_back(ctx, n * sz.blends, kStorage, vk::MemoryUse::Upload, "blends");
    gait_slots_.emplace_back(ctx, n * sz.gaits, kStorage, vk::MemoryUse::Upload, "stride amplitudes");
    feedback_readback_.emplace_back(ctx, n * sz.feedback, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUse::Readback,
                                    "feedback readback");
  }
  slot_has_feedback_.assign(desc.frames_in_flight, false);

  // Root parameters: the model's, with w0 from the cadence.
  {
    gpu::AnimParams p{};
    p.characters = static_cast<uint32_t>(characters_);
    p.sources = S;
    p.styles = static_cast<uint32_t>(model.styles.size());
    p.learned = learned_;
    p.groups = G;
    p.joint_count = joints_;
    p.lut_resolution = res;
    p.lut_extent = model.lut.extent;
    p.lut_amplitude = model.lut.amplitude;
    p.w0_per_hz = static_cast<float>(2.0 * std::numbers::pi * model.lut.period_factor);
    p.lambda = static_cast<float>(model.oscillator.lambda);
    p.k = static_cast<float>(model.oscillator.k);
    p.alpha = static_cast<float>(model.oscillator.alpha);
    p.beta = static_cast<float>(model.oscillator.beta);
    p.dt = static_cast<float>(model.oscillator.dt);
    p.stance_height = rule_.stance_height;
    p.left_foot = static_cast<uint32_t>(find_joint(model.skeleton, "lfoot"));
    p.right_foot = static_cast<uint32_t>(find_joint(model.skeleton, "rfoot"));
    p.root_height_dof = root_height_dof;
    p.root_height_fill = root_height_fill;
    p.root_joint = root_joint;
    *params_.mapped_as<gpu::AnimParams>() = p;
  }

  // Initial oscillator state: y then y', on the limit cycle at the character's phase (the CPU
  // drive's limit_cycle_start; the GPU computes w0 from the controls every step).
  {
    std::vector<float> init(size_t(2) * n * S), cadence(n), w0(n);
    for (size_t c = 0; c < n; ++c) cadence[c] = controls_[c].cadence_hz;
    const std::span<float> all(init);
    limit_cycle_start(model, cadence, phase, int(S), w0, all.first(size_t(n) * S), all.subspan(size_t(n) * S));
    state_.upload(ctx, init.data(), init.size() * sizeof(float));
  }

  // --- pipelines ---------------------------------------------------------------------------
  const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
  std::vector<vk::DescriptorBinding> bindings = {{gpu::kAnimBindingParams, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cs}};
  for (uint32_t b = gpu::kAnimBindingControls; b <= gpu::kAnimBindingGaits; ++b) {
    bindings.push_back({b, b == gpu::kAnimBindingLut ? VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER
                           : (b == gpu::kAnimBindingStyleData || b == gpu::kAnimBindingJoints) ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER
                                                     : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, cs});
  }
  set_layout_ = vk::create_descriptor_set_layout(ctx, bindings);
  pool_ = vk::create_descriptor_pool(ctx, bindings, desc.frames_in_flight);
  for (uint32_t s = 0; s < desc.frames_in_flight; ++s)
    sets_.push_back(vk::allocate_descriptor_set(ctx, pool_, set_layout_));
  write_params(false, false);
  layout_ = vk::create_pipeline_layout(ctx, {set_layout_.get()}, sizeof(gpu::OscillatorPush), cs);
  oscillators_ = vk::create_compute_pipeline(ctx, "anim_oscillators.comp", layout_, {{0, S}});
  mix_ = vk::create_compute_pipeline(ctx, "anim_mix.comp", layout_, {{0, S}, {1, static_cast<uint32_t>(styles)}, {2, G}});
  std::vector<vk::SpecializationValue> fk_constants = {{1, joints_}};
  for (uint32_t k = 0; k < joints_; ++k)
    fk_constants.push_back({2 + k, static_cast<uint32_t>(model.skeleton.parents[k])});
  fk_constants.push_back({34, G});
  fk_constants.push_back({35, root_joint});
  fk_constants.push_back({36, static_cast<uint32_t>(find_joint(model.skeleton, "lfoot"))});
  fk_constants.push_back({37, static_cast<uint32_t>(find_joint(model.skeleton, "rfoot"))});
  fk_constants.push_back({38, root_height_dof});
  for (uint32_t k = 0; k < joints_; ++k) fk_constants.push_back({64 + k, static_cast<uint32_t>(group_of_joint[k] + 1)});
  if (bodies.types.size() == 1) {  // the joint table as constants (anim_fk.comp)
    fk_constants.push_back({96, VK_TRUE});
    for (uint32_t k = 0; k < joints_; ++k) {
      const gpu::JointInfo& info = joint_info[k];
      const float table[15] = {info.offset.x,           info.offset.y,           info.offset.z,
                               info.inverse_bind[0][0], info.inverse_bind[0][1], info.inverse_bind[0][2],
                               info.inverse_bind[0][3], info.inverse_bind[1][0], info.inverse_bind[1][1],
                               info.inverse_bind[1][2], info.inverse_bind[1][3], info.inverse_bind[2][0],
                               info.inverse_bind[2][1], info.inverse_bind[2][2], info.inverse_bind[2][3]};
      for (uint32_t i = 0; i < 15; ++i) fk_constants.push_back({128 + 16 * k + i, std::bit_cast<uint32_t>(table[i])});
    }
  }
  fk_ = vk::create_compute_pipeline(ctx, "anim_fk.comp", layout_, fk_constants);

  for (uint32_t s = 0; s < desc.frames_in_flight; ++s) own_slots_.emplace_back(ctx);
  own_in_flight_.assign(desc.frames_in_flight, false);

  // Pose at t = 0 so that feedback and skins are valid before the first step.
  feedback_.resize(controls_.size());
  vk::submit_one_shot(ctx, [&](VkCommandBuffer cmd) { record_step(cmd, 0, 0.0); });
  read_feedback(0);
  slot_has_feedback_[0] = false;
}

GpuCrowdAnimation::~GpuCrowdAnimation() {
  if (ctx_.device() != VK_NULL_HANDLE) vkDeviceWaitIdle(ctx_.device());
}

void GpuCrowdAnimation::write_params(bool coupled, bool weighted) {
  gpu::AnimParams* p = params_.mapped_as<gpu::AnimParams>();
  p->coupled = coupled ? 1u : 0u;
  p->weighted = weighted ? 1u : 0u;
  coupled_ = coupled;
  for (uint32_t s = 0; s < sets_.size(); ++s) {
    const VkDescriptorType sb = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    vk::write_descriptors(ctx_, sets_[s],
                          {{gpu::kAnimBindingParams, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, params_.get()},
                           {gpu::kAnimBindingControls, sb, control_slots_[s].get()},
                           {gpu::kAnimBindingBlends, sb, blend_slots_[s].get()},
                           {gpu::kAnimBindingState, sb, state_.get()},
                           {gpu::kAnimBindingStageA, sb, stage_a_.get()},
                           {gpu::kAnimBindingStageB, sb, stage_b_.get()},
                           {gpu::kAnimBindingSums, sb, sums_.get()},
                           {gpu::kAnimBindingGraph, sb, graph_.get()},
                           {gpu::kAnimBindingEdgeWeights, sb, edge_weights_.get()},
                           {gpu::kAnimBindingStyleData, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, style_data_.get()},
                           {gpu::kAnimBindingBodies, sb, bodies_.get()},
                           {gpu::kAnimBindingDofs, sb, dofs_.get()},
                           {gpu::kAnimBindingJoints, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, joint_info_.get()},
                           {gpu::kAnimBindingSkins, sb, skins_.get()},
                           {gpu::kAnimBindingFeedback, sb, feedback_gpu_.get()},
                           {gpu::kAnimBindingBounds, sb, bounds_.get()},
                           {gpu::kAnimBindingGaits, sb, gait_slots_[s].get()}});
    vk::write_image_descriptor(ctx_, sets_[s], gpu::kAnimBindingLut, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                               lut_image_.view(), lut_sampler_.get(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
  }
}

void GpuCrowdAnimation::set_coupling(const CouplingGraph* graph) {
  if (graph && graph->nodes() != characters_)
    throw std::invalid_argument("coupling graph has " + std::to_string(graph->nodes()) + " nodes for " +
                                std::to_string(characters_) + " characters");
  if (graph) {
    // The CPU network's checks (offsets, neighbour range, weights size) on a throwaway state.
    OscillatorState<float> probe(characters_, static_cast<int>(sources_), model_.oscillator.w0);
    OscillatorWorkspace<float> ws(characters_, static_cast<int>(sources_));
    validate_oscillator_network(probe, model_.oscillator, graph, ws);
  }
  drain();
  VK_CHECK(vkDeviceWaitIdle(ctx_.device()));
  const bool coupled = graph != nullptr && model_.oscillator.beta != 0.0 && !graph->neighbours.empty();
  if (coupled) {
    std::vector<int32_t> packed(graph->offsets.begin(), graph->offsets.end());
    packed.insert(packed.end(), graph->neighbours.begin(), graph->neighbours.end());
    const VkDeviceSize bytes = packed.size() * sizeof(int32_t);
    if (bytes > graph_.size())
      graph_ = vk::Buffer(ctx_, bytes, kStorageCopy, vk::MemoryUse::DeviceLocal, "coupling graph");
    graph_.upload(ctx_, packed.data(), bytes);
    if (!graph->weights.empty()) {
      const VkDeviceSize wbytes = graph->weights.size() * sizeof(float);
      if (wbytes > edge_weights_.size())
        edge_weights_ = vk::Buffer(ctx_, wbytes, kStorageCopy, vk::MemoryUse::DeviceLocal, "coupling edge weights");
      edge_weights_.upload(ctx_, graph->weights.data(), wbytes);
    }
  }
  write_params(coupled, coupled && !graph->weights.empty());
}

void GpuCrowdAnimation::set_coupling_strength(float strength) {
  coupling_strength_ = checked_coupling_strength(strength);
}

void GpuCrowdAnimation::barrier(VkCommandBuffer cmd) const {
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_WRITE_BIT | VK_ACCESS_2_SHADER_READ_BIT,
                     VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT);
}

void GpuCrowdAnimation::read_feedback(uint32_t slot) {
  const vk::Buffer& rb = feedback_readback_.at(slot);
  rb.invalidate(ctx_);
  const gpu::FeedbackGpu* src = rb.mapped_as<const gpu::FeedbackGpu>();
  for (int c = 0; c < characters_; ++c) {
    CharacterFeedback& f = feedback_[c];
    f.left_foot = glm::vec3(src[c].left_foot);
    f.right_foot = glm::vec3(src[c].right_foot);
    f.phase = src[c].left_foot.w;
    f.contacts = static_cast<uint32_t>(src[c].right_foot.w);
  }
}

int GpuCrowdAnimation::record_step(VkCommandBuffer cmd, uint32_t slot, double dt, vk::TimestampPool* timestamps,
                                   uint32_t first_stamp) {
  assert(slot < desc_.frames_in_flight);
  if (slot_has_feedback_[slot]) read_feedback(slot);
  // Controls and blends of this step.
  glm::vec4* controls = control_slots_[slot].mapped_as<glm::vec4>();
  float* gaits = gait_slots_[slot].mapped_as<float>();
  for (int c = 0; c < characters_; ++c) {
    const CharacterControl& k = controls_[c];
    assert(valid_control(k));
    controls[c] = glm::vec4(k.position, k.heading, k.cadence_hz);
    gaits[c] = k.gait;
  }
  std::memcpy(blend_slots_[slot].mapped(), blends_.data(), blends_.size() * sizeof(float));

  // Substeps: as oscillator_advance (the state depends on the number of substeps only).
  const int substeps = take_substeps(pending_s_, model_.oscillator.dt, dt);
  substeps_ += substeps;

  // Earlier work of the queue (the previous step's passes, the draws reading the skin matrices,
  // the feedback copy) before this step writes.
  vk::memory_barrier(cmd,
                     VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT |
                         VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                     VK_ACCESS_2_SHADER_WRITE_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                     VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT);
  VkDescriptorSet set = sets_[slot];
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &set, 0, nullptr);
  const uint32_t groups = (static_cast<uint32_t>(characters_) + gpu::kAnimWorkgroup - 1) / gpu::kAnimWorkgroup;
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, oscillators_);
  if (!coupled_) {
    if (substeps > 0) {
      gpu::OscillatorPush push{static_cast<uint32_t>(substeps), 0, 1.0f, 0};
      vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
      vkCmdDispatch(cmd, groups, 1, 1);
      barrier(cmd);
    }
  } else {
    for (int s = 0; s < substeps; ++s) {
      for (uint32_t stage = 0; stage < 4; ++stage) {
        gpu::OscillatorPush push{1, stage, coupling_strength_, 0};
        vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
        vkCmdDispatch(cmd, groups, 1, 1);
        barrier(cmd);
      }
    }
  }
  if (timestamps) timestamps->write(cmd, first_stamp, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, mix_);
  vkCmdDispatch(cmd, groups, 1, 1);
  barrier(cmd);
  if (timestamps) timestamps->write(cmd, first_stamp + 1, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, fk_);
  vkCmdDispatch(cmd, groups, 1, 1);
  if (timestamps) timestamps->write(cmd, first_stamp + 2, VK_PIPELINE_STAGE_2_ALL_COMMANDS_BIT);
  // Results to the feedback copy, the renderer (skins: vertex shaders; bounds: culling compute)
  // and the next step.
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_WRITE_BIT,
                     VK_PIPELINE_STAGE_2_TRANSFER_BIT | VK_PIPELINE_STAGE_2_VERTEX_SHADER_BIT |
                         VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                     VK_ACCESS_2_TRANSFER_READ_BIT | VK_ACCESS_2_SHADER_READ_BIT);
  const VkBufferCopy copy{0, 0, static_cast<VkDeviceSize>(characters_) * sizeof(gpu::FeedbackGpu)};
  vkCmdCopyBuffer(cmd, feedback_gpu_.get(), feedback_readback_[slot].get(), 1, &copy);
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                     VK_ACCESS_2_HOST_READ_BIT);
  slot_has_feedback_[slot] = true;
  return substeps;
}

void GpuCrowdAnimation::step(double dt) {
  const uint32_t slot = next_own_slot_;
  next_own_slot_ = (next_own_slot_ + 1) % desc_.frames_in_flight;
  VkCommandBuffer cmd = own_slots_[slot].begin(ctx_);  // waits for this slot's previous step
  record_step(cmd, slot, dt);
  submit_own_step(slot);
}

void GpuCrowdAnimation::replay_step(std::span<const float> y, std::span<const float> ydot) {
  const size_t n = size_t(characters_) * sources_;
  if (y.size() != n || ydot.size() != n) throw std::invalid_argument("oscillator state size mismatch");
  if (state_uploads_.empty())
    for (uint32_t s = 0; s < desc_.frames_in_flight; ++s)
      state_uploads_.emplace_back(ctx_, state_.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUse::Upload,
                                  "replayed oscillator state");
  const uint32_t slot = next_own_slot_;
  next_own_slot_ = (next_own_slot_ + 1) % desc_.frames_in_flight;
  // Waits for this slot's previous step, so its upload buffer is free.
  VkCommandBuffer cmd = own_slots_[slot].begin(ctx_);
  float* upload = state_uploads_[slot].mapped_as<float>();
  std::memcpy(upload, y.data(), n * sizeof(float));
  std::memcpy(upload + n, ydot.data(), n * sizeof(float));
  // Earlier passes that read or wrote the state finish before the copy overwrites it; record_step's
  // first barrier then makes the copy visible to the passes.
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                     VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                     VK_ACCESS_2_TRANSFER_WRITE_BIT);
  const VkBufferCopy copy{0, 0, static_cast<VkDeviceSize>(2 * n * sizeof(float))};
  vkCmdCopyBuffer(cmd, state_uploads_[slot].get(), state_.get(), 1, &copy);
  pending_s_ = 0.0;  // the replayed state is that of whole substeps: none is pending
  record_step(cmd, slot, 0.0);
  submit_own_step(slot);
}

void GpuCrowdAnimation::submit_own_step(uint32_t slot) {
  own_slots_[slot].submit(ctx_);
  own_in_flight_[slot] = true;
  // Feedback of the previous step: wait for it (it was submitted before this one).
  const uint32_t previous = (slot + desc_.frames_in_flight - 1) % desc_.frames_in_flight;
  if (previous != slot && own_in_flight_[previous]) {
    own_slots_[previous].wait(ctx_);
    read_feedback(previous);
    slot_has_feedback_[previous] = false;
  } else if (previous == slot) {
    own_slots_[slot].wait(ctx_);
    read_feedback(slot);
    slot_has_feedback_[slot] = false;
  }
}

void GpuCrowdAnimation::drain() {
  // Read the slots in submission order so that feedback() ends with the latest step.
  for (uint32_t k = 0; k < desc_.frames_in_flight; ++k) {
    const uint32_t slot = (next_own_slot_ + k) % desc_.frames_in_flight;
    if (!own_in_flight_[slot]) continue;
    own_slots_[slot].wait(ctx_);
    if (slot_has_feedback_[slot]) read_feedback(slot);
    slot_has_feedback_[slot] = false;
    own_in_flight_[slot] = false;
  }
}

GpuCrowdAnimation::Snapshot GpuCrowdAnimation::snapshot() const {
  VK_CHECK(vkDeviceWaitIdle(ctx_.device()));
  const size_t n = static_cast<size_t>(characters_);
  const VkDeviceSize state_bytes = state_.size(), dof_bytes = dofs_.size(), skin_bytes = skins_.size();
  vk::Buffer rb(ctx_, state_bytes + dof_bytes + skin_bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT, vk::MemoryUse::Readback,
                "animation snapshot");
  vk::submit_one_shot(ctx_, [&](VkCommandBuffer cmd) {
    const VkBufferCopy a{0, 0, state_bytes}, b{0, state_bytes, dof_bytes}, c{0, state_bytes + dof_bytes, skin_bytes};
    vkCmdCopyBuffer(cmd, state_.get(), rb.get(), 1, &a);
    vkCmdCopyBuffer(cmd, dofs_.get(), rb.get(), 1, &b);
    vkCmdCopyBuffer(cmd, skins_.get(), rb.get(), 1, &c);
    vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  });
  rb.invalidate(ctx_);
  const auto* bytes = rb.mapped_as<const uint8_t>();
  Snapshot s;
  const float* st = reinterpret_cast<const float*>(bytes);
  s.y.assign(st, st + n * sources_);
  s.ydot.assign(st + n * sources_, st + 2 * n * sources_);
  const float* d = reinterpret_cast<const float*>(bytes + state_bytes);
  s.dofs.resize(n * dof_count_);
  for (size_t c = 0; c < n; ++c) {
    for (uint32_t k = 0; k < dof_count_; ++k) {
      const DofChannel& ch = model_.dofs[k];
      s.dofs[c * dof_count_ + k] = ch.learned ? d[c * groups_ * 4 + gpu_slot_[k]] : ch.fill;
    }
  }
  const auto* k = reinterpret_cast<const gpu::SkinMatrix*>(bytes + state_bytes + dof_bytes);
  s.skins.assign(k, k + n * joints_);
  return s;
}

void GpuCrowdAnimation::set_oscillator_state(std::span<const float> y, std::span<const float> ydot) {
  const size_t n = size_t(characters_) * sources_;
  if (y.size() != n || ydot.size() != n) throw std::invalid_argument("oscillator state size mismatch");
  drain();
  VK_CHECK(vkDeviceWaitIdle(ctx_.device()));
  std::vector<float> packed(y.begin(), y.end());
  packed.insert(packed.end(), ydot.begin(), ydot.end());
  state_.upload(ctx_, packed.data(), packed.size() * sizeof(float));
}

}  // namespace crowdsynth
