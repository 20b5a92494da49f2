// Retargeting (anim/retarget.h): a synthetic character with other names, other bone lengths, a
// T-pose and extra joints, checked against properties that hold only if the maths is right (the
// skinned mesh stays attached at every joint in random poses, bone lengths are the character's,
// the rest pose follows the canonical directions, feet stand on the ground, unmapped joints are
// rigid), the self-retarget identity, the errors, and the KayKit Knight with the shipped map
// (standing in the rest pose; bone lengths and attachment in random poses).
#include "anim/retarget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>

#include <gtest/gtest.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "anim/crowd_bodies.h"
#include "anim/forward_kinematics.h"
#include "anim/leg_ik.h"
#include "anim/humanoid_mesh.h"
#include "base/input_error.h"
#include "io/character_file.h"
#include "io/gltf_character.h"
#include "io/model_file.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

Skeleton make_skeleton(const std::vector<std::tuple<std::string, std::string, glm::vec3>>& joints) {
  Skeleton s;
  for (const auto& [name, parent, offset] : joints) {
    s.names.push_back(name);
    s.parents.push_back(parent.empty() ? -1 : s.find(parent));
    s.offsets.push_back(offset);
    s.is_end_site.push_back(0);
  }
  s.validate();
  return s;
}

// The canonical topology (CMU 16, as learning/canonical_skeleton.cpp, without end sites), metres.
Skeleton canonical() {
  std::vector<std::tuple<std::string, std::string, glm::vec3>> j = {{"pelvis", "", {0, 0.87f, 0}}};
  for (const std::string p : {"l", "r"}) {
    const float x = p == "l" ? 1.0f : -1.0f;
    j.push_back({p + "femur", "pelvis", {0.1145f * x, 0, 0}});
    j.push_back({p + "tibia", p + "femur", {0, -0.4203f, 0}});
    j.push_back({p + "foot", p + "tibia", {0, -0.3993f, 0}});
    j.push_back({p + "toes", p + "foot", {0, 0, 0.1178f}});
  }
  j.push_back({"thorax", "pelvis", {0, 0.1126f, -0.05f}});
  j.push_back({"head", "thorax", {0, 0.438f, 0}});
  for (const std::string p : {"l", "r"}) {
    const float x = p == "l" ? 1.0f : -1.0f;
    j.push_back({p + "clavicle", "thorax", {0, 0.3986f, 0}});
    j.push_back({p + "humerus", p + "clavicle", {0.1738f * x, 0.0496f, 0}});
    j.push_back({p + "radius", p + "humerus", {0, -0.2756f, 0}});
    j.push_back({p + "hand", p + "radius", {0, -0.2693f, 0}});
  }
  return make_skeleton(j);
}

// A short, T-posed character with its own names, a root above the hips, an IK helper and a
// weapon under the left hand (both unmapped).
Skeleton character() {
  std::vector<std::tuple<std::string, std::string, glm::vec3>> j = {
      {"root", "", {0, 0.06f, 0}},
      {"hips", "root", {0, 0.39f, 0}},
      {"ik_helper", "root", {0.3f, 0.2f, 0.5f}}};
  for (const std::string p : {"L", "R"}) {
    const float x = p == "L" ? 1.0f : -1.0f;
    j.push_back({"thigh" + p, "hips", {0.12f * x, 0.05f, 0}});
    j.push_back({"shin" + p, "thigh" + p, {0, -0.22f, 0.01f}});
    j.push_back({"ankle" + p, "shin" + p, {0, -0.18f, -0.01f}});
    j.push_back({"toe" + p, "ankle" + p, {0, 0, 0.12f}});
  }
  j.push_back({"spine", "hips", {0, 0.15f, 0}});
  j.push_back({"chest", "spine", {0, 0.2f, 0}});
  j.push_back({"skull", "chest", {0, 0.25f, 0}});
  for (const std::string p : {"L", "R"}) {
    const float x = p == "L" ? 1.0f : -1.0f;
    j.push_back({"arm" + p, "chest", {0.2f * x, 0.12f, 0}});
    j.push_back({"forearm" + p, "arm" + p, {0.2f * x, 0, 0}});  // T-pose: along +-x
    j.push_back({"wrist" + p, "forearm" + p, {0.19f * x, 0, 0}});
  }
  j.push_back({"sword", "wristL", {0.05f, 0, 0.3f}});
  return make_skeleton(j);
}

