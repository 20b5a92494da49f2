// A scene's smooth camera path as `render --scene` draws it (app/scene_run.h, GPU animation,
// culling and LOD): tests/data/farm_smooth_keys.json at t = 2.2 s, between its second and third
// key, where the smooth path and the keys' straight line are more than 0.2 m apart (checked), so
// the golden pins which of the two is drawn. Golden: tests/golden/scene_smooth_camera.png.
// Next to it a follow camera (tests/data/farm_follow.json: six walkers in two rows of three, the
// camera trailing walker 4 at offset (3.5, 2.5, -5) with smoothing 0.6) at t = 3 s. Golden:
// tests/golden/scene_follow_camera.png: the six walkers (white, blue, magenta, green, violet and
// red tops) seen from behind and above, walking away, in the left half of the frame, with
// their shadows to the left on the gridded ground and fog at the horizon.
#include <gtest/gtest.h>

#include "app/scene_run.h"
#include "crowd/scene.h"
#include "render/offscreen_renderer.h"
#include "support/gpu/golden.h"
#include "support/gpu/vk_test_context.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

class SceneCameraGolden : public test::VkTest {
 protected:
  // Frame t of `scene` at width x height, 4x MSAA, as `render --scene` draws it.
  std::vector<uint8_t> frame_at(const std::string& scene, double t, uint32_t width, uint32_t height) {
    RenderScene s = make_gpu_scene_render(ctx(), scene, "", 0);
    OffscreenRenderer r(ctx(), s.mesh, s.joint_count, {width, height, 4, 1});
    s.advance(t);
    r.begin_frame(0);
    s.submit(r, t);
    std::vector<FinishedFrame> frames = r.finish();
    EXPECT_EQ(frames.size(), 1u);
    return frames.empty() ? std::vector<uint8_t>() : std::move(frames[0].rgba);
  }
};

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

  EXPECT_TRUE(test::matches_golden("scene_smooth_camera", frame_at(path, t, 320, 180), 320, 180));
}

TEST_F(SceneCameraGolden, FollowCameraFrame) {
  const std::string path = (test::source_dir() / "tests" / "data" / "farm_follow.json").string();
  const Scene scene = load_scene_or_default(path, load_model_or_default(""));
  ASSERT_TRUE(scene.camera.follow);
  EXPECT_TRUE(test::matches_golden("scene_follow_camera", frame_at(path, 3.0, 320, 180), 320, 180));
}

}  // namespace
}  // namespace crowdsynth
