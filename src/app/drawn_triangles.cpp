#include "app/drawn_triangles.h"

#include <algorithm>
#include <vector>

#include <glm/glm.hpp>

#include "anim/crowd_visibility.h"
#include "render/gpu_crowd_pipeline.h"
#include "render/sun_shadow.h"
#include "vk/buffer_download.h"

namespace crowdsynth {

DrawnTriangles drawn_triangles(const vk::Context& ctx, GpuCrowdPipeline& p, const Camera& camera,
                               const SceneLook& look) {
  const AnimatedCrowdRenderer& renderer = p.renderer();
  const std::vector<glm::vec4> bounds = vk::download_as<glm::vec4>(
      ctx, p.animation().bounds_buffer(), 0, size_t(p.animation().count()));
  const VisibilityRule view = renderer.rule();
  // The sun's cull as AnimatedCrowdRenderer::set_frame sets it up.
  const float aspect = float(p.offscreen().width()) / float(p.offscreen().height());
  const VisibilityRule sun = shadow_caster_rule(
      view, fit_sun_shadow(camera, aspect, look.sun_direction, look.shadow_distance,
                           p.offscreen().crowd().shadow_map().size())
                .planes);
  DrawnTriangles d;
  for (const glm::vec4& b : bounds) {
    // Body types past the last mesh are drawn with the last (the renderer's rule).
    const auto tris = renderer.lod_triangles(std::min(int(b.w), renderer.mesh_count() - 1));
    const int v = classify_character(view, glm::vec3(b)).lod;
    if (v >= 0) {
      ++d.view_lods[v];
      d.view += tris[v];
    }
    const int s = look.shadows ? classify_character(sun, glm::vec3(b)).lod : -1;
    if (s >= 0) {
      ++d.shadow_lods[s];
      d.shadow += tris[s];
    }
  }
  return d;
}

}  // namespace crowdsynth