JointMap character_map() {
  JointMap m;
  m.pairs = {{"pelvis", "hips"}, {"thorax", "spine"}, {"head", "skull"}};
  for (const auto& [c, k] : {std::pair<std::string, std::string>{"l", "L"}, {"r", "R"}}) {
    m.pairs.insert(m.pairs.end(), {{c + "femur", "thigh" + k},
                                   {c + "tibia", "shin" + k},
                                   {c + "foot", "ankle" + k},
                                   {c + "toes", "toe" + k},
                                   {c + "humerus", "arm" + k},
                                   {c + "radius", "forearm" + k},
                                   {c + "hand", "wrist" + k}});
  }
  return m;
}

// One vertex at every character joint, weighted fully to it; plus a sole vertex 4 cm under each
// ankle (the character's ground).
SkinnedMesh joint_mesh(const Skeleton& s) {
  std::vector<glm::mat4> world(s.joint_count());
  rest_pose(s, world);
  SkinnedMesh m;
  auto add = [&](glm::vec3 p, int joint) {
    m.positions.push_back(p);
    m.normals.push_back({0, 1, 0});
    m.joints.push_back(glm::u16vec4(joint, 0, 0, 0));
    m.weights.push_back({1, 0, 0, 0});
    m.colors.push_back(glm::vec4(1.0f));
  };
  for (int j = 0; j < s.joint_count(); ++j) add(glm::vec3(world[j][3]), j);
  for (const char* a : {"ankleL", "ankleR"})
    add(glm::vec3(world[s.find(a)][3]) - glm::vec3(0, 0.04f, 0), s.find(a));
  m.indices = {0, 1, 2};
  for (int j = 0; j < s.joint_count(); ++j) m.inverse_bind.push_back(glm::inverse(world[j]));
  return m;
}

glm::vec3 skin_point(const RetargetedBody& b, const std::vector<glm::mat4>& world, size_t vertex) {
  const int c = b.mesh.joints[vertex][0];
  return glm::vec3(world[c] * b.mesh.inverse_bind[c] * glm::vec4(b.mesh.positions[vertex], 1.0f));
}

std::vector<glm::mat4> pose(const RetargetedBody& b, std::mt19937& rng, float root_height,
                            bool rest) {
  std::uniform_real_distribution<float> u(-0.8f, 0.8f);
  const int n = b.skeleton.joint_count();
  std::vector<glm::quat> rot(n, glm::quat(1, 0, 0, 0));
  if (!rest)
    for (glm::quat& q : rot) q = glm::quat(glm::vec3(u(rng), u(rng), u(rng)));
  std::vector<glm::vec3> t = b.skeleton.offsets;
  t[0] = glm::vec3(0.3f, b.root_height_scale * root_height + b.root_height_offset, -0.2f);
  std::vector<glm::mat4> world(n);
  forward_kinematics(b.skeleton, rot, t, glm::mat4(1.0f), world);
  return world;
}

constexpr float kAnkleHeight = 0.08f;  // canonical planted ankle height used below

TEST(Retarget, MeshStaysAttachedAtEveryJointInRandomPoses) {
  const Skeleton can = canonical(), chr = character();
  const RetargetedBody b =
      retarget_character(can, kAnkleHeight, chr, joint_mesh(chr), character_map(), "test map");
  std::mt19937 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<glm::mat4> world = pose(b, rng, 0.9f, false);
    for (const auto& [cn, kn] : character_map().pairs) {
      const int c = can.find(cn), k = chr.find(kn);
      // The vertex at character joint k (bound to k, hence to c) sits on canonical joint c.
      EXPECT_LT(glm::distance(skin_point(b, world, k), glm::vec3(world[c][3])), 1e-4f) << cn;
      // The vertex at k skinned with the parent's transform lands there too: no gap at the joint.
      if (b.skeleton.parents[c] < 0) continue;
      int a = b.skeleton.parents[c];
      while (b.driven[a] < 0) a = b.skeleton.parents[a];
      const glm::vec3 via_parent =
          glm::vec3(world[a] * b.mesh.inverse_bind[a] * glm::vec4(b.mesh.positions[k], 1.0f));
      if (b.skeleton.parents[c] == a) {
        EXPECT_LT(glm::distance(via_parent, glm::vec3(world[c][3])), 1e-4f)
            << cn << " from " << can.names[a];
        // Bone lengths are the character's.
        const float len = glm::distance(glm::vec3(world[c][3]), glm::vec3(world[a][3]));
        EXPECT_NEAR(len, glm::distance(b.mesh.positions[k], b.mesh.positions[b.driven[a]]), 1e-4f)
            << cn;
      }
    }
    // The sword (unmapped, under the left wrist) and the helper (unmapped, under the root) move
    // rigidly with their mapped joint / the root.
    const glm::vec3 sword = skin_point(b, world, chr.find("sword"));
    const glm::vec3 hand = glm::vec3(world[can.find("lhand")][3]);
    EXPECT_NEAR(glm::distance(sword, hand), glm::length(chr.offsets[chr.find("sword")]), 1e-4f);
    EXPECT_EQ(b.mesh.joints[chr.find("ik_helper")][0], 0);
  }
}

