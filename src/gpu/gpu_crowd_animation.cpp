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
static_assert(sizeof(gpu::FeedbackGpu) == 48);
static_assert(sizeof(gpu::CharacterBodyGpu) == 32);
static_assert(offsetof(gpu::CharacterBodyGpu, stance_height) == 24);

namespace {

constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
constexpr VkBufferUsageFlags kStorageCopy =
    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;

GpuAnimationLimits device_limits(const vk::Context& ctx) {
  return {ctx.info().max_storage_buffer_range, ctx.info().device_local_bytes,
          ctx.properties().limits.maxUniformBufferRange};
}

// The FK pass stores the skin matrices as 64-bit words in a scalar-layout block (anim_fk.comp);
// the mix pass samples the maps from an RGBA32F texture array with bilinear filtering.
void check_device_features(const vk::Context& ctx) {
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES};
  VkPhysicalDeviceFeatures2 features{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f12};
  vkGetPhysicalDeviceFeatures2(ctx.physical_device(), &features);
  if (!features.features.shaderInt64 || !f12.scalarBlockLayout)
    throw InputError("the Vulkan device lacks shaderInt64 or scalarBlockLayout (needed by the FK pass)");
  VkFormatProperties format;
  vkGetPhysicalDeviceFormatProperties(ctx.physical_device(), VK_FORMAT_R32G32B32A32_SFLOAT, &format);
  if (!(format.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT))
    throw InputError("the Vulkan device cannot filter RGBA32F textures linearly (needed for the source maps)");
}

// Specialization constants of anim_fk.comp: the skeleton, the DOF groups and, with one body
// type, its joint table.
std::vector<vk::SpecializationValue> fk_constants(const SynergyModel& model, const GpuAnimationLayout& layout,
                                                  size_t body_types) {
  const uint32_t joints = layout.joints;
  std::vector<vk::SpecializationValue> constants = {{1, joints}};
  for (uint32_t k = 0; k < joints; ++k) constants.push_back({2 + k, static_cast<uint32_t>(model.skeleton.parents[k])});
  constants.push_back({34, layout.groups});
  constants.push_back({35, layout.root_joint});
  constants.push_back({36, layout.left_foot});
  constants.push_back({37, layout.right_foot});
  constants.push_back({38, layout.root_height_dof});
  constants.push_back({39, static_cast<uint32_t>(layout.left_hip)});
  constants.push_back({40, static_cast<uint32_t>(layout.left_knee)});
  constants.push_back({41, static_cast<uint32_t>(layout.right_hip)});
  constants.push_back({42, static_cast<uint32_t>(layout.right_knee)});
  constants.push_back({43, static_cast<uint32_t>(layout.left_ball)});
  constants.push_back({44, static_cast<uint32_t>(layout.left_tip)});
  constants.push_back({45, static_cast<uint32_t>(layout.right_ball)});
  constants.push_back({46, static_cast<uint32_t>(layout.right_tip)});
  for (uint32_t k = 0; k < joints; ++k)
    constants.push_back({64 + k, static_cast<uint32_t>(layout.group_of_joint[k] + 1)});
  // One type: the joint table, heels and toes (JointInfo of the ankles and balls) as constants
  // (anim_fk.comp).
  if (body_types == 1) {
    constants.push_back({96, VK_TRUE});
    for (uint32_t f = 0; f < 2; ++f) {
      const gpu::JointInfo& ankle = layout.joint_info[size_t(f == 0 ? layout.left_foot : layout.right_foot)];
      constants.push_back({47 + 2 * f, std::bit_cast<uint32_t>(ankle.offset.w)});
      constants.push_back({48 + 2 * f, static_cast<uint32_t>(ankle.rotation.y)});
      const int ball = f == 0 ? layout.left_ball : layout.right_ball;
      if (ball < 0) continue;
      constants.push_back({51 + 2 * f, std::bit_cast<uint32_t>(layout.joint_info[size_t(ball)].offset.w)});
      constants.push_back({52 + 2 * f, static_cast<uint32_t>(layout.joint_info[size_t(ball)].rotation.y)});
    }
    for (uint32_t k = 0; k < joints; ++k) {
      const gpu::JointInfo& info = layout.joint_info[k];
      const float table[15] = {info.offset.x,           info.offset.y,           info.offset.z,
                               info.inverse_bind[0][0], info.inverse_bind[0][1], info.inverse_bind[0][2],
                               info.inverse_bind[0][3], info.inverse_bind[1][0], info.inverse_bind[1][1],
                               info.inverse_bind[1][2], info.inverse_bind[1][3], info.inverse_bind[2][0],
                               info.inverse_bind[2][1], info.inverse_bind[2][2], info.inverse_bind[2][3]};
      for (uint32_t i = 0; i < 15; ++i) constants.push_back({128 + 16 * k + i, std::bit_cast<uint32_t>(table[i])});
    }
  }
  return constants;
}

}  // namespace

