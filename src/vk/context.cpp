#include "vk/context.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>

#include "vk/check.h"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define CROWDSYNTH_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define CROWDSYNTH_ASAN 1
#endif
#ifdef CROWDSYNTH_ASAN
#include <dlfcn.h>
#endif

namespace crowdsynth::vk {
namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool layer_available(const char* name) {
  uint32_t count = 0;
  vkEnumerateInstanceLayerProperties(&count, nullptr);
  std::vector<VkLayerProperties> layers(count);
  vkEnumerateInstanceLayerProperties(&count, layers.data());
  return std::any_of(layers.begin(), layers.end(),
                     [&](const VkLayerProperties& l) { return std::strcmp(l.layerName, name) == 0; });
}

bool instance_extension_available(const char* name) {
  uint32_t count = 0;
  vkEnumerateInstanceExtensionProperties(nullptr, &count, nullptr);
  std::vector<VkExtensionProperties> exts(count);
  vkEnumerateInstanceExtensionProperties(nullptr, &count, exts.data());
  return std::any_of(exts.begin(), exts.end(), [&](const VkExtensionProperties& e) {
    return std::strcmp(e.extensionName, name) == 0;
  });
}

const char* type_name(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return "discrete GPU";
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return "integrated GPU";
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return "virtual GPU";
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return "CPU";
    default: return "other";
  }
}

// Higher is better: a real GPU before a software rasterizer.
int type_rank(VkPhysicalDeviceType type) {
  switch (type) {
    case VK_PHYSICAL_DEVICE_TYPE_DISCRETE_GPU: return 4;
    case VK_PHYSICAL_DEVICE_TYPE_INTEGRATED_GPU: return 3;
    case VK_PHYSICAL_DEVICE_TYPE_VIRTUAL_GPU: return 2;
    case VK_PHYSICAL_DEVICE_TYPE_CPU: return 1;
    default: return 0;
  }
}

int find_queue_family(VkPhysicalDevice pd) {
  uint32_t count = 0;
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &count, nullptr);
  std::vector<VkQueueFamilyProperties> families(count);
  vkGetPhysicalDeviceQueueFamilyProperties(pd, &count, families.data());
  for (uint32_t i = 0; i < count; ++i) {
    const VkQueueFlags need = VK_QUEUE_GRAPHICS_BIT | VK_QUEUE_COMPUTE_BIT;
    if ((families[i].queueFlags & need) == need && families[i].timestampValidBits > 0)
      return static_cast<int>(i);
  }
  return -1;
}

DeviceInfo describe(VkPhysicalDevice pd) {
  VkPhysicalDeviceDriverProperties driver{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_DRIVER_PROPERTIES};
  VkPhysicalDeviceProperties2 props2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_PROPERTIES_2, &driver};
  vkGetPhysicalDeviceProperties2(pd, &props2);
  const VkPhysicalDeviceProperties& p = props2.properties;
  VkPhysicalDeviceMemoryProperties mem{};
  vkGetPhysicalDeviceMemoryProperties(pd, &mem);

  DeviceInfo info;
  info.name = p.deviceName;
  info.type = type_name(p.deviceType);
  info.driver = std::string(driver.driverName) + " " + driver.driverInfo;
  info.api_version = p.apiVersion;
  info.vendor_id = p.vendorID;
  info.device_id = p.deviceID;
  for (uint32_t i = 0; i < mem.memoryHeapCount; ++i)
    if (mem.memoryHeaps[i].flags & VK_MEMORY_HEAP_DEVICE_LOCAL_BIT)
      info.device_local_bytes += mem.memoryHeaps[i].size;
  info.timestamp_period_ns = p.limits.timestampPeriod;
  info.max_storage_buffer_range = p.limits.maxStorageBufferRange;
  info.max_compute_workgroup_invocations = p.limits.maxComputeWorkGroupInvocations;

  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceFeatures2 f2{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f13};
  if (p.apiVersion >= VK_API_VERSION_1_3) vkGetPhysicalDeviceFeatures2(pd, &f2);
  if (p.apiVersion < VK_API_VERSION_1_3) {
    info.unsuitable_reason = "needs Vulkan 1.3";
  } else if (!f13.dynamicRendering || !f13.synchronization2) {
    info.unsuitable_reason = "no dynamicRendering/synchronization2";
  } else if (find_queue_family(pd) < 0) {
    info.unsuitable_reason = "no graphics+compute queue with timestamps";
  } else {
    info.suitable = true;
  }
  return info;
}

