// The sun's shadow projection (render/sun_shadow.h): it covers everything the camera sees of the
// ground layer up to the shadow distance, casters above those points land on the map too, a
// moving camera moves it by whole texels only, and its planes enclose what it maps.
#include <cmath>

#include <gtest/gtest.h>

#include "render/sun_shadow.h"

namespace crowdsynth {
namespace {

const glm::vec3 kSun = glm::normalize(glm::vec3(-0.45f, 0.8f, -0.35f));

glm::vec3 light_ndc(const SunShadow& s, glm::vec3 p) {
  const glm::vec4 c = s.view_proj * glm::vec4(p, 1.0f);
  return glm::vec3(c) / c.w;
}

// Points of the ground layer the camera sees (a grid of pixels, rays hitting y = 0 and y = 2).
template <typename F>
void for_visible_ground(const Camera& cam, float aspect, float max_distance, F&& f) {
  const glm::mat4 inv = glm::inverse(cam.view_projection(aspect));
  for (int py = 0; py <= 40; ++py)
    for (int px = 0; px <= 40; ++px) {
      const glm::vec2 ndc(px / 20.0f - 1.0f, py / 20.0f - 1.0f);
      glm::vec4 a = inv * glm::vec4(ndc, 0.0f, 1.0f), b = inv * glm::vec4(ndc, 1.0f, 1.0f);
      const glm::vec3 o = glm::vec3(a) / a.w, d = glm::normalize(glm::vec3(b) / b.w - o);
      for (float h : {0.0f, 2.0f}) {
        if (std::abs(d.y) < 1e-6f) continue;
        const float t = (h - o.y) / d.y;
        if (t <= 0.0f || t > max_distance * 0.999f) continue;
        f(o + t * d);
      }
    }
}

TEST(SunShadow, CoversTheVisibleGroundAndItsCasters) {
  for (float elevation : {8.0f, 20.0f, 45.0f, 80.0f}) {
    const Camera cam = orbit_camera({3.0f, 0.9f, -2.0f}, 30.0f, 145.0f, elevation);
    const SunShadow s = fit_sun_shadow(cam, 16.0f / 9.0f, kSun, 100.0f, 2048);
    int checked = 0;
    for_visible_ground(cam, 16.0f / 9.0f, 100.0f, [&](glm::vec3 p) {
      for (float up : {0.0f, 1.0f, 2.2f}) {
        const glm::vec3 q =
            light_ndc(s, p + kSun * (up / kSun.y));  // a caster point above p, towards the sun
        EXPECT_LE(std::abs(q.x), 1.0f) << "elevation " << elevation;
        EXPECT_LE(std::abs(q.y), 1.0f) << "elevation " << elevation;
        EXPECT_GE(q.z, 0.0f) << "elevation " << elevation;
        EXPECT_LE(q.z, 1.0f) << "elevation " << elevation;
        for (const glm::vec4& plane : s.planes)
          EXPECT_GE(glm::dot(glm::vec3(plane), p) + plane.w, -1e-3f);
      }
      ++checked;
    });
    EXPECT_GT(checked, 200) << "elevation " << elevation;
    EXPECT_GT(s.texel_metres, 0.0f);
    EXPECT_LT(s.texel_metres, 0.1f) << "a 2048 map over at most ~200 m";
  }
}

TEST(SunShadow, MovingTheCameraMovesTheMapByWholeTexels) {
  Camera cam = orbit_camera({0.0f, 0.9f, 0.0f}, 20.0f, 145.0f, 25.0f);
  const SunShadow a = fit_sun_shadow(cam, 16.0f / 9.0f, kSun, 60.0f, 2048);
  cam.position += glm::vec3(0.37f, 0.0f, 0.21f);
  cam.target += glm::vec3(0.37f, 0.0f, 0.21f);
  const SunShadow b = fit_sun_shadow(cam, 16.0f / 9.0f, kSun, 60.0f, 2048);
  ASSERT_FLOAT_EQ(a.texel_metres, b.texel_metres) << "a translated camera keeps the map's size";
  // A fixed world point moves on the map by a whole number of texels.
  const glm::vec3 p(1.0f, 0.0f, 2.0f);
  const glm::vec2 shift =
      (glm::vec2(light_ndc(b, p)) - glm::vec2(light_ndc(a, p))) * 0.5f * 2048.0f;
  EXPECT_NEAR(shift.x, std::round(shift.x), 1e-2f);
  EXPECT_NEAR(shift.y, std::round(shift.y), 1e-2f);
  EXPECT_GT(std::abs(shift.x) + std::abs(shift.y), 1.0f) << "the map followed the camera";
}

TEST(SunShadow, SunBelowTheHorizonIsRejected) {
  const Camera cam;
  EXPECT_THROW(fit_sun_shadow(cam, 1.0f, glm::vec3(1.0f, -0.2f, 0.0f), 50.0f, 1024),
               std::invalid_argument);
  EXPECT_THROW(fit_sun_shadow(cam, 1.0f, glm::vec3(1.0f, 0.0f, 0.0f), 50.0f, 1024),
               std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth
