#pragma once
// The sun's shadow map projection for a camera: an orthographic box along the sun direction that
// covers what the camera sees of the ground layer y in [0, kShadowCasterHeight] up to
// `max_distance`, made square and snapped to whole shadow-map texels so the shadows of still
// characters stay put while the camera moves (no shimmering edges).
#include <array>
#include <cstdint>

#include <glm/glm.hpp>

#include "render/camera.h"

namespace crowdsynth {

// Characters are below 2.2 m (procedural humanoid 1.8 m + raised arms and margin).
inline constexpr float kShadowCasterHeight = 2.2f;

struct SunShadow {
  glm::mat4 view_proj{1.0f};          // world -> light clip space (Vulkan, 0 <= z <= w)
  std::array<glm::vec4, 6> planes{};  // its box as inward planes (culling the shadow casters)
  float texel_metres = 0.0f;          // world size of one shadow-map texel
  float max_distance = 0.0f;          // shadows fade out towards this camera distance
};

// The distance the sun's map covers from the camera: `max_distance`, or the far plane if nearer.
inline float sun_shadow_distance(const Camera& camera, float max_distance) {
  return camera.far_plane < max_distance ? camera.far_plane : max_distance;
}

// `sun_direction` points towards the sun (normalized here; it must be above the horizon,
// y > 0.05, else std::invalid_argument). `map_size`: texels along each side.
SunShadow fit_sun_shadow(const Camera& camera, float aspect, glm::vec3 sun_direction,
                         float max_distance, uint32_t map_size);

}  // namespace crowdsynth