bool device_extension_available(VkPhysicalDevice pd, const char* name) {
  uint32_t count = 0;
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &count, nullptr);
  std::vector<VkExtensionProperties> exts(count);
  vkEnumerateDeviceExtensionProperties(pd, nullptr, &count, exts.data());
  return std::any_of(exts.begin(), exts.end(), [&](const VkExtensionProperties& e) {
    return std::strcmp(e.extensionName, name) == 0;
  });
}

VkInstance create_instance(bool validation, bool sync_validation, bool debug_utils,
                           const std::vector<std::string>& extra_extensions = {}) {
  VkApplicationInfo app{VK_STRUCTURE_TYPE_APPLICATION_INFO};
  app.pApplicationName = "crowdsynth";
  app.pEngineName = "crowdsynth";
  app.apiVersion = VK_API_VERSION_1_3;

  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  if (validation) layers.push_back(kValidationLayer);
  if (debug_utils) extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  for (const std::string& e : extra_extensions) extensions.push_back(e.c_str());

  VkValidationFeatureEnableEXT enables[] = {VK_VALIDATION_FEATURE_ENABLE_SYNCHRONIZATION_VALIDATION_EXT};
  VkValidationFeaturesEXT features{VK_STRUCTURE_TYPE_VALIDATION_FEATURES_EXT};
  features.enabledValidationFeatureCount = 1;
  features.pEnabledValidationFeatures = enables;

  VkInstanceCreateInfo ci{VK_STRUCTURE_TYPE_INSTANCE_CREATE_INFO};
  ci.pNext = (validation && sync_validation) ? &features : nullptr;
  ci.pApplicationInfo = &app;
  ci.enabledLayerCount = static_cast<uint32_t>(layers.size());
  ci.ppEnabledLayerNames = layers.data();
  ci.enabledExtensionCount = static_cast<uint32_t>(extensions.size());
  ci.ppEnabledExtensionNames = extensions.data();
  VkInstance instance = VK_NULL_HANDLE;
  VkResult r = vkCreateInstance(&ci, nullptr, &instance);
  if (r == VK_ERROR_INCOMPATIBLE_DRIVER)
    throw std::runtime_error("no Vulkan driver found (VK_ERROR_INCOMPATIBLE_DRIVER): install "
                             "mesa-vulkan-drivers (lavapipe) or a GPU driver, or check VK_DRIVER_FILES");
  VK_CHECK(r);
  return instance;
}

std::vector<VkPhysicalDevice> physical_devices(VkInstance instance) {
  uint32_t count = 0;
  VkResult r = vkEnumeratePhysicalDevices(instance, &count, nullptr);
  if (r != VK_SUCCESS && r != VK_INCOMPLETE) VK_CHECK(r);
  std::vector<VkPhysicalDevice> devices(count);
  if (count) VK_CHECK(vkEnumeratePhysicalDevices(instance, &count, devices.data()));
  return devices;
}

}  // namespace

ContextOptions options_from_environment(ContextOptions base) {
  if (const char* v = std::getenv("CROWDSYNTH_VALIDATION"); v && *v && std::strcmp(v, "0") != 0) {
    base.validation = true;
    if (std::strcmp(v, "sync") == 0) base.synchronization_validation = true;
  }
  return base;
}

#ifdef CROWDSYNTH_ASAN
static void keep_vulkan_libraries_mapped();
#endif

