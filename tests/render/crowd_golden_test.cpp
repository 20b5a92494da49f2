// Golden images of the foundation's renderer: grid crowds of procedural humanoids playing back
// real mocap (skipped without ../shared/mocap), a synthetic clip that needs no data, the default
// model's crowd and foot-level close-ups of its walkers.
// Look at tests/golden/*.png when they change: figures must be recognisably human, lit, standing
// on the gridded ground, mid-stride, each casting one soft sun shadow to the lower right (no
// contact discs on this CPU-animated path, no speckled acne).
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "anim/clip_playback.h"
#include "anim/humanoid_mesh.h"
#include "anim/playback_crowd.h"
#include "anim/synergy_crowd.h"
#include "io/model_file.h"
#include "io/bvh.h"
#include "io/bvh_playback.h"
#include "render/offscreen_renderer.h"
#include "support/gpu/golden.h"
#include "support/gpu/vk_test_context.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

using test::VkTest;

struct Shot {
  int count = 9;
  double time = 1.0;
  uint32_t width = 640, height = 360, samples = 4;
  float distance = 0.0f;   // 0: scaled to the crowd
  float azimuth = 145.0f, elevation = 20.0f;
};

std::vector<uint8_t> render_shot(vk::Context& ctx, const ClipPoses& clip, const Shot& shot) {
  SkinnedMesh mesh = make_humanoid_mesh(clip.skeleton);
  PlaybackCrowdDesc desc;
  desc.count = shot.count;
  desc.seed = 3;
  PlaybackCrowd crowd(clip, mesh, desc);
  OffscreenRenderer r(ctx, mesh, clip.skeleton.joint_count(),
                      {shot.width, shot.height, shot.samples, uint32_t(shot.count)});
  crowd.write_instances(r.crowd().instances(0));
  EXPECT_FALSE(r.begin_frame(0).has_value());
  glm::vec3 c = crowd.evaluate(shot.time, r.crowd().skin_matrices(0));
  float extent = std::sqrt(float(shot.count)) * 1.85f;
  float distance = shot.distance > 0 ? shot.distance : std::max(6.0f, 1.6f * extent + 4.0f);
  r.submit_frame(orbit_camera({c.x, 0.9f, c.z}, distance, shot.azimuth, shot.elevation), SceneLook{},
                 uint32_t(shot.count));
  std::vector<FinishedFrame> frames = r.finish();
  EXPECT_EQ(frames.size(), 1u);
  return std::move(frames.at(0).rgba);
}

// tests/data/synthetic_walk.bvh: a two-frame clip written for the tests (a CMU-16 style
// 19-joint skeleton in cm, left leg forward, arms swinging opposite), so one golden and the CLI
// smoke tests need no external data.
ClipPoses synthetic_clip() {
  return clip_poses_from_bvh(load_bvh(test::source_dir() / "tests" / "data" / "synthetic_walk.bvh"));
}

TEST_F(VkTest, SyntheticClipGolden) {
  ClipPoses clip = synthetic_clip();
  Shot shot;
  shot.count = 1;
  shot.time = 0.25;
  shot.width = 480;
  shot.height = 480;
  shot.distance = 4.0f;
  shot.azimuth = 120.0f;
  shot.elevation = 10.0f;
  std::vector<uint8_t> px = render_shot(ctx(), clip, shot);
  EXPECT_TRUE(test::matches_golden("synthetic_pose", px, shot.width, shot.height));
}

TEST_F(VkTest, RenderingIsDeterministic) {
  ClipPoses clip = synthetic_clip();
  Shot shot;
  shot.count = 4;
  shot.width = 256;
  shot.height = 144;
  EXPECT_EQ(render_shot(ctx(), clip, shot), render_shot(ctx(), clip, shot));
}

TEST_F(VkTest, Cmu16WalkCrowdGolden) {
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  ClipPoses clip = clip_poses_from_bvh(
      load_bvh(mocap / "lasagnaphil-gengine_cmu16-retargeted-30fps" / "16_15_walk.bvh"));
  Shot shot;
  shot.count = 25;
  std::vector<uint8_t> px = render_shot(ctx(), clip, shot);
  EXPECT_TRUE(test::matches_golden("crowd_cmu16_walk", px, shot.width, shot.height));
}

