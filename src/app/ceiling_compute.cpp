#include "app/ceiling_compute.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "anim/oscillator_network.h"
#include "anim/synergy_model.h"
#include "vk/buffer_download.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace crowdsynth {
namespace {

constexpr VkBufferUsageFlags kStorageCopy =
    VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT;

CeilingKernel make_kernel(const vk::Context& ctx, const char* shader,
                          const std::vector<vk::DescriptorBinding>& bindings, uint32_t push_bytes,
                          const std::vector<vk::SpecializationValue>& specialization = {}) {
  CeilingKernel k;
  k.set_layout = vk::create_descriptor_set_layout(ctx, bindings);
  k.pool = vk::create_descriptor_pool(ctx, bindings, 1);
  k.set = vk::allocate_descriptor_set(ctx, k.pool, k.set_layout);
  k.layout = vk::create_pipeline_layout(ctx, {k.set_layout.get()}, push_bytes,
                                        VK_SHADER_STAGE_COMPUTE_BIT);
  k.pipeline = vk::create_compute_pipeline(ctx, shader, k.layout, specialization);
  return k;
}

uint32_t workgroups(uint32_t characters) {
  return (characters + gpu::kCeilingWorkgroup - 1) / gpu::kCeilingWorkgroup;
}

}  // namespace

void CeilingKernel::record(VkCommandBuffer cmd, uint32_t repetitions, uint32_t groups,
                           const void* push, uint32_t push_bytes) const {
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, pipeline);
  vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_COMPUTE, layout, 0, 1, &set, 0, nullptr);
  vkCmdPushConstants(cmd, layout, VK_SHADER_STAGE_COMPUTE_BIT, 0, push_bytes, push);
  for (uint32_t r = 0; r < repetitions; ++r) {
    // The previous dispatch's (or upload's) writes before this one reads and rewrites them.
    vk::memory_barrier(
        cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_TRANSFER_BIT,
        VK_ACCESS_2_SHADER_WRITE_BIT | VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_TRANSFER_WRITE_BIT,
        VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
        VK_ACCESS_2_SHADER_READ_BIT | VK_ACCESS_2_SHADER_WRITE_BIT);
    vkCmdDispatch(cmd, groups, 1, 1);
  }
}

StoreCeiling::StoreCeiling(const vk::Context& ctx, uint32_t characters, uint32_t joints)
    : ctx_(ctx) {
  if (characters == 0 || joints == 0)
    throw std::invalid_argument("store ceiling: no characters or joints");
  push_.characters = characters;
  push_.joints = joints;
  out_ = vk::Buffer(ctx, VkDeviceSize(characters) * joints * sizeof(gpu::SkinMatrix), kStorageCopy,
                    vk::MemoryUse::DeviceLocal, "store ceiling output");
  kernel_ = make_kernel(ctx, "ceiling_store.comp",
                        {{gpu::kCeilingBindingOutput, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                          VK_SHADER_STAGE_COMPUTE_BIT}},
                        sizeof(push_));
  vk::write_descriptors(
      ctx, kernel_.set,
      {{gpu::kCeilingBindingOutput, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, out_.get()}});
}

void StoreCeiling::record(VkCommandBuffer cmd, uint32_t repetitions) const {
  kernel_.record(cmd, repetitions, workgroups(push_.characters), &push_, sizeof(push_));
}

std::vector<gpu::SkinMatrix> StoreCeiling::read_back() const {
  return vk::download_as<gpu::SkinMatrix>(ctx_, out_.get(), 0,
                                          size_t(push_.characters) * push_.joints);
}

