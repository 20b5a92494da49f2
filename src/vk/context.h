#pragma once
// Vulkan instance + physical/logical device + one graphics/compute queue: everything the
// renderer and GPU passes share. Device choice: a name given by the caller (substring match,
// e.g. "llvmpipe" or "NVIDIA"), otherwise the best device type (discrete > integrated > virtual
// > CPU); VK_DRIVER_FILES (read by the loader) restricts which drivers are visible at all.
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include <vulkan/vulkan.h>

#include "vk/handle.h"

namespace crowdsynth::vk {

struct ContextOptions {
  std::string device_name;        // empty: pick the best; otherwise substring of deviceName
  bool validation = false;        // enable VK_LAYER_KHRONOS_validation (error if missing)
  bool synchronization_validation = false;  // also VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION
  bool print_validation = true;   // print each validation message to stderr
  // Presentation (crowdsynth view): instance extensions the window system needs (e.g. from
  // glfwGetRequiredInstanceExtensions; an error names any the loader lacks), and whether the
  // device must offer VK_KHR_swapchain (devices without it are then unsuitable). Both empty/off
  // for offscreen use.
  std::vector<std::string> instance_extensions;
  bool swapchain = false;
};

// Validation is also switched on by the environment: CROWDSYNTH_VALIDATION=1,
// CROWDSYNTH_VALIDATION=sync for synchronization validation as well (tests set sync).
ContextOptions options_from_environment(ContextOptions base);

struct DeviceInfo {
  std::string name;
  std::string type;           // "discrete GPU", "integrated GPU", "virtual GPU", "CPU", "other"
  std::string driver;         // driverName + driverInfo
  uint32_t api_version = 0;
  uint32_t vendor_id = 0;
  uint32_t device_id = 0;
  uint64_t device_local_bytes = 0;
  float timestamp_period_ns = 0.0f;
  uint32_t max_storage_buffer_range = 0;
  uint32_t max_compute_workgroup_invocations = 0;
  bool suitable = false;      // Vulkan 1.3, graphics+compute queue, features we need
  std::string unsuitable_reason;
};

// Lists the devices the loader can see (an instance is created and destroyed for it).
// Throws std::runtime_error when Vulkan itself cannot be initialized.
std::vector<DeviceInfo> list_devices();

class Context {
 public:
  // Throws std::runtime_error with a clear message when no (suitable or named) device exists,
  // or when validation was requested but the layer is not installed.
  explicit Context(const ContextOptions& options = {});
  ~Context();
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  VkInstance instance() const { return instance_; }
  VkPhysicalDevice physical_device() const { return physical_device_; }
  VkDevice device() const { return device_; }
  VkQueue queue() const { return queue_; }
  uint32_t queue_family() const { return queue_family_; }
  const DeviceInfo& info() const { return info_; }
  const VkPhysicalDeviceProperties& properties() const { return properties_; }
  VkCommandPool command_pool() const { return command_pool_; }

  // A memory type index with all `required` flags among `type_bits`; throws if none.
  uint32_t memory_type(uint32_t type_bits, VkMemoryPropertyFlags required) const;
  // Same, but prefers a type that also has `preferred` flags.
  uint32_t memory_type(uint32_t type_bits, VkMemoryPropertyFlags required,
                       VkMemoryPropertyFlags preferred) const;

  // Number of validation messages (warnings and errors) seen since creation; the last few texts.
  uint64_t validation_message_count() const { return validation_count_.load(); }
  std::vector<std::string> validation_messages() const;
  bool validation_enabled() const { return validation_enabled_; }
  // Synchronization validation (hazards between commands) is on as well.
  bool synchronization_validation_enabled() const { return sync_validation_enabled_; }

  // Sets a debug name on an object (no-op without VK_EXT_debug_utils).
  void set_name(VkObjectType type, uint64_t handle, const char* name) const;

  void wait_idle() const;

 private:
  void release() noexcept;
  static VKAPI_ATTR VkBool32 VKAPI_CALL debug_callback(
      VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT types,
      const VkDebugUtilsMessengerCallbackDataEXT* data, void* user);

  VkInstance instance_ = VK_NULL_HANDLE;
  VkDebugUtilsMessengerEXT messenger_ = VK_NULL_HANDLE;
  VkPhysicalDevice physical_device_ = VK_NULL_HANDLE;
  VkDevice device_ = VK_NULL_HANDLE;
  VkQueue queue_ = VK_NULL_HANDLE;
  uint32_t queue_family_ = 0;
  VkCommandPool command_pool_ = VK_NULL_HANDLE;
  VkPhysicalDeviceProperties properties_{};
  VkPhysicalDeviceMemoryProperties memory_properties_{};
  DeviceInfo info_;
  bool validation_enabled_ = false;
  bool sync_validation_enabled_ = false;
  bool print_validation_ = true;
  PFN_vkSetDebugUtilsObjectNameEXT set_object_name_ = nullptr;
  std::atomic<uint64_t> validation_count_{0};
  mutable std::mutex messages_mutex_;
  std::vector<std::string> messages_;
};

}  // namespace crowdsynth::vk