TEST(Retarget, RestPoseFollowsTheCanonicalDirectionsAndStandsOnTheGround) {
  const Skeleton can = canonical(), chr = character();
  const RetargetedBody b =
      retarget_character(can, kAnkleHeight, chr, joint_mesh(chr), character_map(), "test map");
  std::mt19937 rng(1);
  // The canonical standing root height: the leg drop plus the planted ankle height.
  const float standing = 0.4203f + 0.3993f + kAnkleHeight;
  const std::vector<glm::mat4> world = pose(b, rng, standing, true);
  // T-posed arms hang down like the canonical rest pose.
  for (const char* w : {"wristL", "wristR"}) {
    const glm::vec3 wrist = skin_point(b, world, chr.find(w));
    const glm::vec3 shoulder = skin_point(b, world, chr.find(std::string("arm") + w[5]));
    EXPECT_NEAR(glm::distance(wrist, shoulder), 0.39f, 1e-4f);
    EXPECT_NEAR(wrist.x, shoulder.x, 1e-4f);
    EXPECT_LT(wrist.y, shoulder.y - 0.38f);
  }
  // The soles (4 cm under the ankles) are on the ground.
  const size_t sole = static_cast<size_t>(chr.joint_count());
  for (size_t v : {sole, sole + 1}) EXPECT_NEAR(skin_point(b, world, v).y, 0.0f, 1e-4f);
  EXPECT_GT(b.root_height_scale, 0.3f);
  EXPECT_LT(b.root_height_scale, 0.6f);
}

// A character whose foot bone points down-forward to its ball (as the Knight's, 46 degrees) stands
// in the canonical rest pose on a flat sole: its heel and toe sole vertices both on the ground
// (aligning the bone onto the canonical, horizontal one tilted the sole by the bone's angle), and
// the toe tip End Site sits on the front of its sole, its heel point at the back (anim/retarget.h).
TEST(Retarget, DownPointingFootStandsFlatWithItsTipAtTheFrontOfTheSole) {
  Skeleton can = canonical();
  for (const std::string p : {"l", "r"}) {  // the canonical toe tips (learning's canonical skeleton has them)
    can.names.push_back(p + "toes_end");
    can.parents.push_back(can.find(p + "toes"));
    can.offsets.push_back({0, 0, 0.05f});
    can.is_end_site.push_back(1);
  }
  can.validate();
  Skeleton chr = character();
  for (const char* t : {"toeL", "toeR"}) chr.offsets[chr.find(t)] = {0, -0.03f, 0.10f};  // 17 degrees down
  SkinnedMesh mesh = joint_mesh(chr);  // ends with a sole vertex 4 cm under each ankle (the heel)
  std::vector<glm::mat4> rest(chr.joint_count());
  rest_pose(chr, rest);
  const size_t heel = mesh.vertex_count() - 2;
  for (const char* t : {"toeL", "toeR"}) {  // the sole's front: as low as the heel, 8 cm ahead of the ball
    mesh.positions.push_back(glm::vec3(rest[chr.find(t)][3]) + glm::vec3(0, -0.01f, 0.08f));
    mesh.normals.push_back({0, 1, 0});
    mesh.joints.push_back(glm::u16vec4(chr.find(t), 0, 0, 0));
    mesh.weights.push_back({1, 0, 0, 0});
    mesh.colors.push_back(glm::vec4(1.0f));
  }
  const RetargetedBody b = retarget_character(can, kAnkleHeight, chr, mesh, character_map(), "test map");
  std::mt19937 rng(1);
  const std::vector<glm::mat4> world = pose(b, rng, 0.4203f + 0.3993f + kAnkleHeight, true);
  for (int f = 0; f < 2; ++f) {
    EXPECT_NEAR(skin_point(b, world, heel + size_t(f)).y, 0.0f, 1e-4f) << "heel, foot " << f;
    const glm::vec3 front = skin_point(b, world, heel + 2 + size_t(f));
    EXPECT_NEAR(front.y, 0.0f, 1e-4f) << "front of the sole, foot " << f;
    const int tip = can.find(f == 0 ? "ltoes_end" : "rtoes_end");
    EXPECT_LT(glm::distance(glm::vec3(world[size_t(tip)][3]), front), 1e-4f) << "tip, foot " << f;
    // The toe (BodyType::toe) is the tip, in the ball's frame; the heel the back of the sole (the
    // vertex 4 cm under the ankle), in the ankle's frame.
    EXPECT_EQ(glm::vec3(0.0f, b.toe[size_t(f)]), b.skeleton.offsets[size_t(tip)]) << "foot " << f;
    EXPECT_NEAR(b.heel[size_t(f)].x, -0.04f, 1e-5f) << "foot " << f;
    EXPECT_NEAR(b.heel[size_t(f)].y, 0.0f, 1e-5f) << "foot " << f;
  }
}

