#include "app/ceiling_draws.h"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "render/crowd_renderer.h"
#include "shared/ceiling_layout.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/pipeline.h"

namespace crowdsynth {
namespace {

// The offscreen renderer's formats (src/vk/offscreen_target.h).
constexpr VkFormat kColorFormat = VK_FORMAT_R8G8B8A8_SRGB;
constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;

bool has_color(CeilingDrawKind k) {
  return k == CeilingDrawKind::ConstantPatches || k == CeilingDrawKind::FullScreen ||
         k == CeilingDrawKind::FrameTarget;
}
bool draws_nothing(CeilingDrawKind k) {
  return k == CeilingDrawKind::DepthClear || k == CeilingDrawKind::FrameTarget;
}
bool has_depth(CeilingDrawKind k) {
  return k != CeilingDrawKind::FullScreen;
}
bool draws_patches(CeilingDrawKind k) {
  return k == CeilingDrawKind::DepthOnlyPatches || k == CeilingDrawKind::ConstantPatches;
}

// The patch grid: (columns + 1) x (rows + 1) vertices in [0, 1]^2, two triangles per quad.
void patch_mesh(std::vector<glm::vec4>& vertices, std::vector<uint32_t>& indices) {
  const uint32_t C = gpu::kCeilingPatchColumns, R = gpu::kCeilingPatchRows;
  for (uint32_t y = 0; y <= R; ++y)
    for (uint32_t x = 0; x <= C; ++x) vertices.emplace_back(float(x) / C, float(y) / R, 0.0f, 1.0f);
  for (uint32_t y = 0; y < R; ++y)
    for (uint32_t x = 0; x < C; ++x) {
      const uint32_t a = y * (C + 1) + x, b = a + 1, c = a + C + 1, d = c + 1;
      indices.insert(indices.end(), {a, b, d, a, d, c});
    }
}

// The pipeline state of a kind's draw: its shaders and formats, and for the depth-only patches
// the sun's depth pass's bias.
vk::GraphicsPipelineDesc ceiling_pipeline_desc(CeilingDrawKind kind, VkSampleCountFlagBits samples,
                                               VkPipelineLayout layout) {
  vk::GraphicsPipelineDesc d;
  d.vertex_shader = draws_patches(kind) ? "ceiling_patches.vert" : "ceiling_fullscreen.vert";
  d.fragment_shader = has_color(kind) ? "ceiling_constant.frag" : "";
  d.layout = layout;
  d.color_format = has_color(kind) ? kColorFormat : VK_FORMAT_UNDEFINED;
  d.depth_format = has_depth(kind) ? kDepthFormat : VK_FORMAT_UNDEFINED;
  d.samples = samples;
  d.cull_mode = VK_CULL_MODE_NONE;  // every patch triangle faces the viewer: none is culled
  d.depth_test = d.depth_write = has_depth(kind);
  if (kind == CeilingDrawKind::DepthOnlyPatches) {  // the sun's depth pass's state
    d.depth_bias_constant = kShadowBiasConstant;
    d.depth_bias_slope = kShadowBiasSlope;
  }
  return d;
}

}  // namespace

uint32_t CeilingDraw::patch_triangles() {
  return 2 * gpu::kCeilingPatchColumns * gpu::kCeilingPatchRows;
}

CeilingDraw::CeilingDraw(const vk::Context& ctx, CeilingDrawKind kind, uint32_t width,
                         uint32_t height, VkSampleCountFlagBits samples, uint32_t instances)
    : kind_(kind), width_(width), height_(height), instances_(instances) {
  const VkSampleCountFlags supported = ctx.properties().limits.framebufferColorSampleCounts &
                                       ctx.properties().limits.framebufferDepthSampleCounts;
  if (!(supported & samples))
    throw std::invalid_argument("the device does not support " + std::to_string(samples) +
                                "x MSAA");
  if (width == 0 || height == 0) throw std::invalid_argument("ceiling target of no pixels");
  if (has_color(kind))
    color_ = vk::Image(ctx, {width, height, 1, kColorFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT,
                             samples, VK_IMAGE_ASPECT_COLOR_BIT, "ceiling colour"});
  if (has_depth(kind))
    depth_ =
        vk::Image(ctx, {width, height, 1, kDepthFormat, VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT,
                        samples, VK_IMAGE_ASPECT_DEPTH_BIT, "ceiling depth"});
  // The frame's resolve target, as OffscreenTarget's (src/vk/offscreen_target.cpp).
  if (kind == CeilingDrawKind::FrameTarget && samples != VK_SAMPLE_COUNT_1_BIT)
    resolve_ = vk::Image(ctx, {width, height, 1, kColorFormat, VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT,
                               VK_SAMPLE_COUNT_1_BIT, VK_IMAGE_ASPECT_COLOR_BIT, "ceiling resolve"});
  if (draws_nothing(kind)) return;

  std::vector<vk::DescriptorBinding> bindings;
  if (draws_patches(kind)) {
    std::vector<glm::vec4> vertices;
    std::vector<uint32_t> indices;
    patch_mesh(vertices, indices);
    index_count_ = static_cast<uint32_t>(indices.size());
    const VkDeviceSize vertex_bytes = vertices.size() * sizeof(glm::vec4),
                       index_bytes = indices.size() * sizeof(uint32_t);
    vertices_ = vk::Buffer(ctx, vertex_bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                           vk::MemoryUse::DeviceLocal, "ceiling patch vertices");
    vertices_.upload(ctx, vertices.data(), vertex_bytes);
    indices_ = vk::Buffer(ctx, index_bytes, VK_BUFFER_USAGE_INDEX_BUFFER_BIT,
                          vk::MemoryUse::DeviceLocal, "ceiling patch indices");
    indices_.upload(ctx, indices.data(), index_bytes);
    bindings.push_back({gpu::kCeilingBindingVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER,
                        VK_SHADER_STAGE_VERTEX_BIT});
  }
  set_layout_ = vk::create_descriptor_set_layout(ctx, bindings);
  std::vector<VkDescriptorSetLayout> sets{set_layout_.get()};
  if (!bindings.empty()) {
    pool_ = vk::create_descriptor_pool(ctx, bindings, 1);
    set_ = vk::allocate_descriptor_set(ctx, pool_, set_layout_);
    vk::write_descriptors(
        ctx, set_,
        {{gpu::kCeilingBindingVertices, VK_DESCRIPTOR_TYPE_STORAGE_BUFFER, vertices_.get()}});
  }
  layout_ = vk::create_pipeline_layout(ctx, sets, sizeof(gpu::CeilingDrawPush),
                                       VK_SHADER_STAGE_VERTEX_BIT);

  pipeline_ = vk::create_graphics_pipeline(ctx, ceiling_pipeline_desc(kind, samples, layout_));
}

double CeilingDraw::work_per_repetition() const {
  switch (kind_) {
    case CeilingDrawKind::DepthOnlyPatches:
    case CeilingDrawKind::ConstantPatches:
      return double(instances_) * patch_triangles();
    case CeilingDrawKind::FullScreen:
      return double(width_) * height_;
    case CeilingDrawKind::DepthClear:
    case CeilingDrawKind::FrameTarget:
      break;
  }
  return 1.0;
}

void CeilingDraw::begin(VkCommandBuffer cmd) const {
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {width_, height_}};
  ri.layerCount = 1;
  if (color_.get()) {
    // The previous repetition's or run's attachment writes before these (write after write).
    vk::image_barrier(
        cmd, color_.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
        VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
        VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
        VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT);
    color.imageView = color_.view();
    color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    // A multisampled frame keeps only its resolve (OffscreenTarget).
    color.storeOp = resolve_.get() ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
    if (resolve_.get()) {  // as the offscreen target resolves every frame (no draw: the clear colour)
      vk::image_barrier(
          cmd, resolve_.get(), VK_IMAGE_ASPECT_COLOR_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
          VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
          VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
          VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT | VK_ACCESS_2_COLOR_ATTACHMENT_READ_BIT);
      color.resolveMode = VK_RESOLVE_MODE_AVERAGE_BIT;
      color.resolveImageView = resolve_.view();
      color.resolveImageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
    }
    ri.colorAttachmentCount = 1;
    ri.pColorAttachments = &color;
  }
  if (depth_.get()) {
    constexpr VkPipelineStageFlags2 kTests =
        VK_PIPELINE_STAGE_2_EARLY_FRAGMENT_TESTS_BIT | VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT;
    vk::image_barrier(cmd, depth_.get(), VK_IMAGE_ASPECT_DEPTH_BIT, VK_IMAGE_LAYOUT_UNDEFINED,
                      VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL, kTests,
                      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT, kTests,
                      VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_WRITE_BIT |
                          VK_ACCESS_2_DEPTH_STENCIL_ATTACHMENT_READ_BIT);
    depth.imageView = depth_.view();
    depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    // Stored where the renderer stores it: the shadow map (depth only) is sampled later, the view's
    // is not.
    depth.storeOp = color_.get() ? VK_ATTACHMENT_STORE_OP_DONT_CARE : VK_ATTACHMENT_STORE_OP_STORE;
    depth.clearValue.depthStencil = {1.0f, 0};
    ri.pDepthAttachment = &depth;
  }
  vkCmdBeginRendering(cmd, &ri);
  vk::set_full_viewport(cmd, width_, height_);
}

