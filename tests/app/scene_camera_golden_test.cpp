// A scene's smooth camera path as `render --scene` draws it (app/scene_run.h, GPU animation,
// culling and LOD): tests/data/farm_smooth_keys.json at t = 2.2 s, between its second and third
// key, where the smooth path and the keys' straight line are more than 0.2 m apart (checked), so
// the golden pins which of the two is drawn. Golden: tests/golden/scene_smooth_camera.png.
#include <gtest/gtest.h>

#include "app/scene_run.h"
#include "crowd/scene.h"
#include "render/offscreen_renderer.h"
#include "support/gpu/golden.h"
#include "support/gpu/vk_test_context.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

class SceneCameraGolden : public test::VkTest {};

TEST_F(SceneCameraGolden, SmoothKeyedCameraFrame) {
  const std::string path =
      (test::source_dir() / "tests" / "data" / "farm_smooth_keys.json").string();
  const SynergyModel model = load_model_or_default("");
  const Scene scene = load_scene_or_default(path, model);
  ASSERT_EQ(scene.camera.interpolation, CameraInterpolation::Smooth);
  const double t = 2.2;
  const CameraPose smooth = camera_keys_at(scene.camera.keys, CameraInterpolation::Smooth, t);
  const CameraPose linear = camera_keys_at(scene.camera.keys, CameraInterpolation::Linear, t);
  ASSERT_GT(glm::length(smooth.position - linear.position), 0.2f)
      << "the frame must tell the paths apart";

  RenderScene s = make_gpu_scene_render(ctx(), path, "", 0);
  const uint32_t width = 320, height = 180;
  OffscreenRenderer r(ctx(), s.mesh, s.joint_count, {width, height, 4, 1});
  s.advance(t);
  r.begin_frame(0);
  s.submit(r, t);
  std::vector<FinishedFrame> frames = r.finish();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(test::matches_golden("scene_smooth_camera", frames[0].rgba, int(width), int(height)));
}

}  // namespace
}  // namespace crowdsynth