uint64_t GpuCrowdAnimation::max_characters(const vk::Context& ctx, const SynergyModel& model,
                                           uint32_t frames_in_flight) {
  return gpu_animation_max_characters(model, frames_in_flight, device_limits(ctx));
}

size_t GpuCrowdAnimation::gpu_state_bytes_per_character(const SynergyModel& model, uint32_t frames_in_flight) {
  return static_cast<size_t>(gpu_animation_bytes_per_character(model, frames_in_flight));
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
      controls_(controls.begin(), controls.end()),
      blends_(blends.begin(), blends.end()) {
  // Every check before any Vulkan object is created.
  const GpuAnimationLayout layout = build_gpu_animation_layout(model, bodies, controls, blends, phase,
                                                               desc.frames_in_flight, device_limits(ctx));
  check_device_features(ctx);
  sources_ = layout.sources;
  groups_ = layout.groups;
  dof_count_ = layout.dof_count;
  joints_ = layout.joints;
  rule_ = layout.rule;
  dof_slot_ = layout.dof_slot;
  for (const CharacterBody& b : bodies.characters)
    largest_scale_ = std::max(largest_scale_, b.height_scale * std::max(1.0f, b.width_scale));

  upload_layout(layout);
  create_state_buffers();
  state_.upload(ctx, layout.initial_state.data(), layout.initial_state.size() * sizeof(float));
  create_pipelines(layout, bodies.types.size());

  // Pose at t = 0 so that feedback and skins are valid before the first step.
  feedback_.resize(controls_.size());
  vk::submit_one_shot(ctx, [&](VkCommandBuffer cmd) { record_step(cmd, 0, 0.0); });
  read_feedback(slots_[0]);
  slots_[0].has_feedback = false;
}

GpuCrowdAnimation::~GpuCrowdAnimation() {
  if (ctx_.device() != VK_NULL_HANDLE) vkDeviceWaitIdle(ctx_.device());
}

// The model data (the maps, style data, joint tables) and the per-character bodies.
void GpuCrowdAnimation::upload_layout(const GpuAnimationLayout& layout) {
  vk::ImageDesc image;
  image.width = layout.lut_resolution;
  image.height = layout.lut_resolution;
  image.layers = layout.sources * layout.groups;
  image.array_view = true;
  image.format = VK_FORMAT_R32G32B32A32_SFLOAT;
  image.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  image.debug_name = "source lookup table";
  lut_image_ = vk::Image(ctx_, image);
  vk::upload_image(ctx_, lut_image_, layout.lut.data(), layout.lut.size() * sizeof(glm::vec4));
  lut_sampler_ = vk::create_sampler(ctx_, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
  shared_bytes_ += layout.lut.size() * sizeof(glm::vec4);

  auto device_buffer = [&](const void* data, VkDeviceSize bytes, const char* name,
                           VkBufferUsageFlags usage = kStorageCopy) {
    vk::Buffer buffer(ctx_, std::max<VkDeviceSize>(bytes, 16), usage, vk::MemoryUse::DeviceLocal, name);
    if (data) buffer.upload(ctx_, data, bytes);
    shared_bytes_ += bytes;
    return buffer;
  };
  constexpr VkBufferUsageFlags kUniform = VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT;
  style_data_ = device_buffer(layout.style_data.data(), layout.style_data.size() * sizeof(glm::vec4),
                              "style weights and means", kUniform);
  joint_info_ = device_buffer(layout.joint_info.data(), layout.joint_info.size() * sizeof(gpu::JointInfo),
                              "joint info", kUniform);
  const VkDeviceSize body_bytes = layout.bodies.size() * sizeof(gpu::CharacterBodyGpu);
  bodies_ = device_buffer(layout.bodies.data(), body_bytes, "character bodies");
  shared_bytes_ -= body_bytes;  // per character, not shared
  params_ = layout.params;
  // No coupling yet: an empty graph (one row offset of 0 per end) the first step copies.
  graph_words_ = {0, 0};
  graph_version_ = 1;
}

// The per-character state and, per frame slot, the host-written and read-back buffers.
void GpuCrowdAnimation::create_state_buffers() {
  const GpuAnimationSizes sz = gpu_animation_sizes(model_);
  const VkDeviceSize n = static_cast<VkDeviceSize>(characters_);
  state_ = vk::Buffer(ctx_, n * sz.state, kStorageCopy, vk::MemoryUse::DeviceLocal, "oscillator state");
  stage_a_ = vk::Buffer(ctx_, n * sz.state, kStorage, vk::MemoryUse::DeviceLocal, "oscillator stage A");
  stage_b_ = vk::Buffer(ctx_, n * sz.state, kStorage, vk::MemoryUse::DeviceLocal, "oscillator stage B");
  sums_ = vk::Buffer(ctx_, n * sz.state, kStorage, vk::MemoryUse::DeviceLocal, "oscillator RK4 sums");
  dofs_ = vk::Buffer(ctx_, n * sz.dofs, kStorageCopy, vk::MemoryUse::DeviceLocal, "dofs");
  skins_ = vk::Buffer(ctx_, n * sz.skins, kStorageCopy, vk::MemoryUse::DeviceLocal, "animated skin matrices");
  feedback_gpu_ = vk::Buffer(ctx_, n * sz.feedback, kStorageCopy, vk::MemoryUse::DeviceLocal, "foot feedback");
  bounds_ = vk::Buffer(ctx_, n * sz.bounds, kStorageCopy, vk::MemoryUse::DeviceLocal, "character bounds");
  slots_.resize(desc_.frames_in_flight);
  for (FrameSlotResources& slot : slots_) {
    slot.controls = vk::Buffer(ctx_, n * sz.controls, kStorage, vk::MemoryUse::Upload, "controls");
    slot.blends = vk::Buffer(ctx_, n * sz.blends, kStorage, vk::MemoryUse::Upload, "blends");
    slot.gaits = vk::Buffer(ctx_, n * sz.gaits, kStorage, vk::MemoryUse::Upload, "stride amplitudes");
    slot.plants = vk::Buffer(ctx_, n * sz.plants, kStorage, vk::MemoryUse::Upload, "foot plants");
    slot.feedback_readback = vk::Buffer(ctx_, n * sz.feedback, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                                        vk::MemoryUse::Readback, "feedback readback");
    slot.params = vk::Buffer(ctx_, sizeof(gpu::AnimParams), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                             vk::MemoryUse::Upload, "animation parameters");
    slot.graph_upload = vk::Buffer(ctx_, 16, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUse::Upload,
                                   "coupling graph upload");
    slot.weights_upload = vk::Buffer(ctx_, 16, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUse::Upload,
                                     "coupling edge weights upload");
    slot.graph = vk::Buffer(ctx_, 16, kStorageCopy, vk::MemoryUse::DeviceLocal, "coupling graph");
    slot.edge_weights = vk::Buffer(ctx_, 16, kStorageCopy, vk::MemoryUse::DeviceLocal, "coupling edge weights");
  }
}

void GpuCrowdAnimation::create_pipelines(const GpuAnimationLayout& layout, size_t body_types) {
  const VkShaderStageFlags cs = VK_SHADER_STAGE_COMPUTE_BIT;
  std::vector<vk::DescriptorBinding> bindings = {{gpu::kAnimBindingParams, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, cs}};
  for (uint32_t b = gpu::kAnimBindingControls; b <= gpu::kAnimBindingPlants; ++b) {
    const bool uniform = b == gpu::kAnimBindingStyleData || b == gpu::kAnimBindingJoints;
    bindings.push_back({b,
                        b == gpu::kAnimBindingLut ? VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER
                        : uniform                 ? VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER
                                                  : VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                        cs});
  }
  set_layout_ = vk::create_descriptor_set_layout(ctx_, bindings);
  pool_ = vk::create_descriptor_pool(ctx_, bindings, desc_.frames_in_flight);
  for (FrameSlotResources& slot : slots_) {
    slot.set = vk::allocate_descriptor_set(ctx_, pool_, set_layout_);
    write_descriptors(slot);
  }
  layout_ = vk::create_pipeline_layout(ctx_, {set_layout_.get()}, sizeof(gpu::OscillatorPush), cs);
  oscillators_ = vk::create_compute_pipeline(ctx_, "anim_oscillators.comp", layout_, {{0, sources_}});
  mix_ = vk::create_compute_pipeline(ctx_, "anim_mix.comp", layout_, {{0, sources_}, {1, layout.styles}, {2, groups_}});
  fk_ = vk::create_compute_pipeline(ctx_, "anim_fk.comp", layout_, fk_constants(model_, layout, body_types));
  for (FrameSlotResources& slot : slots_) slot.own = vk::FrameSlot(ctx_);
}

void GpuCrowdAnimation::write_descriptors(FrameSlotResources& slot) const {
  const VkDescriptorType sb = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
  vk::write_descriptors(ctx_, slot.set,
                        {{gpu::kAnimBindingParams, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, slot.params.get()},
                         {gpu::kAnimBindingControls, sb, slot.controls.get()},
                         {gpu::kAnimBindingBlends, sb, slot.blends.get()},
                         {gpu::kAnimBindingState, sb, state_.get()},
                         {gpu::kAnimBindingStageA, sb, stage_a_.get()},
                         {gpu::kAnimBindingStageB, sb, stage_b_.get()},
                         {gpu::kAnimBindingSums, sb, sums_.get()},
                         {gpu::kAnimBindingGraph, sb, slot.graph.get()},
                         {gpu::kAnimBindingEdgeWeights, sb, slot.edge_weights.get()},
                         {gpu::kAnimBindingStyleData, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, style_data_.get()},
                         {gpu::kAnimBindingBodies, sb, bodies_.get()},
                         {gpu::kAnimBindingDofs, sb, dofs_.get()},
                         {gpu::kAnimBindingJoints, VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER, joint_info_.get()},
                         {gpu::kAnimBindingSkins, sb, skins_.get()},
                         {gpu::kAnimBindingFeedback, sb, feedback_gpu_.get()},
                         {gpu::kAnimBindingBounds, sb, bounds_.get()},
                         {gpu::kAnimBindingGaits, sb, slot.gaits.get()},
                         {gpu::kAnimBindingPlants, sb, slot.plants.get()}});
  vk::write_image_descriptor(ctx_, slot.set, gpu::kAnimBindingLut, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER,
                             lut_image_.view(), lut_sampler_.get(), VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

namespace {

// Copies `source` into `target`, growing its capacity by half again past the size it needs, so
// that graphs of similar sizes (rebuilds as characters move) reuse it.
template <typename T, typename Range>
void assign_amortised(std::vector<T>& target, const Range& source) {
  if (source.size() > target.capacity()) target.reserve(source.size() + source.size() / 2);
  target.assign(source.begin(), source.end());
}

}  // namespace

void GpuCrowdAnimation::set_coupling(const CouplingGraph* graph) {
  if (graph && graph->nodes() != characters_)
    throw std::invalid_argument("coupling graph has " + std::to_string(graph->nodes()) + " nodes for " +
                                std::to_string(characters_) + " characters");
  if (graph) validate_coupling_graph(*graph);
  const bool coupled = graph != nullptr && model_.oscillator.beta != 0.0 && !graph->neighbours.empty();
  if (coupled) {
    const size_t words = graph->offsets.size() + graph->neighbours.size();
    if (words > graph_words_.capacity()) graph_words_.reserve(words + words / 2);
    graph_words_.assign(graph->offsets.begin(), graph->offsets.end());
    graph_words_.insert(graph_words_.end(), graph->neighbours.begin(), graph->neighbours.end());
    assign_amortised(graph_weights_, graph->weights);
    ++graph_version_;
  }
  params_.coupled = coupled ? 1u : 0u;
  params_.weighted = coupled && !graph->weights.empty() ? 1u : 0u;
  coupled_ = coupled;
}

// Brings the slot's device copies of the graph to graph_version_: the host copy through the
// slot's staging buffers, both grown (and the slot's descriptors rewritten) when the graph
// outgrows them. The slot's previous step has completed, so its buffers are free.
void GpuCrowdAnimation::upload_graph(VkCommandBuffer cmd, FrameSlotResources& slot) {
  const VkDeviceSize graph_bytes = graph_words_.size() * sizeof(int32_t);
  const VkDeviceSize weight_bytes = graph_weights_.size() * sizeof(float);
  bool grown = false;
  if (graph_bytes > slot.graph.size()) {
    const VkDeviceSize size = graph_bytes + graph_bytes / 2;
    slot.graph_upload = vk::Buffer(ctx_, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUse::Upload,
                                   "coupling graph upload");
    slot.graph = vk::Buffer(ctx_, size, kStorageCopy, vk::MemoryUse::DeviceLocal, "coupling graph");
    grown = true;
  }
  if (weight_bytes > slot.edge_weights.size()) {
    const VkDeviceSize size = weight_bytes + weight_bytes / 2;
    slot.weights_upload = vk::Buffer(ctx_, size, VK_BUFFER_USAGE_TRANSFER_SRC_BIT, vk::MemoryUse::Upload,
                                     "coupling edge weights upload");
    slot.edge_weights = vk::Buffer(ctx_, size, kStorageCopy, vk::MemoryUse::DeviceLocal, "coupling edge weights");
    grown = true;
  }
  if (grown) write_descriptors(slot);
  // The slot's last step read the device copies; the copies below write them.
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_READ_BIT,
                     VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT);
  std::memcpy(slot.graph_upload.mapped(), graph_words_.data(), graph_bytes);
  const VkBufferCopy graph_copy{0, 0, graph_bytes};
  vkCmdCopyBuffer(cmd, slot.graph_upload.get(), slot.graph.get(), 1, &graph_copy);
  if (weight_bytes > 0) {
    std::memcpy(slot.weights_upload.mapped(), graph_weights_.data(), weight_bytes);
    const VkBufferCopy weight_copy{0, 0, weight_bytes};
    vkCmdCopyBuffer(cmd, slot.weights_upload.get(), slot.edge_weights.get(), 1, &weight_copy);
  }
  slot.graph_version = graph_version_;
}

void GpuCrowdAnimation::set_coupling_strength(float strength) {
  coupling_strength_ = checked_coupling_strength(strength);
}

void GpuCrowdAnimation::barrier(VkCommandBuffer cmd) const {
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_WRITE_BIT | VK_ACCESS_2_SHADER_READ_BIT,
                     VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT);
}

void GpuCrowdAnimation::read_feedback(FrameSlotResources& slot) {
  slot.feedback_readback.invalidate(ctx_);
  const gpu::FeedbackGpu* src = slot.feedback_readback.mapped_as<const gpu::FeedbackGpu>();
  for (int c = 0; c < characters_; ++c) {
    CharacterFeedback& f = feedback_[c];
    f.left_foot = glm::vec3(src[c].left_foot);
    f.right_foot = glm::vec3(src[c].right_foot);
    f.phase = src[c].left_foot.w;
    f.contacts = static_cast<uint32_t>(src[c].right_foot.w);
    f.left_drawn = glm::vec2(src[c].drawn.x, src[c].drawn.y);
    f.right_drawn = glm::vec2(src[c].drawn.z, src[c].drawn.w);
  }
}

// The oscillator pass: fused substeps without coupling, one dispatch per RK4 stage with it.
void GpuCrowdAnimation::record_oscillators(VkCommandBuffer cmd, uint32_t groups, int substeps) const {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, oscillators_);
  if (!coupled_) {
    if (substeps > 0) {
      gpu::OscillatorPush push{static_cast<uint32_t>(substeps), 0, 1.0f, 0};
      vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
      vkCmdDispatch(cmd, groups, 1, 1);
      barrier(cmd);
    }
    return;
  }
  for (int substep = 0; substep < substeps; ++substep) {
    for (uint32_t stage = 0; stage < 4; ++stage) {
      gpu::OscillatorPush push{1, stage, coupling_strength_, 0};
      vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_COMPUTE_BIT, 0, sizeof(push), &push);
      vkCmdDispatch(cmd, groups, 1, 1);
      barrier(cmd);
    }
  }
}

