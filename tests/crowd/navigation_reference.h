#pragma once
// The navigation dynamics of navigation.h by their plain definition, for the tests that check the
// optimized step against it (navigation_test.cpp, pair_kernel_test.cpp).
#include <algorithm>
#include <cmath>
#include <vector>

#include <glm/glm.hpp>

#include "crowd/navigation.h"

namespace crowdsynth::test {

// The scalar definition of navigation.h evaluated over all pairs (no grid, std::exp, pairs in
// index order): the optimized step (grid rows trimmed to the query disc, lane pair kernels,
// polynomial exp) must agree with it to float rounding.
inline std::vector<float> reference_rates(
    const NavigationParams& p, const std::vector<glm::vec2>& pos, const std::vector<float>& phi,
    const std::vector<glm::vec2>& vel, const std::vector<float>& goal, std::vector<float>& speed) {
  auto rep = [&](float s, float c, float d2, float sphi, float sd) {
    float delta = std::atan2(s, c);
    if (std::fabs(delta) > 3.0f * sphi) return 0.0f;
    if (std::fabs(delta) < p.tie_angle) {
      delta = p.tie_angle;
      s = std::sin(p.tie_angle);
    }
    return s * std::exp(-delta * delta / (2 * sphi * sphi) - d2 / (2 * sd * sd));
  };
  const size_t n = pos.size();
  std::vector<float> out(n);
  speed.assign(n, 1.0f);
  for (size_t i = 0; i < n; ++i) {
    const float fx = std::sin(phi[i]), fz = std::cos(phi[i]);
    float rate = p.goal_gain * std::sin(goal[i] - phi[i]), avoid = 0, predict = 0, front = 1e30f;
    for (size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const glm::vec2 d = pos[j] - pos[i];
      const float d2 = glm::dot(d, d), dist = std::sqrt(d2);
      if (dist < 3.0f * p.sigma_d) {
        const glm::vec2 u = d / dist;
        // The slow-down rule: (d - stop) / (d0 + T closing speed), closing >= 0.
        const float closing = std::max(0.0f, -glm::dot(u, vel[j] - vel[i]));
        if (fx * u.x + fz * u.y > std::cos(p.slow_angle))
          front = std::min(front, (dist - p.slow_stop) / (p.slow_distance + p.slow_time * closing));
        avoid += rep(fx * u.y - fz * u.x, fz * u.y + fx * u.x, d2, p.sigma_phi, p.sigma_d);
      }
      const glm::vec2 v = vel[j] - vel[i];
      const float vv = glm::dot(v, v);
      if (dist >= p.predict_radius || vv < p.predict_min_speed * p.predict_min_speed) continue;
      const float t = -glm::dot(d, v) / vv;
      if (!(t > 0.0f) || t > p.horizon) continue;
      const glm::vec2 r = d + v * t;
      const float dpc2 = glm::dot(r, r);
      if (dpc2 > 9.0f * p.predict_sigma_d * p.predict_sigma_d) continue;
      // An exact collision (closest approach within 1e-4 m): its direction is the current one.
      const glm::vec2 u = glm::normalize(dpc2 < 1e-8f ? d : r);
      const float w = std::min(1.0f, t / p.predict_ramp) *
                      std::min(1.0f, (std::sqrt(vv) - p.predict_min_speed) / p.predict_min_speed);
      predict += w * rep(fx * u.y - fz * u.x, fz * u.y + fx * u.x, dpc2, p.predict_sigma_phi,
                         p.predict_sigma_d);
    }
    rate += p.avoid_gain * avoid + p.predict_gain * predict;
    out[i] = std::clamp(rate, -p.max_turn_rate, p.max_turn_rate);
    speed[i] = std::clamp(front, 0.0f, 1.0f);
  }
  return out;
}

}  // namespace crowdsynth::test
