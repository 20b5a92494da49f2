#include "render/camera_controller.h"

#include <algorithm>
#include <cmath>

namespace crowdsynth {

CameraController::CameraController(const Camera& start)
    : target_(start.target), fov_y_(start.fov_y_degrees), near_(start.near_plane), far_(start.far_plane) {
  const glm::vec3 offset = start.position - start.target;
  const float d = glm::length(offset);
  if (d < 1e-6f) {
    distance_ = kMinDistance;
    azimuth_ = 0.0f;
    elevation_ = 30.0f;
    return;
  }
  const glm::vec3 u = offset / d;
  distance_ = d;
  // Inverse of orbit_camera: offset = d (sin az cos el, sin el, -cos az cos el).
  elevation_ = glm::degrees(std::asin(std::clamp(u.y, -1.0f, 1.0f)));
  azimuth_ = glm::degrees(std::atan2(u.x, -u.z));
}

Camera CameraController::camera() const {
  const float az = glm::radians(azimuth_), el = glm::radians(elevation_);
  Camera c;
  c.target = target_;
  c.position = target_ + distance_ * glm::vec3(std::sin(az) * std::cos(el), std::sin(el), -std::cos(az) * std::cos(el));
  c.fov_y_degrees = fov_y_;
  c.near_plane = near_;
  c.far_plane = std::max(far_, distance_ * 10.0f);  // as orbit_camera: the far side of the crowd stays in view
  return c;
}

void CameraController::orbit(float dx, float dy) {
  azimuth_ = std::fmod(azimuth_ + dx * kDegreesPerPixel, 360.0f);
  elevation_ = std::clamp(elevation_ + dy * kDegreesPerPixel, kMinElevation, kMaxElevation);
}

void CameraController::pan(float dx, float dy, float viewport_height) {
  if (viewport_height <= 0.0f) return;
  const float metres_per_pixel = 2.0f * distance_ * std::tan(glm::radians(fov_y_) * 0.5f) / viewport_height;
  const float az = glm::radians(azimuth_);
  // Horizontal axes of the view: right on screen, and forward (away from the camera).
  const glm::vec3 forward(-std::sin(az), 0.0f, std::cos(az));
  const glm::vec3 right(-std::cos(az), 0.0f, -std::sin(az));  // forward x up
  target_ += metres_per_pixel * (-dx * right + dy * forward);
}

void CameraController::zoom(float steps) {
  distance_ = std::clamp(distance_ * std::pow(kZoomPerStep, steps), kMinDistance, kMaxDistance);
}

Ray pick_ray(const Camera& camera, float x, float y, float width, float height) {
  // Vulkan NDC: x right, y down (the projection's flip), depth 0 (near) .. 1 (far).
  const glm::vec2 ndc(2.0f * x / width - 1.0f, 2.0f * y / height - 1.0f);
  const glm::mat4 inverse = glm::inverse(camera.view_projection(width / height));
  glm::vec4 near_point = inverse * glm::vec4(ndc, 0.0f, 1.0f);
  glm::vec4 far_point = inverse * glm::vec4(ndc, 1.0f, 1.0f);
  near_point /= near_point.w;
  far_point /= far_point.w;
  Ray r;
  r.origin = glm::vec3(near_point);
  r.direction = glm::normalize(glm::vec3(far_point) - glm::vec3(near_point));
  return r;
}

std::optional<glm::vec2> ground_hit(const Ray& ray, float ground_y) {
  if (std::fabs(ray.direction.y) < 1e-6f) return std::nullopt;
  const float t = (ground_y - ray.origin.y) / ray.direction.y;
  if (!std::isfinite(t) || t < 0.0f) return std::nullopt;
  const glm::vec3 p = ray.origin + t * ray.direction;
  return glm::vec2(p.x, p.z);
}

}  // namespace crowdsynth