int GpuCrowdAnimation::record_step(VkCommandBuffer cmd, uint32_t slot_index, double dt, vk::TimestampPool* timestamps,
                                   uint32_t first_stamp) {
  assert(slot_index < desc_.frames_in_flight);
  FrameSlotResources& slot = slots_[slot_index];
  if (slot.has_feedback) read_feedback(slot);
  // Controls and blends of this step.
  glm::vec4* controls = slot.controls.mapped_as<glm::vec4>();
  float* gaits = slot.gaits.mapped_as<float>();
  glm::vec4* plants = slot.plants.mapped_as<glm::vec4>();
  for (int c = 0; c < characters_; ++c) {
    const CharacterControl& control = controls_[c];
    assert(valid_control(control));
    controls[c] = glm::vec4(control.position, control.heading, control.cadence_hz);
    gaits[c] = control.gait;
    for (int f = 0; f < 2; ++f)
      plants[2 * c + f] = glm::vec4(control.plant[f].target, control.plant[f].weight, control.plant[f].clear);
  }
  std::memcpy(slot.blends.mapped(), blends_.data(), blends_.size() * sizeof(float));
  *slot.params.mapped_as<gpu::AnimParams>() = params_;
  if (slot.graph_version != graph_version_) upload_graph(cmd, slot);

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
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout_, 0, 1, &slot.set, 0, nullptr);
  const uint32_t groups = (static_cast<uint32_t>(characters_) + gpu::kAnimWorkgroup - 1) / gpu::kAnimWorkgroup;
  record_oscillators(cmd, groups, substeps);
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
  vkCmdCopyBuffer(cmd, feedback_gpu_.get(), slot.feedback_readback.get(), 1, &copy);
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                     VK_ACCESS_2_HOST_READ_BIT);
  slot.has_feedback = true;
  return substeps;
}

