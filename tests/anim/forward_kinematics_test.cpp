// CPU forward kinematics against poses computed by hand.
#include "anim/forward_kinematics.h"

#include <vector>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>

#include "io/bvh.h"

namespace crowdsynth {
namespace {

constexpr float kHalfPi = 1.57079632679489662f;

glm::quat rot(float radians, glm::vec3 axis) {
  return glm::angleAxis(radians, axis);
}

void expect_vec_near(glm::vec3 a, glm::vec3 b, float tol = 1e-5f) {
  EXPECT_NEAR(a.x, b.x, tol);
  EXPECT_NEAR(a.y, b.y, tol);
  EXPECT_NEAR(a.z, b.z, tol);
}

void expect_mat_near(const glm::mat4& a, const glm::mat4& b, float tol = 1e-5f) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      EXPECT_NEAR(a[c][r], b[c][r], tol) << "column " << c << " row " << r;
}

glm::vec3 position(const glm::mat4& m) {
  return glm::vec3(m[3]);
}

// root -> a -> b, each 1 m along +x from its parent.
Skeleton chain3() {
  Skeleton s;
  s.names = {"root", "a", "b"};
  s.parents = {-1, 0, 1};
  s.offsets = {{0, 0, 0}, {1, 0, 0}, {1, 0, 0}};
  s.is_end_site = {0, 0, 1};
  s.validate();
  return s;
}

TEST(ForwardKinematics, RestPoseAddsOffsets) {
  Skeleton s = chain3();
  s.offsets[0] = {0.5f, 2.0f, -1.0f};
  s.offsets[2] = {0.0f, 0.0f, 3.0f};
  std::vector<glm::mat4> world(3);
  rest_pose(s, world);
  expect_vec_near(position(world[0]), {0.5f, 2.0f, -1.0f});
  expect_vec_near(position(world[1]), {1.5f, 2.0f, -1.0f});
  expect_vec_near(position(world[2]), {1.5f, 2.0f, 2.0f});
  for (const glm::mat4& m : world) expect_mat_near(glm::mat4(glm::mat3(m)), glm::mat4(1.0f));
}

TEST(ForwardKinematics, IdentityRotationsEqualRestPose) {
  const Skeleton s = chain3();
  std::vector<glm::quat> r(3, glm::quat(1, 0, 0, 0));
  std::vector<glm::mat4> fk(3), rest(3);
  forward_kinematics(s, r, s.offsets, glm::mat4(1.0f), fk);
  rest_pose(s, rest);
  for (int i = 0; i < 3; ++i) expect_mat_near(fk[i], rest[i]);
}

TEST(ForwardKinematics, ChainWithNinetyDegreeRotations) {
  const Skeleton s = chain3();
  // Root and a each turn 90 degrees about +z: a at R(90)(1,0,0) = (0,1,0); b at a + R(180)(1,0,0)
  // = (-1,1,0), facing -x.
  const std::vector<glm::quat> r = {rot(kHalfPi, {0, 0, 1}), rot(kHalfPi, {0, 0, 1}),
                                    glm::quat(1, 0, 0, 0)};
  std::vector<glm::mat4> world(3);
  forward_kinematics(s, r, s.offsets, glm::mat4(1.0f), world);
  expect_vec_near(position(world[0]), {0, 0, 0});
  expect_vec_near(position(world[1]), {0, 1, 0});
  expect_vec_near(position(world[2]), {-1, 1, 0});
  expect_vec_near(glm::mat3(world[2]) * glm::vec3(1, 0, 0), {-1, 0, 0});

  // Mixed axes: root about +z, a about +x. a at (0,1,0); a's x axis is world +y, so b at
  // (0,2,0); a's frame is Rz*Rx, which maps local +y to world +z.
  const std::vector<glm::quat> r2 = {rot(kHalfPi, {0, 0, 1}), rot(kHalfPi, {1, 0, 0}),
                                     glm::quat(1, 0, 0, 0)};
  forward_kinematics(s, r2, s.offsets, glm::mat4(1.0f), world);
  expect_vec_near(position(world[2]), {0, 2, 0});
  expect_vec_near(glm::mat3(world[1]) * glm::vec3(0, 1, 0), {0, 0, 1});
  expect_vec_near(glm::mat3(world[1]) * glm::vec3(0, 0, 1), {1, 0, 0});
}

TEST(ForwardKinematics, RootTransformAppliesToEveryJoint) {
  const Skeleton s = chain3();
  const std::vector<glm::quat> r = {glm::quat(1, 0, 0, 0), rot(kHalfPi, {0, 0, 1}),
                                    glm::quat(1, 0, 0, 0)};
  // Root transform: translate (10, 0, 5) then turn 90 degrees about +y (x -> -z).
  const glm::mat4 root =
      glm::rotate(glm::translate(glm::mat4(1.0f), {10, 0, 5}), kHalfPi, {0, 1, 0});
  std::vector<glm::vec3> t = s.offsets;
  t[0] = {0, 1, 0};  // animated root translation
  std::vector<glm::mat4> world(3);
  forward_kinematics(s, r, t, root, world);
  // Without the root transform: root (0,1,0), a (1,1,0), b (1,2,0). Ry(90) maps (x,y,z) to
  // (z, y, -x), then + (10,0,5).
  expect_vec_near(position(world[0]), {10, 1, 5});
  expect_vec_near(position(world[1]), {10, 1, 4});
  expect_vec_near(position(world[2]), {10, 2, 4});
  // world = root * local for each joint.
  std::vector<glm::mat4> plain(3);
  forward_kinematics(s, r, t, glm::mat4(1.0f), plain);
  for (int i = 0; i < 3; ++i) expect_mat_near(world[i], root * plain[i]);
}

TEST(ForwardKinematics, BvhLegFootIsWhereHandComputationSays) {
  // Centimetres. Root at (100, 90, 50) turned Yrotation 90; thigh 10 cm to +x, Xrotation 90;
  // shin 40 cm down, Xrotation -90; foot End Site 45 cm down.
  const char* const text =
      "HIERARCHY\n"
      "ROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation "
      "Xrotation Yrotation\n"
      "  JOINT Thigh\n  {\n    OFFSET 10 0 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n"
      "    JOINT Shin\n    {\n      OFFSET 0 -40 0\n      CHANNELS 3 Zrotation Xrotation "
      "Yrotation\n"
      "      End Site\n      {\n        OFFSET 0 -45 0\n      }\n    }\n  }\n}\n"
      "MOTION\nFrames: 1\nFrame Time: 0.1\n"
      "100 90 50 0 0 90   0 90 0   0 -90 0\n";
  const BvhClip clip = parse_bvh(text, "leg.bvh", LengthUnit::Centimetres);
  const Skeleton s = skeleton_from_bvh(clip);
  ASSERT_EQ(s.joint_count(), 4);
  std::vector<glm::quat> r(4);
  std::vector<glm::vec3> t(4);
  bvh_frame_pose(clip, 0, r, t);
  std::vector<glm::mat4> world(4);
  forward_kinematics(s, r, t, glm::mat4(1.0f), world);
  // Hips (1, 0.9, 0.5). Ry(90) maps (x,y,z) to (z, y, -x): thigh = hips + (0, 0, -0.1).
  // Thigh frame Ry(90)*Rx(90) maps (0,-0.4,0) -> Rx -> (0,0,-0.4) -> Ry -> (-0.4,0,0).
  // Shin frame Ry(90)*Rx(90)*Rx(-90) = Ry(90) maps (0,-0.45,0) to itself.
  expect_vec_near(position(world[0]), {1.0f, 0.9f, 0.5f});
  expect_vec_near(position(world[1]), {1.0f, 0.9f, 0.4f});
  expect_vec_near(position(world[2]), {0.6f, 0.9f, 0.4f});
  expect_vec_near(position(world[3]), {0.6f, 0.45f, 0.4f});
  EXPECT_EQ(s.names[3], "Shin_end");
}

}  // namespace
}  // namespace crowdsynth
