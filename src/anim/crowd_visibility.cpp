#include "anim/crowd_visibility.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace crowdsynth {

std::array<glm::vec4, 6> frustum_planes(const glm::mat4& m) {
  auto row = [&](int i) { return glm::vec4(m[0][i], m[1][i], m[2][i], m[3][i]); };
  const glm::vec4 r0 = row(0), r1 = row(1), r2 = row(2), r3 = row(3);
  std::array<glm::vec4, 6> p = {r3 + r0, r3 - r0, r3 + r1, r3 - r1, r2, r3 - r2};
  for (glm::vec4& q : p) q /= glm::length(glm::vec3(q));
  return p;
}

VisibilityRule visibility_rule(const glm::mat4& view_proj, const glm::vec3& camera, const glm::mat4& projection,
                               float viewport_height) {
  VisibilityRule r;
  r.planes = frustum_planes(view_proj);
  r.camera = camera;
  r.pixels_per_metre = std::abs(projection[1][1]) * viewport_height * 0.5f;
  return r;
}

Visibility classify_character(const VisibilityRule& rule, const glm::vec3& centre) {
  Visibility v;
  float inside = 1e30f;
  for (const glm::vec4& p : rule.planes) {
    const float d = glm::dot(glm::vec3(p), centre) + p.w + rule.radius;
    if (d < 0.0f) {
      v.margin = -d;
      return v;
    }
    inside = std::min(inside, d);
  }
  const float height_px = rule.character_height * rule.pixels_per_metre / std::max(glm::distance(rule.camera, centre), 1e-3f);
  v.lod = height_px >= rule.lod0_px ? 0 : (height_px >= rule.lod1_px ? 1 : (height_px >= rule.lod2_px ? 2 : 3));
  v.margin = std::min({inside, std::abs(height_px - rule.lod0_px), std::abs(height_px - rule.lod1_px),
                       std::abs(height_px - rule.lod2_px)});
  return v;
}

VisibilityRule shadow_caster_rule(const VisibilityRule& rule, const std::array<glm::vec4, 6>& planes) {
  VisibilityRule sun = rule;
  sun.planes = planes;
  sun.lod0_px = std::numeric_limits<float>::infinity();
  sun.lod1_px = rule.lod0_px;
  sun.lod2_px = rule.lod1_px;
  return sun;
}

}  // namespace crowdsynth
