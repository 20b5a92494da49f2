#pragma once
// What one cull (shaders/anim_cull*.comp) writes and its draws read: the indirect draw of every
// list, the visible lists, and with the pool the pooled draws and lists. The renderer keeps two,
// the view's and the sun's (its shadow casters).
#include <cstdint>
#include <span>
#include <string>

#include <vulkan/vulkan.h>

#include "shared/cull_layout.h"
#include "vk/buffer.h"

namespace crowdsynth {

namespace vk {
class Context;
}  // namespace vk

struct CullLists {
  CullLists() = default;
  // `lists` lists (mesh types x kLodLevels) of up to `characters` each; the pooled lists only
  // with `pooling` (one element otherwise). `name` prefixes the buffers' debug names.
  CullLists(const vk::Context& ctx, uint32_t lists, uint32_t characters, bool pooling, const std::string& name);

  // Resets the draws to `draws` and, with the pool, the pooled draws to `pooled` (no instances:
  // the cull fills them in). Record before the cull.
  void record_reset(VkCommandBuffer cmd, std::span<const gpu::DrawIndexedCommand> draws,
                    std::span<const gpu::DrawIndexedCommand> pooled) const;

  vk::Buffer draws;         // DrawIndexedCommand per list (vertex-skinned draws)
  vk::Buffer visible;       // uint character[list * characters + k]
  vk::Buffer pooled_draws;  // DrawIndexedCommand per list (pooled draws, vertex offset 0)
  vk::Buffer pooled;        // PooledInstance[list * characters + k]
};

}  // namespace crowdsynth
