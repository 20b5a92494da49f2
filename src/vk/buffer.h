#pragma once
// A VkBuffer with its own memory. Upload buffers stay mapped (host-visible, coherent) for
// per-frame writes; readback buffers are mapped and host-cached; device-local buffers are
// filled through a staging copy.
#include <cstddef>
#include <cstdint>

#include <vulkan/vulkan.h>

#include "vk/handle.h"

namespace crowdsynth::vk {

class Context;

enum class MemoryUse : uint8_t {
  DeviceLocal,  // GPU only; write with upload()
  Upload,       // host-visible coherent, persistently mapped (CPU writes, GPU reads)
  Readback,     // host-visible (cached when available), persistently mapped (GPU writes, CPU reads)
};

class Buffer {
 public:
  Buffer() = default;
  // Throws VulkanError when allocation fails (VK_ERROR_OUT_OF_DEVICE_MEMORY etc.).
  Buffer(const Context& ctx, VkDeviceSize size, VkBufferUsageFlags usage, MemoryUse use,
         const char* debug_name = nullptr);

  VkBuffer get() const { return buffer_.get(); }
  VkDeviceSize size() const { return size_; }
  // Mapped pointer for Upload/Readback buffers, nullptr for DeviceLocal.
  void* mapped() const { return mapped_; }
  template <typename T>
  T* mapped_as() const { return static_cast<T*>(mapped_); }

  // Copies `bytes` from `data` to offset `offset`: memcpy when mapped, otherwise through a
  // temporary staging buffer and a one-shot submission (waits for completion).
  void upload(const Context& ctx, const void* data, VkDeviceSize bytes, VkDeviceSize offset = 0);
  // Makes GPU writes visible to the host for non-coherent readback memory (no-op otherwise).
  void invalidate(const Context& ctx) const;

 private:
  Handle<VkBuffer> buffer_;
  Handle<VkDeviceMemory> memory_;
  VkDeviceSize size_ = 0;
  void* mapped_ = nullptr;
  bool coherent_ = true;
};

}  // namespace crowdsynth::vk
