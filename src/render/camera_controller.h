#pragma once
// The viewer's camera controls as plain maths (no window, no Vulkan): an orbit camera around a
// target point (orbit with the left mouse button, pan with the right or middle one, zoom with
// the wheel) and picking, the ray through a pixel and where it meets the ground plane.
// Angles follow orbit_camera (render/camera.h): azimuth 0 looks from -Z towards +Z, elevation
// above the ground.
#include <optional>

#include <glm/glm.hpp>

#include "render/camera.h"

namespace crowdsynth {

class CameraController {
 public:
  // Degrees of orbit per pixel dragged; 0.3 turns a half circle across a 600-pixel drag.
  static constexpr float kDegreesPerPixel = 0.3f;
  // Distance factor per wheel step (one notch): 15 % closer, the step of common map viewers.
  static constexpr float kZoomPerStep = 0.85f;
  static constexpr float kMinElevation = 2.0f, kMaxElevation = 89.0f;  // degrees: stays above ground
  static constexpr float kMinDistance = 0.5f, kMaxDistance = 5000.0f;  // metres

  // The orbit that reproduces `start` (its position, target, field of view and clip planes).
  // A start camera at its target gets distance kMinDistance.
  explicit CameraController(const Camera& start);

  Camera camera() const;
  const glm::vec3& target() const { return target_; }
  float distance() const { return distance_; }
  float azimuth_degrees() const { return azimuth_; }
  float elevation_degrees() const { return elevation_; }

  // Dragging by (dx, dy) pixels: right turns the view around the target (azimuth), down raises
  // the camera (elevation, clamped to kMinElevation..kMaxElevation). Target and distance stay.
  void orbit(float dx, float dy);
  // Dragging the ground by (dx, dy) pixels in a viewport `viewport_height` pixels tall: the
  // target moves in its horizontal plane, opposite to the drag (the scene follows the cursor),
  // by the metres a pixel spans at the target's distance. Distance and angles stay.
  void pan(float dx, float dy, float viewport_height);
  // `steps` wheel notches (positive: closer): distance x kZoomPerStep^steps, clamped. Target and
  // angles stay.
  void zoom(float steps);

 private:
  glm::vec3 target_;
  float distance_, azimuth_, elevation_;
  float fov_y_, near_, far_;
};

// A ray: origin and unit direction.
struct Ray {
  glm::vec3 origin{0.0f};
  glm::vec3 direction{0.0f, 0.0f, 1.0f};
};

// The ray from the camera through the point (x, y) of a width x height viewport, in pixels from
// the top-left corner (a pixel's centre is at +0.5): (width/2, height/2) is the view axis.
Ray pick_ray(const Camera& camera, float x, float y, float width, float height);

// Where `ray` meets the horizontal plane y = ground_y, as (x, z); none when the ray runs
// parallel to it or away from it.
std::optional<glm::vec2> ground_hit(const Ray& ray, float ground_y = 0.0f);

}  // namespace crowdsynth
