#pragma once
// VK_CHECK: evaluates a Vulkan call and throws VulkanError naming the VkResult and file:line when
// it did not return VK_SUCCESS. Never compiled out (HOUSE_STYLE "GPU interface").
#include <stdexcept>
#include <string>

#include <vulkan/vulkan.h>

namespace crowdsynth::vk {

// Thrown for any failed Vulkan call; result() lets callers react to VK_ERROR_DEVICE_LOST etc.
class VulkanError : public std::runtime_error {
 public:
  VulkanError(VkResult result, const std::string& message)
      : std::runtime_error(message), result_(result) {}
  VkResult result() const { return result_; }

 private:
  VkResult result_;
};

// "VK_ERROR_OUT_OF_DEVICE_MEMORY" etc.; "VkResult(<n>)" for values it does not know.
const char* result_name(VkResult result);

[[noreturn]] void throw_vk_error(VkResult result, const char* expr, const char* file, int line);

}  // namespace crowdsynth::vk

#define VK_CHECK(expr)                                                                   \
  do {                                                                                   \
    VkResult vk_check_result_ = (expr);                                                  \
    if (vk_check_result_ != VK_SUCCESS)                                                  \
      ::crowdsynth::vk::throw_vk_error(vk_check_result_, #expr, __FILE__, __LINE__);     \
  } while (0)
