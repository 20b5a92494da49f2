#include "vk/timestamps.h"

#include <stdexcept>

#include "vk/check.h"
#include "vk/context.h"

namespace crowdsynth::vk {

TimestampPool::TimestampPool(const Context& ctx, uint32_t capacity)
    : capacity_(capacity), period_ns_(ctx.properties().limits.timestampPeriod) {
  VkDevice device = ctx.device();
  VkQueryPoolCreateInfo ci{VK_STRUCTURE_TYPE_QUERY_POOL_CREATE_INFO};
  ci.queryType = VK_QUERY_TYPE_TIMESTAMP;
  ci.queryCount = capacity;
  VkQueryPool pool = VK_NULL_HANDLE;
  VK_CHECK(vkCreateQueryPool(device, &ci, nullptr, &pool));
  pool_ = Handle<VkQueryPool>(pool, [device](VkQueryPool p) { vkDestroyQueryPool(device, p, nullptr); });
}

void TimestampPool::reset(VkCommandBuffer cmd) { vkCmdResetQueryPool(cmd, pool_, 0, capacity_); }

void TimestampPool::write(VkCommandBuffer cmd, uint32_t index, VkPipelineStageFlags2 stage) {
  if (index >= capacity_) throw std::out_of_range("timestamp index beyond pool capacity");
  vkCmdWriteTimestamp2(cmd, stage, pool_, index);
}

std::vector<double> TimestampPool::read_ns(const Context& ctx, uint32_t count) const {
  std::vector<uint64_t> raw(count);
  VK_CHECK(vkGetQueryPoolResults(ctx.device(), pool_, 0, count, raw.size() * sizeof(uint64_t),
                                 raw.data(), sizeof(uint64_t),
                                 VK_QUERY_RESULT_64_BIT | VK_QUERY_RESULT_WAIT_BIT));
  std::vector<double> ns(count);
  for (uint32_t i = 0; i < count; ++i) ns[i] = static_cast<double>(raw[i] - raw[0]) * period_ns_;
  return ns;
}

}  // namespace crowdsynth::vk
