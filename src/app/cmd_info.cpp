// `crowdsynth info`: the Vulkan devices the loader sees and what crowdsynth would pick.
#include <cstdio>

#include "app/command.h"
#include "vk/context.h"

namespace crowdsynth {

Command add_info_command(CLI::App& parent) {
  CLI::App* sub = parent.add_subcommand("info", "List Vulkan devices and their properties");
  return {sub, [] {
            std::vector<vk::DeviceInfo> devices = vk::list_devices();
            std::printf("Vulkan devices (%zu):\n", devices.size());
            for (size_t i = 0; i < devices.size(); ++i) {
              const vk::DeviceInfo& d = devices[i];
              std::printf("  [%zu] %s\n", i, d.name.c_str());
              std::printf("      type: %s, vendor 0x%04x, device 0x%04x\n", d.type.c_str(), d.vendor_id, d.device_id);
              std::printf("      driver: %s\n", d.driver.c_str());
              std::printf("      Vulkan %u.%u.%u, device-local memory %.1f GiB\n", VK_API_VERSION_MAJOR(d.api_version),
                          VK_API_VERSION_MINOR(d.api_version), VK_API_VERSION_PATCH(d.api_version),
                          d.device_local_bytes / double(1ull << 30));
              std::printf("      timestamp period %.2f ns, max storage buffer %u MiB, max workgroup %u\n",
                          d.timestamp_period_ns, d.max_storage_buffer_range >> 20,
                          d.max_compute_workgroup_invocations);
              std::printf("      usable by crowdsynth: %s\n",
                          d.suitable ? "yes" : ("no, " + d.unsuitable_reason).c_str());
            }
            if (devices.empty()) {
              std::fprintf(stderr, "crowdsynth: error: no Vulkan device found (install mesa-vulkan-drivers)\n");
              return kExitFailure;
            }
            vk::Context ctx(vk::options_from_environment({}));
            std::printf("default choice: %s\n", ctx.info().name.c_str());
            return kExitOk;
          }};
}

}  // namespace crowdsynth
