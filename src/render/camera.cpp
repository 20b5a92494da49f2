#include "render/camera.h"

#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

namespace crowdsynth {

glm::mat4 Camera::view() const { return glm::lookAt(position, target, glm::vec3(0, 1, 0)); }

glm::mat4 Camera::projection(float aspect) const {
  glm::mat4 p = glm::perspective(glm::radians(fov_y_degrees), aspect, near_plane, far_plane);
  p[1][1] *= -1.0f;  // Vulkan NDC has +Y down
  return p;
}

Camera orbit_camera(const glm::vec3& center, float distance, float azimuth_deg, float elevation_deg,
                    float fov_y_degrees) {
  const float az = glm::radians(azimuth_deg), el = glm::radians(elevation_deg);
  Camera c;
  c.target = center;
  c.position = center + distance * glm::vec3(std::sin(az) * std::cos(el), std::sin(el),
                                             -std::cos(az) * std::cos(el));
  c.fov_y_degrees = fov_y_degrees;
  c.far_plane = std::max(500.0f, distance * 10.0f);
  return c;
}

Camera crowd_overview_camera(const glm::vec3& centroid, float crowd_extent) {
  const float distance = std::max(6.0f, 1.6f * crowd_extent + 4.0f);
  return orbit_camera(glm::vec3(centroid.x, 0.9f, centroid.z), distance, 145.0f, 20.0f, 40.0f);
}

}  // namespace crowdsynth
