#include "render/sun_shadow.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "anim/crowd_visibility.h"

namespace crowdsynth {
namespace {

// Clips segment a-b to the slab lo <= y <= hi; appends the clipped endpoints.
void clip_to_slab(glm::vec3 a, glm::vec3 b, float lo, float hi, std::vector<glm::vec3>& out) {
  float t0 = 0.0f, t1 = 1.0f;
  const float dy = b.y - a.y;
  if (std::abs(dy) < 1e-9f) {
    if (a.y < lo || a.y > hi) return;
  } else {
    float ta = (lo - a.y) / dy, tb = (hi - a.y) / dy;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return;
  }
  out.push_back(a + t0 * (b - a));
  out.push_back(a + t1 * (b - a));
}

}  // namespace

SunShadow fit_sun_shadow(const Camera& camera, float aspect, glm::vec3 sun_direction,
                         float max_distance, uint32_t map_size) {
  const glm::vec3 sun = glm::normalize(sun_direction);
  if (!(sun.y > 0.05f))
    throw std::invalid_argument("the sun must be above the horizon for its shadow map");
  // The camera frustum cut at max_distance: 8 corners, 12 edges.
  const float far = sun_shadow_distance(camera, max_distance);
  const glm::mat4 inv = glm::inverse(
      glm::perspective(glm::radians(camera.fov_y_degrees), aspect, camera.near_plane, far) *
      camera.view());
  glm::vec3 corner[8];
  for (int i = 0; i < 8; ++i) {
    const glm::vec4 p =
        inv * glm::vec4(i & 1 ? 1.0f : -1.0f, i & 2 ? 1.0f : -1.0f, i & 4 ? 1.0f : 0.0f, 1.0f);
    corner[i] = glm::vec3(p) / p.w;
  }
  static const int edges[12][2] = {{0, 1}, {2, 3}, {4, 5}, {6, 7}, {0, 2}, {1, 3},
                                   {4, 6}, {5, 7}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
  // Vertices of frustum ∩ {0 <= y <= caster height}: the edges clipped to the slab.
  std::vector<glm::vec3> points;
  for (const auto& e : edges)
    clip_to_slab(corner[e[0]], corner[e[1]], 0.0f, kShadowCasterHeight, points);
  if (points.empty())
    points.push_back(glm::vec3(camera.target.x, 0.0f, camera.target.z));  // ground not in view

  // Light space: looking down the sun direction; "up" any axis not parallel to it.
  const glm::vec3 up = std::abs(sun.y) > 0.99f ? glm::vec3(0, 0, 1) : glm::vec3(0, 1, 0);
  const glm::mat4 view = glm::lookAt(glm::vec3(0.0f), -sun, up);
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const glm::vec3& p : points) {
    const glm::vec3 q = glm::vec3(view * glm::vec4(p, 1.0f));
    lo = glm::min(lo, q);
    hi = glm::max(hi, q);
  }
  // Square, its side rounded up to whole metres, corner snapped to the texel grid: a moving
  // camera moves the box by whole texels and a rotating one rarely changes its size.
  const float side = std::ceil(std::max({hi.x - lo.x, hi.y - lo.y, 1.0f}) + 1.0f);
  const float texel = side / float(map_size);
  glm::vec2 centre = 0.5f * (glm::vec2(lo) + glm::vec2(hi));
  glm::vec2 min_xy = glm::floor((centre - 0.5f * side) / texel) * texel;
  // Depth: the receivers' range, extended towards the sun past the tallest caster.
  const float towards_sun = kShadowCasterHeight / sun.y + 1.0f;
  const float z_near = -hi.z - towards_sun, z_far = -lo.z + 1.0f;  // view looks down -z
  const glm::mat4 proj =
      glm::ortho(min_xy.x, min_xy.x + side, min_xy.y, min_xy.y + side, z_near, z_far);
  SunShadow s;
  s.view_proj = proj * view;
  s.planes = frustum_planes(s.view_proj);
  s.texel_metres = texel;
  s.max_distance = far;
  return s;
}

}  // namespace crowdsynth
