// The CPU count of a frame's triangles (app/drawn_triangles.h) against what the GPU pipeline drew:
// the view's characters per level must be the renderer's own counts (the same rule, the same
// bounds), and the shadow casters are cast one level coarser (never level 0).
#include <numeric>
#include <vector>

#include <gtest/gtest.h>

#include "anim/crowd_animation.h"
#include "anim/humanoid_mesh.h"
#include "anim/synergy_crowd.h"
#include "app/drawn_triangles.h"
#include "app/render_scene.h"
#include "io/model_file.h"
#include "render/gpu_crowd_pipeline.h"
#include "support/gpu/vk_test_context.h"

namespace crowdsynth {
namespace {

class DrawnTrianglesTest : public test::VkTest {};

TEST_F(DrawnTrianglesTest, ViewCountsMatchTheRenderersAndShadowsAreCoarser) {
  const SynergyModel model = decode_model(default_model_bytes(), "embedded default model");
  const SkinnedMesh mesh = make_humanoid_mesh(model.skeleton);
  std::vector<int> styles(model.styles.size());
  std::iota(styles.begin(), styles.end(), 0);
  const CrowdStart start = crowd_start(model, synergy_grid(model, 400, styles, 7));
  GpuCrowdPipeline p(ctx(), model, mesh, start.controls, start.blends, start.phase, start.tints,
                     {640, 720, 1, {}});
  // 720 lines and close enough that the nearest characters are drawn at level 0 (160 px tall
  // within about 11 m; the bench looks from 40 m).
  const Camera camera = orbit_camera({0.0f, 0.9f, 0.0f}, 12.0f, 145.0f, 20.0f);
  const SceneLook look;
  for (int64_t f = 0; f < 3; ++f) p.frame(f, 1.0 / 60.0, camera, look);
  p.finish();

  const DrawnTriangles d = drawn_triangles(ctx(), p, camera, look);
  const auto gpu = p.last_lod_counts();
  EXPECT_EQ(d.view_lods, gpu);
  EXPECT_GT(d.view_lods[0], 0u);
  const auto tris = p.renderer().lod_triangles();
  EXPECT_DOUBLE_EQ(d.view,
                   double(gpu[0]) * tris[0] + double(gpu[1]) * tris[1] + double(gpu[2]) * tris[2]);
  EXPECT_EQ(d.shadow_lods[0], 0u);
  EXPECT_GE(d.shadow_lods[1], d.view_lods[0]);  // every level-0 figure of the view casts at level 1
  EXPECT_GT(d.shadow, 0.0);

  SceneLook unlit;
  unlit.shadows = false;
  EXPECT_EQ(drawn_triangles(ctx(), p, camera, unlit).shadow, 0.0);
}

}  // namespace
}  // namespace crowdsynth
