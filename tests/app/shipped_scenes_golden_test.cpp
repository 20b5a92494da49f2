// Every scene shipped in assets/scenes/ drawn through the path `render --scene` takes (the crowd
// simulation driving the GPU animation, culling, LOD, sun and contact shadows) at a
// representative time, 384 x 216, 4x MSAA, against tests/golden/shipped_<scene>.png. What each
// golden shows (looked at when it was made):
//   default (10 s): the plaza seen from the south, the marching block in step on the left,
//     walkers crossing and the dancers' ring on the right, shadows falling towards the camera;
//   crossing (12 s): two groups of 100 meeting head-on in the middle, lanes forming;
//   emotions (15 s): two dozen walkers in a loop, their angry / elated styles changing;
//   folk-dance (10 s): the ring of twenty dancers in step around its centre;
//   following (6 s): the chain of eight behind its leader and the squad of seven beside it;
//   march (10 s): the 1,000-character block in step, the near rows at full detail;
//   stadium (8 s): all 10,000 walkers, four exit streams and two groups of late fans around the
//     empty centre, readable to the far side (the fog follows the camera's distance).
// The knights scene has its own golden (scene_characters_golden_test). The stadium frame takes
// 480 simulation steps of 10,000 characters: it runs in the Release pass only
// (tests/CMakeLists.txt).
#include <gtest/gtest.h>

#include <string>

#include "app/scene_run.h"
#include "render/offscreen_renderer.h"
#include "support/gpu/golden.h"
#include "support/gpu/vk_test_context.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

struct ShippedScene {
  const char* name;
  double t;
};

class ShippedScenesGolden : public test::VkTest,
                            public ::testing::WithParamInterface<ShippedScene> {};

TEST_P(ShippedScenesGolden, FrameMatchesItsGolden) {
  const ShippedScene scene = GetParam();
  const std::string path =
      (test::source_dir() / "assets" / "scenes" / (std::string(scene.name) + ".json")).string();
  RenderScene s = make_gpu_scene_render(ctx(), path, "", 0);
  const uint32_t width = 384, height = 216;
  OffscreenRenderer r(ctx(), s.mesh, s.joint_count, {width, height, 4, 1});
  s.advance(scene.t);
  r.begin_frame(0);
  s.submit(r, scene.t);
  std::vector<FinishedFrame> frames = r.finish();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(test::matches_golden(std::string("shipped_") + scene.name, frames[0].rgba, int(width),
                                   int(height)));
}

std::string scene_name(const ::testing::TestParamInfo<ShippedScene>& info) {
  std::string n = info.param.name;
  for (char& c : n)
    if (c == '-') c = '_';
  return n;
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, ShippedScenesGolden,
    ::testing::Values(ShippedScene{"default", 10.0}, ShippedScene{"crossing", 12.0},
                      ShippedScene{"emotions", 15.0}, ShippedScene{"folk-dance", 10.0},
                      ShippedScene{"following", 6.0}, ShippedScene{"march", 10.0},
                      ShippedScene{"stadium", 8.0}),
    scene_name);

}  // namespace
}  // namespace crowdsynth
