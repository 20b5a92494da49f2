#pragma once
// Scene cameras without Vulkan: where a scene's camera is at time t, from its keys or from the
// character it follows. Both are plain functions of time and character positions (the renderer
// turns a CameraPose into its Camera), so `simulate --out` records exactly what `render --scene`
// shows.
//
// Keys: position, target and vertical field of view at increasing times. "linear" interpolation
// (the original scene format) is piecewise linear and only C0. "smooth" is a monotone cubic
// Hermite spline per component (Fritsch-Carlson / pchip tangents, time as the parameter), chosen
// over Catmull-Rom because
//   - it is parametrized by the key times themselves, so it is C1 in time (a centripetal
//     Catmull-Rom is C1 in its own distance-based parameter, and re-timing it to the keys breaks
//     the velocity at every key);
//   - it never overshoots: between two keys every coordinate stays between the keys' values, so a
//     camera keyed above the ground never dips below it and the fov stays in its keyed range;
//   - with zero tangents at the first and last key it starts and ends at rest, so holding the end
//     keys before and after the path keeps it C1 everywhere.
//
// Follow: the camera looks at a character from a fixed world-space offset, tracking the
// character's ground point through a critically damped spring (the closed-form step of
// Kirmse, "Critically damped ease-in/ease-out smoothing", Game Programming Gems 4): no overshoot
// for a target at rest, no jumps (position is continuous, velocity is continuous), converging to
// the character + offset.
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace crowdsynth {

// What a camera shows: eye position and look-at point (metres, world), vertical fov (degrees).
struct CameraPose {
  glm::vec3 position{0.0f, 10.0f, -20.0f};
  glm::vec3 target{0.0f};
  float fov_y_degrees = 40.0f;
};

enum class CameraInterpolation { Linear, Smooth };

// One camera key: the pose at time t (seconds).
struct CameraKey {
  double t = 0.0;
  glm::vec3 position{0.0f, 10.0f, -20.0f};
  glm::vec3 target{0.0f};
  float fov_y_degrees = 40.0f;
};

// The pose at time t from keys (increasing t, at least one): the first key before it, the last
// after it, interpolated in between (see the file comment). Allocates nothing.
CameraPose camera_keys_at(std::span<const CameraKey> keys, CameraInterpolation interpolation,
                          double t);

// A follow camera's parameters (scene JSON "camera": {"follow": ...}).
struct CameraFollowSpec {
  int character = 0;                    // index into the scene's characters
  glm::vec3 offset{0.0f, 3.0f, -6.0f};  // eye = tracked ground point + offset (world axes), metres
  float target_height = 1.0f;  // look at the tracked point this high above the ground, metres
  float smoothing = 0.5f;      // seconds: the spring's time constant 1 / omega (> 0)
  float fov_y_degrees = 40.0f;
};

// The state of a follow camera: the tracked ground point and its velocity. Starts at rest on the
// character's start position, so the first frame already frames the character.
class FollowCamera {
 public:
  FollowCamera(const CameraFollowSpec& spec, glm::vec2 start);
  // Advances the spring by dt seconds (>= 0) towards the character's ground point `character`
  // (x, z), held constant over the step (exact solution, stable for any dt).
  void step(double dt, glm::vec2 character);
  CameraPose pose() const;
  glm::vec2 tracked() const { return glm::vec2(point_); }
  glm::vec2 velocity() const { return glm::vec2(velocity_); }

 private:
  CameraFollowSpec spec_;
  glm::dvec2 point_, velocity_{0.0};
};

}  // namespace crowdsynth
