// The viewer's camera controls and picking against ground truth: the orbit reproduces the camera
// it starts from, the ray through the screen centre hits the orbit target, a projected point is
// on the ray through its pixel, and orbit/zoom/pan keep what they should.
#include <cmath>

#include <gtest/gtest.h>

#include "render/camera_controller.h"

namespace crowdsynth {
namespace {

void expect_near(glm::vec3 a, glm::vec3 b, float eps, const char* what) {
  EXPECT_NEAR(a.x, b.x, eps) << what;
  EXPECT_NEAR(a.y, b.y, eps) << what;
  EXPECT_NEAR(a.z, b.z, eps) << what;
}

Camera scene_camera() {  // the default scene's first camera key
  Camera c;
  c.position = glm::vec3(-2.0f, 14.0f, -24.0f);
  c.target = glm::vec3(0.0f, 0.0f, 5.0f);
  return c;
}

TEST(CameraController, ReproducesTheStartCamera) {
  for (const Camera& start : {scene_camera(), orbit_camera(glm::vec3(3, 0, -2), 12.0f, 130.0f, 25.0f)}) {
    const Camera c = CameraController(start).camera();
    expect_near(c.position, start.position, 1e-4f, "position");
    expect_near(c.target, start.target, 0.0f, "target");
    EXPECT_EQ(c.fov_y_degrees, start.fov_y_degrees);
    EXPECT_EQ(c.near_plane, start.near_plane);
  }
  const CameraController o(orbit_camera(glm::vec3(0.0f), 10.0f, 45.0f, 30.0f));
  EXPECT_NEAR(o.azimuth_degrees(), 45.0f, 1e-4f);
  EXPECT_NEAR(o.elevation_degrees(), 30.0f, 1e-4f);
  EXPECT_NEAR(o.distance(), 10.0f, 1e-5f);
}

TEST(CameraController, CentreRayHitsTheOrbitTarget) {
  CameraController control(scene_camera());
  for (int k = 0; k < 3; ++k) {
    const Camera c = control.camera();
    const std::optional<glm::vec2> hit = ground_hit(pick_ray(c, 640.0f, 360.0f, 1280.0f, 720.0f));
    ASSERT_TRUE(hit.has_value());
    EXPECT_NEAR(hit->x, control.target().x, 1e-3f);
    EXPECT_NEAR(hit->y, control.target().z, 1e-3f);
    control.orbit(90.0f, -20.0f);
    control.pan(40.0f, -25.0f, 720.0f);
    control.zoom(2.0f);
  }
}

TEST(CameraController, ProjectedPointLiesOnItsPixelRay) {
  const Camera c = scene_camera();
  const float w = 960.0f, h = 540.0f;
  for (glm::vec3 p : {glm::vec3(4.0f, 0.0f, 9.0f), glm::vec3(-7.5f, 1.7f, 2.0f), glm::vec3(1.0f, 0.0f, 20.0f)}) {
    const glm::vec4 clip = c.view_projection(w / h) * glm::vec4(p, 1.0f);
    const glm::vec2 ndc = glm::vec2(clip) / clip.w;
    const float x = (ndc.x + 1.0f) * 0.5f * w, y = (ndc.y + 1.0f) * 0.5f * h;
    const Ray r = pick_ray(c, x, y, w, h);
    const glm::vec3 to = p - r.origin;
    const float along = glm::dot(to, r.direction);
    EXPECT_GT(along, 0.0f);
    EXPECT_LT(glm::length(to - along * r.direction), 1e-3f * glm::length(to));
    if (p.y == 0.0f) {  // a ground point: picking gives it back
      const std::optional<glm::vec2> hit = ground_hit(r);
      ASSERT_TRUE(hit.has_value());
      EXPECT_NEAR(hit->x, p.x, 2e-3f);
      EXPECT_NEAR(hit->y, p.z, 2e-3f);
    }
  }
  // A pixel below the screen centre is nearer the camera on the ground (y grows downwards).
  const glm::vec2 centre = *ground_hit(pick_ray(c, w / 2, h / 2, w, h));
  const glm::vec2 lower = *ground_hit(pick_ray(c, w / 2, h * 0.75f, w, h));
  EXPECT_LT(glm::distance(lower, glm::vec2(c.position.x, c.position.z)),
            glm::distance(centre, glm::vec2(c.position.x, c.position.z)));
}

TEST(CameraController, SkyAndParallelRaysMissTheGround) {
  // 8 degrees above the ground with a 40-degree field of view: the top edge looks 12 degrees up.
  const Camera c = orbit_camera(glm::vec3(0.0f), 20.0f, 0.0f, 8.0f);
  EXPECT_FALSE(ground_hit(pick_ray(c, 640.0f, 0.0f, 1280.0f, 720.0f)).has_value());  // top edge: sky
  EXPECT_TRUE(ground_hit(pick_ray(c, 640.0f, 720.0f, 1280.0f, 720.0f)).has_value());  // bottom edge: ground
  EXPECT_FALSE(ground_hit(Ray{glm::vec3(0, 1, 0), glm::vec3(1, 0, 0)}).has_value());
  EXPECT_FALSE(ground_hit(Ray{glm::vec3(0, 1, 0), glm::vec3(0, 1, 0)}).has_value());
}

TEST(CameraController, ZoomKeepsTargetAndDirection) {
  CameraController control(scene_camera());
  const Camera before = control.camera();
  control.zoom(3.0f);
  const Camera after = control.camera();
  expect_near(after.target, before.target, 0.0f, "target");
  EXPECT_NEAR(control.distance(), glm::length(before.position - before.target) * std::pow(0.85f, 3.0f), 1e-4f);
  expect_near(glm::normalize(after.position - after.target), glm::normalize(before.position - before.target), 1e-5f,
              "direction");
  control.zoom(-1000.0f);
  EXPECT_EQ(control.distance(), CameraController::kMaxDistance);
  control.zoom(1000.0f);
  EXPECT_EQ(control.distance(), CameraController::kMinDistance);
}

TEST(CameraController, OrbitKeepsTargetAndDistanceAndClampsElevation) {
  CameraController control(scene_camera());
  const float d = control.distance();
  control.orbit(300.0f, 0.0f);  // 90 degrees around
  EXPECT_NEAR(control.distance(), d, 1e-5f);
  EXPECT_NEAR(glm::length(control.camera().position - control.target()), d, 1e-3f);
  expect_near(control.target(), scene_camera().target, 0.0f, "target");
  control.orbit(0.0f, 10000.0f);
  EXPECT_EQ(control.elevation_degrees(), CameraController::kMaxElevation);
  control.orbit(0.0f, -10000.0f);
  EXPECT_EQ(control.elevation_degrees(), CameraController::kMinElevation);
  EXPECT_GT(control.camera().position.y, control.target().y);
}

TEST(CameraController, PanMovesTheTargetWithTheGround) {
  const Camera start = orbit_camera(glm::vec3(0.0f), 20.0f, 0.0f, 40.0f);  // looking along +Z
  CameraController control(start);
  const float metres_per_pixel = 2.0f * 20.0f * std::tan(glm::radians(20.0f)) / 500.0f;
  // Screen right is -X here; dragging right moves the target left (+X), the scene follows.
  control.pan(100.0f, 0.0f, 500.0f);
  expect_near(control.target(), glm::vec3(100.0f * metres_per_pixel, 0.0f, 0.0f), 1e-4f, "after right drag");
  // The point under the centre moved right on screen: a ground point at the old target now
  // projects right of centre.
  const Camera c = control.camera();
  const glm::vec4 clip = c.view_projection(1.0f) * glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  EXPECT_GT(clip.x / clip.w, 0.0f);
  control.pan(0.0f, 50.0f, 500.0f);  // down: the target moves away from the camera (+Z)
  EXPECT_NEAR(control.target().z, 50.0f * metres_per_pixel, 1e-4f);
  EXPECT_EQ(control.target().y, 0.0f);
  EXPECT_NEAR(control.distance(), 20.0f, 1e-5f);
  EXPECT_NEAR(control.elevation_degrees(), 40.0f, 1e-4f);
}

}  // namespace
}  // namespace crowdsynth