TEST_F(VkTest, StyleWalkCrowdGolden) {
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  ClipPoses clip = clip_poses_from_bvh(load_bvh(mocap / "buttercutter-RSMT_100STYLE" / "elated_reference.bvh"));
  Shot shot;
  shot.count = 9;
  shot.time = 2.0;
  std::vector<uint8_t> px = render_shot(ctx(), clip, shot);
  EXPECT_TRUE(test::matches_golden("crowd_100style_elated", px, shot.width, shot.height));
}

TEST_F(VkTest, CgspeedSkeletonGolden) {
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  ClipPoses clip = clip_poses_from_bvh(load_bvh(mocap / "amireskandariii-motionedit" / "16_11.bvh"));
  Shot shot;
  shot.count = 4;
  shot.time = 1.5;
  std::vector<uint8_t> px = render_shot(ctx(), clip, shot);
  EXPECT_TRUE(test::matches_golden("crowd_cgspeed_16_11", px, shot.width, shot.height));
}

// The default crowd of the main job: walkers of every style of the committed default model
// (assets/default_model.csm), so this golden needs no external data.
TEST_F(VkTest, ModelCrowdGolden) {
  const SynergyModel model = load_model(test::source_dir() / "assets" / "default_model.csm");
  SkinnedMesh mesh = make_humanoid_mesh(model.skeleton);
  std::vector<int> styles;
  for (size_t s = 0; s < model.styles.size(); ++s) styles.push_back(int(s));
  const int count = 30;
  SynergyCrowd crowd(model, mesh, synergy_grid(model, count, styles, 11));
  OffscreenRenderer r(ctx(), mesh, model.skeleton.joint_count(), {640, 360, 4, uint32_t(count)});
  crowd.write_instances(r.crowd().instances(0));
  r.begin_frame(0);
  glm::vec3 c = crowd.evaluate(1.3, r.crowd().skin_matrices(0));
  r.submit_frame(orbit_camera({c.x, 0.9f, c.z}, 16.0f, 145.0f, 20.0f), SceneLook{}, uint32_t(count));
  std::vector<FinishedFrame> frames = r.finish();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_TRUE(test::matches_golden("crowd_default_model", frames[0].rgba, 640, 360));
}

// Foot-level close-ups of one synthesized walker (the default model, the CPU crowd): one CMU and
// one 100STYLE style, side on, the camera 12 cm above the ground, at a moment with one foot
// planted and the other swinging. Look for: the planted shoe's sole flat on the ground, neither
// cut by it nor floating (its shadow touching the sole), the swinging shoe clear of the ground.
std::vector<uint8_t> foot_closeup(vk::Context& ctx, const char* style, double time) {
  const SynergyModel model = load_model(test::source_dir() / "assets" / "default_model.csm");
  SkinnedMesh mesh = make_humanoid_mesh(model.skeleton);
  int index = -1;
  for (size_t s = 0; s < model.styles.size(); ++s)
    if (model.styles[s].name == style) index = int(s);
  EXPECT_GE(index, 0) << style;
  SynergyCrowd crowd(model, mesh, synergy_grid(model, 1, {index}, 5));
  OffscreenRenderer r(ctx, mesh, model.skeleton.joint_count(), {480, 270, 4, 1u});
  crowd.write_instances(r.crowd().instances(0));
  r.begin_frame(0);
  const glm::vec3 c = crowd.evaluate(time, r.crowd().skin_matrices(0));
  r.submit_frame(orbit_camera({c.x, 0.12f, c.z}, 1.9f, 90.0f, 2.0f), SceneLook{}, 1u);
  std::vector<FinishedFrame> frames = r.finish();
  EXPECT_EQ(frames.size(), 1u);
  return std::move(frames.at(0).rgba);
}

TEST_F(VkTest, FootCloseupCmuStyleGolden) {
  EXPECT_TRUE(test::matches_golden("feet_closeup_straight", foot_closeup(ctx(), "straight", 1.7), 480, 270));
}

TEST_F(VkTest, FootCloseupStyle100Golden) {
  EXPECT_TRUE(test::matches_golden("feet_closeup_angry", foot_closeup(ctx(), "angry", 1.7), 480, 270));
}

}  // namespace
}  // namespace crowdsynth
