#include "crowd/camera_path.h"

#include <algorithm>
#include <cmath>

namespace crowdsynth {
namespace {

// Fritsch-Carlson (pchip) tangent at an interior key from the secants on either side (h: the
// intervals' lengths): zero at a local extremum, else the weighted harmonic mean, which keeps
// the cubic monotone on both intervals.
double pchip_tangent(double h0, double d0, double h1, double d1) {
  if (d0 == 0.0 || d1 == 0.0 || (d0 > 0.0) != (d1 > 0.0)) return 0.0;
  const double w0 = 2.0 * h1 + h0, w1 = h1 + 2.0 * h0;
  return (w0 + w1) / (w0 / d0 + w1 / d1);
}

// The 7 interpolated channels of a key: position, target, fov.
double channel(const CameraKey& k, int c) {
  if (c < 3) return k.position[c];
  if (c < 6) return k.target[c - 3];
  return k.fov_y_degrees;
}

// Tangent of channel c at key i (zero at the first and last key).
double tangent(std::span<const CameraKey> keys, size_t i, int c) {
  if (i == 0 || i + 1 >= keys.size()) return 0.0;
  const double h0 = keys[i].t - keys[i - 1].t, h1 = keys[i + 1].t - keys[i].t;
  const double d0 = (channel(keys[i], c) - channel(keys[i - 1], c)) / h0;
  const double d1 = (channel(keys[i + 1], c) - channel(keys[i], c)) / h1;
  return pchip_tangent(h0, d0, h1, d1);
}

}  // namespace

CameraPose camera_keys_at(std::span<const CameraKey> keys, CameraInterpolation interpolation,
                          double t) {
  CameraPose pose;
  if (keys.empty()) return pose;
  size_t k = 0;
  while (k + 1 < keys.size() && keys[k + 1].t <= t) ++k;
  const CameraKey& a = keys[k];
  if (k + 1 == keys.size() || t <= a.t) {
    pose.position = a.position;
    pose.target = a.target;
    pose.fov_y_degrees = a.fov_y_degrees;
    return pose;
  }
  const CameraKey& b = keys[k + 1];
  const double h = b.t - a.t;
  const double u = std::clamp((t - a.t) / h, 0.0, 1.0);
  double v[7];
  if (interpolation == CameraInterpolation::Linear) {
    // As the original scene format: glm::mix in float.
    const float uf = float(u);
    for (int c = 0; c < 7; ++c)
      v[c] = double(glm::mix(float(channel(a, c)), float(channel(b, c)), uf));
  } else {
    // Cubic Hermite basis on [a.t, b.t].
    const double u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
                 h11 = u3 - u2;
    for (int c = 0; c < 7; ++c)
      v[c] = h00 * channel(a, c) + h10 * h * tangent(keys, k, c) + h01 * channel(b, c) +
             h11 * h * tangent(keys, k + 1, c);
  }
  pose.position = glm::vec3(float(v[0]), float(v[1]), float(v[2]));
  pose.target = glm::vec3(float(v[3]), float(v[4]), float(v[5]));
  pose.fov_y_degrees = float(v[6]);
  return pose;
}

FollowCamera::FollowCamera(const CameraFollowSpec& spec, glm::vec2 start)
    : spec_(spec), point_(start) {}

void FollowCamera::step(double dt, glm::vec2 character) {
  if (!(dt > 0.0)) return;
  // x'' = -2 w x' - w^2 (x - g): with e = x - g, e(t) = (e0 + (v0 + w e0) t) exp(-w t).
  const double w = 1.0 / double(spec_.smoothing);
  const glm::dvec2 g(character);
  const glm::dvec2 e0 = point_ - g;
  const glm::dvec2 c = velocity_ + w * e0;
  const double decay = std::exp(-w * dt);
  point_ = g + (e0 + c * dt) * decay;
  velocity_ = (c - w * (e0 + c * dt)) * decay;
}

CameraPose FollowCamera::pose() const {
  CameraPose p;
  const glm::vec3 ground(float(point_.x), 0.0f, float(point_.y));
  p.position = ground + spec_.offset;
  p.target = ground + glm::vec3(0.0f, spec_.target_height, 0.0f);
  p.fov_y_degrees = spec_.fov_y_degrees;
  return p;
}

}  // namespace crowdsynth
