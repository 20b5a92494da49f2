// Clip playback: normalization to the origin facing +Z, interpolation between frames, and
// looping that continues the root motion instead of jumping back.
#include <cmath>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "anim/clip_playback.h"
#include "base/input_error.h"
#include "io/bvh.h"
#include "io/bvh_playback.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

// A root joint walking along +X (so the normalized clip must turn it to +Z) by 2 m in 1 s,
// with a knee that bends from 0 to 40 degrees, and a leg to give the skeleton some height.
const char* kWalkX = R"(HIERARCHY
ROOT hips
{
  OFFSET 0 0 0
  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation
  JOINT knee
  {
    OFFSET 0 -45 0
    CHANNELS 3 Zrotation Xrotation Yrotation
    End Site
    {
      OFFSET 0 -45 0
    }
  }
}
MOTION
Frames: 3
Frame Time: 0.5
100 90 50 0 0 90 0 0 0
200 90 50 0 0 90 0 20 0
300 90 50 0 0 90 0 40 0
)";

TEST(ClipPlayback, NormalizesToOriginFacingPlusZ) {
  ClipPoses clip = clip_poses_from_bvh(parse_bvh(kWalkX, "walk_x.bvh", LengthUnit::Centimetres));
  ASSERT_EQ(clip.frame_count, 3);
  EXPECT_NEAR(clip.root_positions[0].x, 0.0f, 1e-5f);
  EXPECT_NEAR(clip.root_positions[0].z, 0.0f, 1e-5f);
  EXPECT_NEAR(clip.root_positions[0].y, 0.9f, 1e-5f);
  // 2 m of travel along +X becomes 2 m along +Z.
  EXPECT_NEAR(clip.root_positions[2].z, 2.0f, 1e-4f);
  EXPECT_NEAR(clip.root_positions[2].x, 0.0f, 1e-4f);
}

TEST(ClipPlayback, InterpolatesBetweenFrames) {
  ClipPoses clip = clip_poses_from_bvh(parse_bvh(kWalkX, "walk_x.bvh", LengthUnit::Centimetres));
  std::vector<glm::quat> rot(clip.skeleton.joint_count());
  glm::vec3 root;
  glm::mat4 loop;
  sample_clip(clip, 0.25, rot, root, loop);  // halfway between frames 0 and 1
  EXPECT_NEAR(root.z, 0.5f, 1e-4f);
  EXPECT_NEAR(glm::degrees(glm::angle(rot[1])), 10.0f, 1e-3f);
  EXPECT_EQ(loop, glm::mat4(1.0f));
}

TEST(ClipPlayback, LoopingContinuesRootMotion) {
  ClipPoses clip = clip_poses_from_bvh(parse_bvh(kWalkX, "walk_x.bvh", LengthUnit::Centimetres));
  std::vector<glm::quat> rot(clip.skeleton.joint_count());
  glm::vec3 root;
  glm::mat4 loop;
  // One repetition spans frames 0..2 = 1 s and 2 m; at t = 2.5 s two are done: 4 m + 1 m.
  sample_clip(clip, 2.5, rot, root, loop);
  glm::vec3 world = glm::vec3(loop * glm::vec4(root, 1.0f));
  EXPECT_NEAR(world.z, 5.0f, 1e-3f);
  EXPECT_NEAR(world.x, 0.0f, 1e-3f);
  EXPECT_NEAR(world.y, 0.9f, 1e-4f);
}

TEST(ClipPlayback, SingleFrameClipIsRejected) {
  const std::string one_frame = std::string(kWalkX).substr(0, std::string(kWalkX).find("Frames:")) +
                                "Frames: 1\nFrame Time: 0.5\n100 90 50 0 0 90 0 0 0\n";
  EXPECT_THROW(clip_poses_from_bvh(parse_bvh(one_frame, "one.bvh")), InputError);
}

// On real data the loop's start and end should join: the root position at the end of one
// repetition equals that at the start of the next (no jump), for a straight walk.
TEST(ClipPlayback, RealWalkLoopsWithoutJump) {
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  ClipPoses clip = clip_poses_from_bvh(
      load_bvh(mocap / "lasagnaphil-gengine_cmu16-retargeted-30fps" / "16_15_walk.bvh"));
  std::vector<glm::quat> rot(clip.skeleton.joint_count());
  glm::vec3 r0, r1;
  glm::mat4 l0, l1;
  const double span = (clip.frame_count - 1) * clip.frame_time;
  sample_clip(clip, span - 1e-4, rot, r0, l0);
  sample_clip(clip, span + 1e-4, rot, r1, l1);
  glm::vec3 a = glm::vec3(l0 * glm::vec4(r0, 1.0f)), b = glm::vec3(l1 * glm::vec4(r1, 1.0f));
  EXPECT_LT(glm::length(glm::vec2(a.x - b.x, a.z - b.z)), 0.01f);
  // The walk goes forward (+Z) by about its documented 4.5 m per repetition.
  EXPECT_GT(clip.root_positions.back().z, 4.0f);
  EXPECT_LT(std::abs(clip.root_positions.back().x), 0.6f);
}

}  // namespace
}  // namespace crowdsynth