void CeilingDraw::record(VkCommandBuffer cmd, uint32_t repetitions) const {
  if (draws_nothing(kind_)) {
    for (uint32_t r = 0; r < repetitions; ++r) {
      begin(cmd);
      vkCmdEndRendering(cmd);
    }
    return;
  }
  begin(cmd);
  vkCmdBindPipeline(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, pipeline_);
  if (draws_patches(kind_)) {
    gpu::CeilingDrawPush push{};
    push.patch_size = glm::vec2(2.0f * gpu::kCeilingPatchWidthPx / width_,
                                2.0f * gpu::kCeilingPatchHeightPx / height_);
    push.columns = std::max(1u, width_ / gpu::kCeilingPatchWidthPx);
    push.rows = std::max(1u, height_ / gpu::kCeilingPatchHeightPx);
    vkCmdPushConstants(cmd, layout_, VK_SHADER_STAGE_VERTEX_BIT, 0, sizeof(push), &push);
    vkCmdBindDescriptorSets(cmd, VK_PIPELINE_BIND_POINT_GRAPHICS, layout_, 0, 1, &set_, 0, nullptr);
    vkCmdBindIndexBuffer(cmd, indices_.get(), 0, VK_INDEX_TYPE_UINT32);
    for (uint32_t r = 0; r < repetitions; ++r)
      vkCmdDrawIndexed(cmd, index_count_, instances_, 0, 0, 0);
  } else {
    for (uint32_t r = 0; r < repetitions; ++r) vkCmdDraw(cmd, 3, 1, 0, 0);
  }
  vkCmdEndRendering(cmd);
}

}  // namespace crowdsynth