void GpuCrowdAnimation::step(double dt) {
  const uint32_t slot = next_own_slot_;
  next_own_slot_ = (next_own_slot_ + 1) % desc_.frames_in_flight;
  VkCommandBuffer cmd = slots_[slot].own.begin(ctx_);  // waits for this slot's previous step
  record_step(cmd, slot, dt);
  submit_own_step(slot);
}

void GpuCrowdAnimation::replay_step(std::span<const float> y, std::span<const float> ydot) {
  const size_t n = size_t(characters_) * sources_;
  if (y.size() != n || ydot.size() != n) throw std::invalid_argument("oscillator state size mismatch");
  if (!slots_[0].state_upload.get())
    for (FrameSlotResources& resources : slots_)
      resources.state_upload = vk::Buffer(ctx_, state_.size(), VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                                          vk::MemoryUse::Upload, "replayed oscillator state");
  const uint32_t slot_index = next_own_slot_;
  next_own_slot_ = (next_own_slot_ + 1) % desc_.frames_in_flight;
  FrameSlotResources& slot = slots_[slot_index];
  // Waits for this slot's previous step, so its upload buffer is free.
  VkCommandBuffer cmd = slot.own.begin(ctx_);
  float* upload = slot.state_upload.mapped_as<float>();
  std::memcpy(upload, y.data(), n * sizeof(float));
  std::memcpy(upload + n, ydot.data(), n * sizeof(float));
  // Earlier passes that read or wrote the state finish before the copy overwrites it; record_step's
  // first barrier then makes the copy visible to the passes.
  vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                     VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT, VK_PIPELINE_STAGE_2_TRANSFER_BIT,
                     VK_ACCESS_2_TRANSFER_WRITE_BIT);
  const VkBufferCopy copy{0, 0, static_cast<VkDeviceSize>(2 * n * sizeof(float))};
  vkCmdCopyBuffer(cmd, slot.state_upload.get(), state_.get(), 1, &copy);
  pending_s_ = 0.0;  // the replayed state is that of whole substeps: none is pending
  record_step(cmd, slot_index, 0.0);
  submit_own_step(slot_index);
}