Rk4LutCeiling::Rk4LutCeiling(const vk::Context& ctx, const gpu::CeilingRk4Push& params,
                             uint32_t sources, uint32_t resolution, std::span<const float> state,
                             std::span<const glm::vec4> lut)
    : ctx_(ctx), push_(params) {
  const size_t layers = size_t(sources) * params.groups;
  if (params.characters == 0 || sources == 0 || params.groups == 0 || resolution == 0)
    throw std::invalid_argument("RK4 + LUT ceiling: no characters, sources, groups or texels");
  if (state.size() != 2 * size_t(params.characters) * sources)
    throw std::invalid_argument(
        "RK4 + LUT ceiling: the state needs 2 x characters x sources floats");
  if (lut.size() != layers * resolution * resolution)
    throw std::invalid_argument(
        "RK4 + LUT ceiling: the maps need sources x groups x resolution^2 texels");
  state_ = vk::Buffer(ctx, state.size_bytes(), kStorageCopy, vk::MemoryUse::DeviceLocal,
                      "RK4 ceiling state");
  state_.upload(ctx, state.data(), state.size_bytes());
  dofs_ = vk::Buffer(ctx, VkDeviceSize(params.characters) * params.groups * sizeof(glm::vec4),
                     kStorageCopy, vk::MemoryUse::DeviceLocal, "RK4 ceiling sums");
  lut_ =
      vk::Image(ctx, {resolution, resolution, uint32_t(layers), VK_FORMAT_R32G32B32A32_SFLOAT,
                      VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT,
                      VK_SAMPLE_COUNT_1_BIT, VK_IMAGE_ASPECT_COLOR_BIT, "RK4 ceiling maps", true});
  vk::upload_image(ctx, lut_, lut.data(), lut.size_bytes());
  // As the mix pass's sampler: bilinear, clamp to edge (src/anim/lut_sampling.h).
  sampler_ = vk::create_sampler(ctx, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE);
  constexpr VkShaderStageFlags kCompute = VK_SHADER_STAGE_COMPUTE_BIT;
  kernel_ =
      make_kernel(ctx, "ceiling_rk4_lut.comp",
                  {{gpu::kCeilingBindingOutput, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kCompute},
                   {gpu::kCeilingBindingState, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, kCompute},
                   {gpu::kCeilingBindingLut, VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, kCompute}},
                  sizeof(push_), {{0, sources}});
  vk::write_descriptors(
      ctx, kernel_.set,
      {{gpu::kCeilingBindingOutput, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, dofs_.get()},
       {gpu::kCeilingBindingState, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, state_.get()}});
  vk::write_image_descriptor(ctx, kernel_.set, gpu::kCeilingBindingLut,
                             VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER, lut_.view(), sampler_,
                             VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL);
}

void Rk4LutCeiling::record(VkCommandBuffer cmd, uint32_t repetitions) const {
  kernel_.record(cmd, repetitions, workgroups(push_.characters), &push_, sizeof(push_));
}

std::vector<float> Rk4LutCeiling::state() const {
  return vk::download_as<float>(ctx_, state_.get(), 0, state_.size() / sizeof(float));
}

std::vector<glm::vec4> Rk4LutCeiling::dofs() const {
  return vk::download_as<glm::vec4>(ctx_, dofs_.get(), 0, dofs_.size() / sizeof(glm::vec4));
}

gpu::CeilingRk4Push ceiling_rk4_params(uint32_t characters, uint32_t substeps, uint32_t groups) {
  const OscillatorParams osc;
  const SynergyLut lut;
  gpu::CeilingRk4Push p{};
  p.characters = characters;
  p.substeps = substeps;
  p.groups = groups;
  p.dt = float(osc.dt);
  p.lambda = float(osc.lambda);
  p.k = float(osc.k);
  p.alpha = float(osc.alpha);
  p.w0 = float(osc.w0);
  p.lut_extent = lut.extent;
  p.lut_amplitude = lut.amplitude;
  return p;
}

std::vector<float> ceiling_oscillator_state(uint32_t characters, uint32_t sources, float w0) {
  const size_t n = size_t(characters) * sources;
  std::vector<float> state(2 * n);
  for (uint32_t c = 0; c < characters; ++c) {
    const double phase = 2.0 * std::numbers::pi * std::fmod(c * 0.6180339887498949, 1.0);
    for (uint32_t j = 0; j < sources; ++j) {
      const double p =
          phase + 0.5 * j;  // the sources of a character a little apart, as before they lock
      state[c * sources + j] = float(2.0 * std::cos(p));
      state[n + c * sources + j] = float(-2.0 * w0 * std::sin(p));
    }
  }
  return state;
}

std::vector<glm::vec4> ceiling_lut(uint32_t layers, uint32_t resolution) {
  std::vector<glm::vec4> texels(size_t(layers) * resolution * resolution);
  for (uint32_t l = 0; l < layers; ++l)
    for (uint32_t row = 0; row < resolution; ++row)
      for (uint32_t col = 0; col < resolution; ++col) {
        // 0.1 sin(0.2 col + 0.3 row + ...): neighbours differ by at most 0.1 x 0.3 in rows, 0.02 in
        // columns.
        const float a = 0.2f * col + 0.3f * row + float(l);
        texels[(size_t(l) * resolution + row) * resolution + col] =
            0.1f *
            glm::vec4(std::sin(a), std::sin(a + 1.0f), std::sin(a + 2.0f), std::sin(a + 3.0f));
      }
  return texels;
}

}  // namespace crowdsynth
