#pragma once
// What the viewer records into each swapchain frame: the offscreen frame blitted onto the
// swapchain image, the text band (two lines, app/view_status.h) copied over its top rows, and,
// when asked, a copy of the finished image into a host buffer (the screenshot), then the
// transition for presenting.
// Staging memory is allocated when the swapchain's size changes, never per frame.
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include <vulkan/vulkan.h>

#include "render/overlay_text.h"
#include "vk/buffer.h"
#include "vk/swapchain.h"

namespace crowdsynth {

class ViewPresenter {
 public:
  // Text scale 2: stb_easy_font's 12-pixel line becomes 24 pixels, readable at 1280 x 720.
  static constexpr uint32_t kTextScale = 2;
  // Text lines, stacked: the band is kTextLines x TextBand::height() rows (56 at scale 2).
  static constexpr uint32_t kTextLines = 2;

  explicit ViewPresenter(const vk::Context& ctx);

  // Records into frame.cmd: `source` (width x height, TRANSFER_SRC_OPTIMAL, e.g.
  // ViewScene::image()) blitted to the whole swapchain image, the lines `top` and `bottom` over its
  // top rows and, with
  // `screenshot`, the copy the next read_screenshot() returns. Leaves the image in PRESENT_SRC_KHR.
  void record(const vk::SwapchainFrame& frame, bool bgra, VkImage source, uint32_t width, uint32_t height,
              std::string_view top, std::string_view bottom, bool screenshot);
  // The screenshot recorded last, as tight RGBA8 rows; call after that frame's submission
  // completed (vk::Swapchain::wait). `width`/`height` receive its size.
  std::vector<uint8_t> read_screenshot(uint32_t& width, uint32_t& height) const;

 private:
  void resize(VkExtent2D extent);

  const vk::Context& ctx_;
  VkExtent2D extent_{};
  TextBand band_{1, kTextScale};
  std::vector<vk::Buffer> band_staging_;  // one per frame in flight, kTextLines bands each
  vk::Buffer shot_;
  uint32_t shot_pitch_ = 0;
  VkExtent2D shot_extent_{};
  bool shot_bgra_ = false;
};

}  // namespace crowdsynth