void GpuCrowdAnimation::submit_own_step(uint32_t slot_index) {
  FrameSlotResources& slot = slots_[slot_index];
  slot.own.submit(ctx_);
  slot.own_in_flight = true;
  // Feedback of the previous step: wait for it (it was submitted before this one).
  const uint32_t previous_index = (slot_index + desc_.frames_in_flight - 1) % desc_.frames_in_flight;
  FrameSlotResources& previous = slots_[previous_index];
  if (previous_index != slot_index && previous.own_in_flight) {
    previous.own.wait(ctx_);
    read_feedback(previous);
    previous.has_feedback = false;
  } else if (previous_index == slot_index) {
    slot.own.wait(ctx_);
    read_feedback(slot);
    slot.has_feedback = false;
  }
}

void GpuCrowdAnimation::drain() {
  // Read the slots in submission order so that feedback() ends with the latest step.
  for (uint32_t k = 0; k < desc_.frames_in_flight; ++k) {
    FrameSlotResources& slot = slots_[(next_own_slot_ + k) % desc_.frames_in_flight];
    if (!slot.own_in_flight) continue;
    slot.own.wait(ctx_);
    if (slot.has_feedback) read_feedback(slot);
    slot.has_feedback = false;
    slot.own_in_flight = false;
  }
}

