#pragma once
// The triangles a GpuCrowdPipeline drew in its last frame, into the view and into the sun's shadow
// map, counted on the CPU by the twin of its two culls (classify_character,
// anim/crowd_visibility.h) on the animation's bounds: the renderer counts only the view's
// characters (last_lod_counts), and the bench needs the shadow casters too (the shadow map's
// ceiling, src/app/ceiling_table.h).
#include <array>
#include <cstdint>

#include "render/camera.h"
#include "render/crowd_renderer.h"
#include "shared/cull_layout.h"

namespace crowdsynth {

namespace vk {
class Context;
}
class GpuCrowdPipeline;

struct DrawnTriangles {
  std::array<uint32_t, gpu::kLodLevels> view_lods{}, shadow_lods{};  // characters per level
  double view = 0.0, shadow = 0.0;                                   // triangles
};

// `camera` and `look`: those of the pipeline's last frame (after finish(), so that its bounds are
// that frame's). Reads the bounds back (waits for the device).
DrawnTriangles drawn_triangles(const vk::Context& ctx, GpuCrowdPipeline& pipeline,
                               const Camera& camera, const SceneLook& look);

}  // namespace crowdsynth
