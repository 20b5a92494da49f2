#pragma once
// Reading a device buffer back on the host (tests, benchmarks; waits for the device).
#include <cstdint>
#include <cstring>
#include <vector>

#include <vulkan/vulkan.h>

namespace crowdsynth::vk {

class Context;

// Copies `bytes` from offset `offset` of `buffer` (which needs TRANSFER_SRC usage; the range must
// lie within it, as for vkCmdCopyBuffer) after all work submitted earlier to the context's queue,
// through a temporary readback buffer and a one-shot submission; returns when the bytes are on the
// host. Throws VulkanError on failure.
std::vector<uint8_t> download(const Context& ctx, VkBuffer buffer, VkDeviceSize offset,
                              VkDeviceSize bytes);

// The same as `count` elements of T from element `first`.
template <typename T>
std::vector<T> download_as(const Context& ctx, VkBuffer buffer, size_t first, size_t count) {
  const std::vector<uint8_t> bytes = download(ctx, buffer, first * sizeof(T), count * sizeof(T));
  std::vector<T> out(count);
  if (count > 0) std::memcpy(out.data(), bytes.data(), bytes.size());
  return out;
}

}  // namespace crowdsynth::vk