GpuCrowdAnimation::Snapshot GpuCrowdAnimation::snapshot() const {
  VK_CHECK(vkDeviceWaitIdle(ctx_.device()));
  const size_t n = static_cast<size_t>(characters_);
  const VkDeviceSize state_bytes = state_.size(), dof_bytes = dofs_.size(), skin_bytes = skins_.size();
  vk::Buffer readback(ctx_, state_bytes + dof_bytes + skin_bytes, VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                      vk::MemoryUse::Readback, "animation snapshot");
  vk::submit_one_shot(ctx_, [&](VkCommandBuffer cmd) {
    const VkBufferCopy state_copy{0, 0, state_bytes}, dof_copy{0, state_bytes, dof_bytes},
        skin_copy{0, state_bytes + dof_bytes, skin_bytes};
    vkCmdCopyBuffer(cmd, state_.get(), readback.get(), 1, &state_copy);
    vkCmdCopyBuffer(cmd, dofs_.get(), readback.get(), 1, &dof_copy);
    vkCmdCopyBuffer(cmd, skins_.get(), readback.get(), 1, &skin_copy);
    vk::memory_barrier(cmd, VK_PIPELINE_STAGE_2_TRANSFER_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                       VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT);
  });
  readback.invalidate(ctx_);
  const auto* bytes = readback.mapped_as<const uint8_t>();
  Snapshot out;
  const float* state = reinterpret_cast<const float*>(bytes);
  out.y.assign(state, state + n * sources_);
  out.ydot.assign(state + n * sources_, state + 2 * n * sources_);
  const float* groups = reinterpret_cast<const float*>(bytes + state_bytes);
  out.dofs.resize(n * dof_count_);
  for (size_t c = 0; c < n; ++c) {
    for (uint32_t d = 0; d < dof_count_; ++d) {
      const DofChannel& ch = model_.dofs[d];
      out.dofs[c * dof_count_ + d] = ch.learned ? groups[c * groups_ * 4 + dof_slot_[d]] : ch.fill;
    }
  }
  const auto* skins = reinterpret_cast<const gpu::SkinMatrix*>(bytes + state_bytes + dof_bytes);
  out.skins.assign(skins, skins + n * joints_);
  return out;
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