std::vector<DeviceInfo> list_devices() {
#ifdef CROWDSYNTH_ASAN
  keep_vulkan_libraries_mapped();  // `info` too: a layer the environment enables is unloaded with the instance
#endif
  VkInstance instance = create_instance(false, false, false);
  std::vector<DeviceInfo> out;
  for (VkPhysicalDevice pd : physical_devices(instance)) out.push_back(describe(pd));
  vkDestroyInstance(instance, nullptr);
  return out;
}

#ifdef CROWDSYNTH_ASAN
// Sanitizer builds only: the loader dlclose()s the validation layer and the driver when the
// instance is destroyed, so LeakSanitizer (which runs at exit) sees their allocations as
// "<unknown module>" and tools/sanitizers/lsan.supp cannot name them. Loading both once more with
// RTLD_NODELETE (and RTLD_LOCAL: no symbol of theirs interposes on the loader's) keeps them mapped.
static void keep_vulkan_libraries_mapped() {
  static const bool done = [] {
    for (const char* lib : {"libVkLayer_khronos_validation.so", "libvulkan_lvp.so"})
      (void)dlopen(lib, RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);  // absent: nothing to keep
    return true;
  }();
  (void)done;
}
#endif

// The device options.device_name picks (a substring of its name; empty: any), of the suitable
// ones the highest ranked type (discrete, integrated, virtual, CPU); std::runtime_error listing
// the devices seen where none is suitable.
static VkPhysicalDevice pick_physical_device(VkInstance instance, const ContextOptions& options) {
  std::vector<VkPhysicalDevice> devices = physical_devices(instance);
  if (devices.empty())
    throw std::runtime_error("no Vulkan device found: install mesa-vulkan-drivers (lavapipe) or a "
                             "GPU driver, or check VK_DRIVER_FILES");
  int best = -1, best_rank = -1;
  std::string seen;
  for (size_t i = 0; i < devices.size(); ++i) {
    DeviceInfo d = describe(devices[i]);
    if (d.suitable && options.swapchain && !device_extension_available(devices[i], VK_KHR_SWAPCHAIN_EXTENSION_NAME)) {
      d.suitable = false;
      d.unsuitable_reason = "cannot present: no VK_KHR_swapchain";
    }
    seen += (seen.empty() ? "" : ", ") + ("'" + d.name + "'") +
            (d.suitable ? "" : " (" + d.unsuitable_reason + ")");
    if (!d.suitable) continue;
    if (!options.device_name.empty() && d.name.find(options.device_name) == std::string::npos)
      continue;
    VkPhysicalDeviceProperties p;
    vkGetPhysicalDeviceProperties(devices[i], &p);
    if (type_rank(p.deviceType) > best_rank) {
      best = static_cast<int>(i);
      best_rank = type_rank(p.deviceType);
    }
  }
  if (best < 0) {
    if (!options.device_name.empty())
      throw std::runtime_error("no suitable Vulkan device matches '" + options.device_name +
                               "'; devices: " + seen);
    throw std::runtime_error("no suitable Vulkan device; devices: " + seen);
  }
  return devices[size_t(best)];
}

