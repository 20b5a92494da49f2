#pragma once
// GPU timestamps: a query pool of `capacity` stamps; write() records one, read() returns the
// elapsed nanoseconds between consecutive stamps (using the device's timestampPeriod).
#include <cstdint>
#include <vector>

#include <vulkan/vulkan.h>

#include "vk/handle.h"

namespace crowdsynth::vk {

class Context;

class TimestampPool {
 public:
  TimestampPool() = default;
  TimestampPool(const Context& ctx, uint32_t capacity);

  // Resets all queries; record before the first write() of a frame.
  void reset(VkCommandBuffer cmd);
  // Writes stamp `index` after all work of `stage` before it completes.
  void write(VkCommandBuffer cmd, uint32_t index, VkPipelineStageFlags2 stage);
  // Waits for stamps 0..count-1 and returns them in nanoseconds from stamp 0.
  std::vector<double> read_ns(const Context& ctx, uint32_t count) const;

 private:
  Handle<VkQueryPool> pool_;
  uint32_t capacity_ = 0;
  double period_ns_ = 1.0;
};

}  // namespace crowdsynth::vk