TEST(Retarget, SelfRetargetIsTheIdentity) {
  const Skeleton can = canonical();
  const SkinnedMesh mesh = make_humanoid_mesh(can);
  JointMap self;
  for (const std::string& n : can.names) self.pairs.emplace_back(n, n);
  float ground = 1e9f;
  for (const glm::vec3& p : mesh.positions) ground = std::min(ground, p.y);
  std::vector<glm::mat4> rest(can.joint_count());
  rest_pose(can, rest);
  const float ankle = rest[can.find("lfoot")][3][1] - ground;
  const RetargetedBody b = retarget_character(can, ankle, can, mesh, self, "self");
  EXPECT_NEAR(b.root_height_scale, 1.0f, 1e-6f);
  EXPECT_NEAR(b.root_height_offset, 0.0f, 1e-5f);
  for (int j = 1; j < can.joint_count(); ++j)
    EXPECT_LT(glm::distance(b.skeleton.offsets[j], can.offsets[j]), 1e-5f);
  for (int j = 0; j < can.joint_count(); ++j)
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r)
        EXPECT_NEAR(b.mesh.inverse_bind[j][c][r], mesh.inverse_bind[j][c][r], 1e-5f);
  EXPECT_EQ(b.mesh.joints, mesh.joints);
}

std::string error_of(const JointMap& map) {
  const Skeleton chr = character();
  try {
    retarget_character(canonical(), kAnkleHeight, chr, joint_mesh(chr), map, "bad.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(Retarget, BadJointMapsAreInputErrors) {
  JointMap m = character_map();
  m.pairs.push_back({"lknee", "shinL"});
  EXPECT_EQ(error_of(m), "bad.json: joint_map: 'lknee' is not a canonical joint");
  m = character_map();
  m.pairs[0].second = "pelvis_bone";
  EXPECT_EQ(error_of(m),
            "bad.json: joint_map: 'pelvis_bone' (for 'pelvis') is not a joint of the character");
  m = character_map();
  m.pairs.push_back({"lclavicle", "chest"});
  m.pairs.push_back({"rclavicle", "chest"});
  EXPECT_EQ(error_of(m), "bad.json: joint_map: character joint 'chest' is mapped twice");
  m = character_map();
  m.pairs.erase(m.pairs.begin());
  EXPECT_EQ(error_of(m), "bad.json: joint_map: the canonical root 'pelvis' must be mapped");
  m = character_map();
  for (auto& p : m.pairs) {
    if (p.first == "ltibia") p.second = "shinR";
    if (p.first == "rtibia") p.second = "shinL";
  }
  EXPECT_NE(error_of(m).find("mismatched rest pose topology: canonical 'ltibia' is below 'lfemur'"),
            std::string::npos)
      << error_of(m);
}

// The shipped Knight map on the real file: the retargeted Knight stands with its feet on the
// ground, arms down, in the canonical rest pose.
TEST(Retarget, KnightStandsOnTheGroundWithArmsDown) {
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  const Skeleton can = canonical();
  const LoadedCharacter k = load_character_body(
      test::source_dir() / "assets" / "characters" / "knight.json", can, kAnkleHeight);
  EXPECT_FALSE(k.texture.empty());
  EXPECT_EQ(k.body.mesh.uvs.size(), k.body.mesh.vertex_count());
  std::mt19937 rng(1);
  const std::vector<glm::mat4> world = pose(k.body, rng, 0.4203f + 0.3993f + kAnkleHeight, true);
  std::vector<glm::mat4> skin(world.size());
  for (size_t j = 0; j < world.size(); ++j) skin[j] = world[j] * k.body.mesh.inverse_bind[j];
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (size_t v = 0; v < k.body.mesh.vertex_count(); ++v) {
    glm::vec4 p(0.0f);
    for (int i = 0; i < 4; ++i)
      p += k.body.mesh.weights[v][i] *
           (skin[k.body.mesh.joints[v][i]] * glm::vec4(k.body.mesh.positions[v], 1));
    lo = glm::min(lo, glm::vec3(p));
    hi = glm::max(hi, glm::vec3(p));
  }
  // Soles flat on the ground: the foot's alignment only turns it about the vertical (its
  // ankle-to-toe bone points 46 degrees down-forward, the canonical one is horizontal; aligned
  // bone to bone, the boot stood on its heel, toe up; measured -1.9 mm now).
  EXPECT_NEAR(lo.y, 0.0f, 3e-3f);
  // knight.json scales the file by 0.7 and attaches the helmet: the Knight (2.47 units with its
  // helmet's crest, a large head) is 1.73 m tall.
  EXPECT_NEAR(hi.y, 1.73f, 0.02f);
  for (const std::string side : {"l", "r"}) {
    const glm::vec3 hand(world[can.find(side + "hand")][3]),
        shoulder(world[can.find(side + "humerus")][3]);
    // The T-posed arms hang down: the wrist is the arm's length (0.7 x 0.502) below the shoulder.
    EXPECT_NEAR(shoulder.y - hand.y, 0.7f * 0.502f, 0.005f);
    EXPECT_NEAR(hand.x, shoulder.x, 1e-3f);
  }
}

// The same properties as MeshStaysAttachedAtEveryJointInRandomPoses on the real Knight with the
// shipped map: in random poses of the canonical skeleton every mapped bone whose canonical parent
// is mapped too keeps the Knight's own length (its glTF rest pose x knight.json's scale 0.7,
// 1e-4 relative), and the Knight's joint positions, skinned with the joint's own transform or its
// parent's, land on the canonical joint (no gap at any joint).
TEST(Retarget, KnightKeepsItsBoneLengthsInRandomPoses) {
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  const Skeleton can = canonical();
  const std::filesystem::path file = test::source_dir() / "assets" / "characters" / "knight.json";
  const CharacterFile cf = load_character_file(file);
  const GltfCharacter gltf = load_gltf_character(cf.gltf, GltfLoadOptions{cf.attach});
  std::vector<glm::mat4> rest(gltf.skeleton.joint_count());
  rest_pose(gltf.skeleton, rest);
  const RetargetedBody b = load_character_body(file, can, kAnkleHeight).body;
  auto knight_joint = [&](int c) { return cf.scale * glm::vec3(rest[b.driven[c]][3]); };
  std::mt19937 rng(11);
  int bones = 0;
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<glm::mat4> world = pose(b, rng, 0.9f, false);
    for (int c = 0; c < can.joint_count(); ++c) {
      if (b.driven[c] < 0) continue;
      const glm::vec3 at(world[c][3]), k = knight_joint(c);
      EXPECT_LT(glm::distance(glm::vec3(world[c] * b.mesh.inverse_bind[c] * glm::vec4(k, 1.0f)), at), 1e-4f)
          << can.names[c];
      const int a = b.skeleton.parents[c];
      if (a < 0 || b.driven[a] < 0) continue;
      EXPECT_LT(glm::distance(glm::vec3(world[a] * b.mesh.inverse_bind[a] * glm::vec4(k, 1.0f)), at), 1e-4f)
          << can.names[c] << " from " << can.names[a];
      const float own = glm::distance(k, knight_joint(a));
      EXPECT_NEAR(glm::distance(at, glm::vec3(world[a][3])), own, 1e-4f * own) << can.names[c];
      bones += trial == 0;
    }
  }
  std::printf("%d Knight bones checked; ltibia: Knight %.4f m, canonical %.4f m\n", bones,
              glm::distance(knight_joint(can.find("lfoot")), knight_joint(can.find("ltibia"))),
              glm::length(can.offsets[can.find("lfoot")]));
  EXPECT_GE(bones, 12);  // legs (2 x 4), thorax, head, forearms and hands (2 x 2) at least
}

// The procedural humanoid as scenes wear it (crowd_bodies.h: mesh_body_type): its heel and toe
// are the ends of its shoe's sole, so that holding them out of the floor holds the whole shoe
// (anim/leg_ik.h: clear_foot). Turned rigidly about the ankle toe down (toe up), no sole vertex
// goes lower than the toe (heel) point by more than a few millimetres from 10 to 40 degrees, and
// none at the fit's own 25 degrees. The canonical toe tip End Site, 6 cm above the sole, is 2.4
// cm above the lowest vertex at 25 degrees toe down.
TEST(Retarget, HumanoidSoleEndsBoundItsShoeAtAnyPitch) {
  const Skeleton can = load_model(test::source_dir() / "assets" / "default_model.csm").skeleton;
  const SkinnedMesh mesh = make_humanoid_mesh(can);
  const BodyType t = mesh_body_type(can, mesh);
  EXPECT_EQ(t.skeleton.offsets, can.offsets);  // the model's skeleton, as the exports write it
  std::vector<glm::mat4> rest(size_t(can.joint_count()));
  rest_pose(can, rest);
  for (int f = 0; f < 2; ++f) {
    const LegJoints leg = leg_or_none(can, f);
    const ToePoints toes = toe_points(can, leg);
    ASSERT_GE(toes.ball, 0);
    ASSERT_LT(t.heel[size_t(f)].x, 0.0f);
    ASSERT_LT(t.toe[size_t(f)].x, 0.0f);
    const glm::vec3 ankle(rest[size_t(leg.ankle)][3]), ball(rest[size_t(toes.ball)][3]);
    const glm::vec3 heel = ankle + glm::vec3(0.0f, t.heel[size_t(f)]), toe = ball + glm::vec3(0.0f, t.toe[size_t(f)]);
    const glm::vec3 tip = ball + can.offsets[size_t(toes.tip)];
    std::vector<glm::vec3> sole;
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
      float share = 0.0f;
      for (int i = 0; i < 4; ++i)
        if (mesh.joints[v][i] == leg.ankle || mesh.joints[v][i] == toes.ball) share += mesh.weights[v][i];
      if (share >= 0.5f && mesh.positions[v].y < ankle.y) sole.push_back(mesh.positions[v]);
    }
    ASSERT_GT(sole.size(), 20u);
    // Height of p after turning the foot by a (toe up > 0) about its lateral axis at the ankle.
    auto turned = [&](glm::vec3 p, float a) {
      const glm::vec3 d = p - ankle;
      return ankle.y + d.y * std::cos(a) + d.z * std::sin(a);
    };
    float worst_toe = 0.0f, worst_heel = 0.0f;
    for (int deg = 10; deg <= 40; deg += 5) {
      const float a = glm::radians(float(deg));
      float low_down = INFINITY, low_up = INFINITY;
      for (const glm::vec3& p : sole) low_down = std::min(low_down, turned(p, -a)), low_up = std::min(low_up, turned(p, a));
      worst_toe = std::max(worst_toe, turned(toe, -a) - low_down);
      worst_heel = std::max(worst_heel, turned(heel, a) - low_up);
      if (deg == 25) {
        EXPECT_NEAR(turned(toe, -a), low_down, 1e-5f) << "foot " << f;
        EXPECT_NEAR(turned(heel, a), low_up, 1e-5f) << "foot " << f;
        EXPECT_GT(turned(tip, -a) - low_down, 0.02f) << "foot " << f;
      }
    }
    std::printf("foot %d: toe (%.3f, %.3f) m from the ball, heel (%.3f, %.3f) from the ankle; at 10-40 deg "
                "the lowest vertex at most %.1f / %.1f mm below them\n",
                f, t.toe[size_t(f)].x, t.toe[size_t(f)].y, t.heel[size_t(f)].x, t.heel[size_t(f)].y,
                worst_toe * 1000.0, worst_heel * 1000.0);
    EXPECT_LT(worst_toe, 0.006f) << "foot " << f;
    EXPECT_LT(worst_heel, 0.006f) << "foot " << f;
  }
}

}  // namespace
}  // namespace crowdsynth