// The logical device with one queue of `queue_family`, the features the renderer uses that
// `physical` offers, and (`swapchain`) VK_KHR_swapchain.
static VkDevice create_device(VkPhysicalDevice physical, uint32_t queue_family, bool swapchain) {
  // Features: what the device offers of what we use.
  VkPhysicalDeviceVulkan13Features have13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  VkPhysicalDeviceVulkan12Features have12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &have13};
  VkPhysicalDeviceVulkan11Features have11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES, &have12};
  VkPhysicalDeviceFeatures2 have{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &have11};
  vkGetPhysicalDeviceFeatures2(physical, &have);

  VkPhysicalDeviceVulkan13Features f13{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_3_FEATURES};
  f13.dynamicRendering = VK_TRUE;
  f13.synchronization2 = VK_TRUE;
  f13.maintenance4 = have13.maintenance4;
  VkPhysicalDeviceVulkan12Features f12{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_2_FEATURES, &f13};
  f12.hostQueryReset = have12.hostQueryReset;
  f12.scalarBlockLayout = have12.scalarBlockLayout;
  f12.drawIndirectCount = have12.drawIndirectCount;
  VkPhysicalDeviceVulkan11Features f11{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_VULKAN_1_1_FEATURES, &f12};
  f11.shaderDrawParameters = have11.shaderDrawParameters;
  VkPhysicalDeviceFeatures2 f{VK_STRUCTURE_TYPE_PHYSICAL_DEVICE_FEATURES_2, &f11};
  f.features.multiDrawIndirect = have.features.multiDrawIndirect;
  f.features.drawIndirectFirstInstance = have.features.drawIndirectFirstInstance;
  f.features.fillModeNonSolid = have.features.fillModeNonSolid;
  f.features.shaderInt64 = have.features.shaderInt64;

  float priority = 1.0f;
  VkDeviceQueueCreateInfo qci{VK_STRUCTURE_TYPE_DEVICE_QUEUE_CREATE_INFO};
  qci.queueFamilyIndex = queue_family;
  qci.queueCount = 1;
  qci.pQueuePriorities = &priority;
  VkDeviceCreateInfo dci{VK_STRUCTURE_TYPE_DEVICE_CREATE_INFO, &f};
  dci.queueCreateInfoCount = 1;
  dci.pQueueCreateInfos = &qci;
  const char* swapchain_extension = VK_KHR_SWAPCHAIN_EXTENSION_NAME;
  if (swapchain) {
    dci.enabledExtensionCount = 1;
    dci.ppEnabledExtensionNames = &swapchain_extension;
  }
  VkDevice device = VK_NULL_HANDLE;
  VK_CHECK(vkCreateDevice(physical, &dci, nullptr, &device));
  return device;
}

