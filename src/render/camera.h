#pragma once
// Perspective camera for Vulkan clip space (depth 0..1, Y down in NDC, so the projection's Y
// axis is flipped here once and nowhere else).
#include <glm/glm.hpp>

namespace crowdsynth {

struct Camera {
  glm::vec3 position{0.0f, 6.0f, -14.0f};
  glm::vec3 target{0.0f, 1.0f, 0.0f};
  float fov_y_degrees = 40.0f;
  float near_plane = 0.1f;
  float far_plane = 500.0f;

  glm::mat4 view() const;
  glm::mat4 projection(float aspect) const;
  glm::mat4 view_projection(float aspect) const { return projection(aspect) * view(); }
};

// A camera looking at `center` from `distance` metres along the horizontal bearing `azimuth_deg`
// (0 = from -Z towards +Z) and `elevation_deg` above the ground.
Camera orbit_camera(const glm::vec3& center, float distance, float azimuth_deg, float elevation_deg,
                    float fov_y_degrees = 40.0f);

// The overview of a crowd `crowd_extent` metres across around `centroid`: front-left, slightly
// above it, at a distance that grows with the extent (at least 6 m).
Camera crowd_overview_camera(const glm::vec3& centroid, float crowd_extent);

}  // namespace crowdsynth
