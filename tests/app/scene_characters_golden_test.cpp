// A scene file with glTF characters drawn through the path `render --scene` takes
// (make_gpu_scene_render: scene groups wearing "character": "knight", retargeted bodies, their
// texture, size variety, GPU animation, culling and LOD): assets/scenes/knights.json (5 Knights in
// a line, 12 procedural walkers behind them) at t = 2 s, 320 x 180. Golden:
// tests/golden/scene_knights.png: seen from the front right and above, the row of five small
// textured Knights (about 40 px: coarse levels; grey-blue steel with skin-coloured visor and a
// brown belt, no foreign colours) in front of the grid of twelve tinted humanoids (green, red,
// blue tops), shadows falling towards the camera, fog at the horizon.
// Needs ../shared/mocap (the Knight's glTF); skipped without it.
#include <gtest/gtest.h>

#include "app/scene_run.h"
#include "render/offscreen_renderer.h"
#include "support/gpu/golden.h"
#include "support/gpu/vk_test_context.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

class SceneCharactersGolden : public test::VkTest {};

TEST_F(SceneCharactersGolden, KnightsSceneFrame) {
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  const std::string path = (test::source_dir() / "assets" / "scenes" / "knights.json").string();
  RenderScene s = make_gpu_scene_render(ctx(), path, "", 0);
  const uint32_t width = 320, height = 180;
  OffscreenRenderer r(ctx(), s.mesh, s.joint_count, {width, height, 4, 1});
  const double t = 2.0;
  s.advance(t);
  r.begin_frame(0);
  s.submit(r, t);
  std::vector<FinishedFrame> frames = r.finish();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(test::matches_golden("scene_knights", frames[0].rgba, int(width), int(height)));
}

}  // namespace
}  // namespace crowdsynth