Context::Context(const ContextOptions& options) : print_validation_(options.print_validation) {
#ifdef CROWDSYNTH_ASAN
  keep_vulkan_libraries_mapped();
#endif
  if (options.validation && !layer_available(kValidationLayer))
    throw std::runtime_error(std::string("Vulkan validation was requested but ") + kValidationLayer +
                             " is not installed (Debian: vulkan-validationlayers)");
  const bool debug_utils = instance_extension_available(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  validation_enabled_ = options.validation;
  sync_validation_enabled_ = options.validation && options.synchronization_validation;
  for (const std::string& e : options.instance_extensions)
    if (!instance_extension_available(e.c_str()))
      throw std::runtime_error("the Vulkan loader lacks the instance extension " + e +
                               " that presenting to a window needs");
  instance_ = create_instance(options.validation, options.synchronization_validation, debug_utils,
                              options.instance_extensions);

  try {
    if (debug_utils) {
      auto create_messenger = reinterpret_cast<PFN_vkCreateDebugUtilsMessengerEXT>(
          vkGetInstanceProcAddr(instance_, "vkCreateDebugUtilsMessengerEXT"));
      set_object_name_ = reinterpret_cast<PFN_vkSetDebugUtilsObjectNameEXT>(
          vkGetInstanceProcAddr(instance_, "vkSetDebugUtilsObjectNameEXT"));
      if (options.validation && create_messenger) {
        VkDebugUtilsMessengerCreateInfoEXT mi{VK_STRUCTURE_TYPE_DEBUG_UTILS_MESSENGER_CREATE_INFO_EXT};
        mi.messageSeverity = VK_DEBUG_UTILS_MESSAGE_SEVERITY_WARNING_BIT_EXT |
                             VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT;
        mi.messageType = VK_DEBUG_UTILS_MESSAGE_TYPE_GENERAL_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_VALIDATION_BIT_EXT |
                         VK_DEBUG_UTILS_MESSAGE_TYPE_PERFORMANCE_BIT_EXT;
        mi.pfnUserCallback = &Context::debug_callback;
        mi.pUserData = this;
        VK_CHECK(create_messenger(instance_, &mi, nullptr, &messenger_));
      }
    }

    physical_device_ = pick_physical_device(instance_, options);
    info_ = describe(physical_device_);
    vkGetPhysicalDeviceProperties(physical_device_, &properties_);
    vkGetPhysicalDeviceMemoryProperties(physical_device_, &memory_properties_);
    queue_family_ = static_cast<uint32_t>(find_queue_family(physical_device_));

    device_ = create_device(physical_device_, queue_family_, options.swapchain);
    vkGetDeviceQueue(device_, queue_family_, 0, &queue_);

    VkCommandPoolCreateInfo pci{VK_STRUCTURE_TYPE_COMMAND_POOL_CREATE_INFO};
    pci.flags = VK_COMMAND_POOL_CREATE_RESET_COMMAND_BUFFER_BIT;
    pci.queueFamilyIndex = queue_family_;
    VK_CHECK(vkCreateCommandPool(device_, &pci, nullptr, &command_pool_));
  } catch (...) {
    release();
    throw;
  }
}

Context::~Context() { release(); }

void Context::release() noexcept {
  if (device_) {
    vkDeviceWaitIdle(device_);
    if (command_pool_) vkDestroyCommandPool(device_, command_pool_, nullptr);
    vkDestroyDevice(device_, nullptr);
    device_ = VK_NULL_HANDLE;
    command_pool_ = VK_NULL_HANDLE;
  }
  if (messenger_) {
    auto destroy = reinterpret_cast<PFN_vkDestroyDebugUtilsMessengerEXT>(
        vkGetInstanceProcAddr(instance_, "vkDestroyDebugUtilsMessengerEXT"));
    if (destroy) destroy(instance_, messenger_, nullptr);
    messenger_ = VK_NULL_HANDLE;
  }
  if (instance_) {
    vkDestroyInstance(instance_, nullptr);
    instance_ = VK_NULL_HANDLE;
  }
}

uint32_t Context::memory_type(uint32_t type_bits, VkMemoryPropertyFlags required) const {
  return memory_type(type_bits, required, 0);
}

uint32_t Context::memory_type(uint32_t type_bits, VkMemoryPropertyFlags required,
                              VkMemoryPropertyFlags preferred) const {
  int fallback = -1;
  for (uint32_t i = 0; i < memory_properties_.memoryTypeCount; ++i) {
    if (!(type_bits & (1u << i))) continue;
    VkMemoryPropertyFlags flags = memory_properties_.memoryTypes[i].propertyFlags;
    if ((flags & required) != required) continue;
    if ((flags & preferred) == preferred) return i;
    if (fallback < 0) fallback = static_cast<int>(i);
  }
  if (fallback < 0) throw std::runtime_error("no Vulkan memory type with the required properties");
  return static_cast<uint32_t>(fallback);
}

std::vector<std::string> Context::validation_messages() const {
  std::lock_guard<std::mutex> lock(messages_mutex_);
  return messages_;
}

void Context::set_name(VkObjectType type, uint64_t handle, const char* name) const {
  if (!set_object_name_ || !device_) return;
  VkDebugUtilsObjectNameInfoEXT ni{VK_STRUCTURE_TYPE_DEBUG_UTILS_OBJECT_NAME_INFO_EXT};
  ni.objectType = type;
  ni.objectHandle = handle;
  ni.pObjectName = name;
  set_object_name_(device_, &ni);
}

void Context::wait_idle() const { VK_CHECK(vkDeviceWaitIdle(device_)); }

VKAPI_ATTR VkBool32 VKAPI_CALL Context::debug_callback(
    VkDebugUtilsMessageSeverityFlagBitsEXT severity, VkDebugUtilsMessageTypeFlagsEXT,
    const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  auto* self = static_cast<Context*>(user);
  self->validation_count_.fetch_add(1);
  const char* level = (severity & VK_DEBUG_UTILS_MESSAGE_SEVERITY_ERROR_BIT_EXT) ? "error" : "warning";
  std::string text = std::string("validation ") + level + ": " +
                     (data && data->pMessage ? data->pMessage : "(no text)");
  if (self->print_validation_) std::fprintf(stderr, "%s\n", text.c_str());
  std::lock_guard<std::mutex> lock(self->messages_mutex_);
  if (self->messages_.size() < 64) self->messages_.push_back(std::move(text));
  return VK_FALSE;
}

}  // namespace crowdsynth::vk
