// BVH writer: what format_bvh writes, parse_bvh reads back (hierarchy, offsets, frame count and
// time, root positions and local rotations to < 1e-4 degrees, also at gimbal lock), skeletons
// stored out of depth-first order, bad arguments, and atomic writes.
#include "io/bvh_write.h"

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "io/bvh.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

// Angle in degrees between two rotations (q and -q are the same rotation), in double precision
// and from atan2 (acos of a float dot product near 1 would be off by ~0.04 degrees).
double angle_deg(const glm::quat& a, const glm::quat& b) {
  const glm::dquat d = glm::inverse(glm::normalize(glm::dquat(a))) * glm::normalize(glm::dquat(b));
  return glm::degrees(2.0 * std::atan2(glm::length(glm::dvec3(d.x, d.y, d.z)), std::abs(d.w)));
}

glm::quat random_rotation(std::mt19937& rng) {
  std::normal_distribution<float> n(0.0f, 1.0f);
  return glm::normalize(glm::quat(n(rng), n(rng), n(rng), n(rng)));
}

struct Frames {
  std::vector<glm::quat> rotations;
  std::vector<glm::vec3> roots;
};

Frames read_back(const BvhClip& clip) {
  const int n = static_cast<int>(clip.joints.size());
  Frames f;
  f.rotations.resize(static_cast<size_t>(clip.frame_count) * n);
  std::vector<glm::vec3> t(n);
  for (int k = 0; k < clip.frame_count; ++k) {
    bvh_frame_pose(clip, k,
                   std::span<glm::quat>(f.rotations).subspan(static_cast<size_t>(k) * n, n), t);
    f.roots.push_back(t[0]);
  }
  return f;
}

TEST(BvhWrite, SyntheticWalkRoundTrips) {
  const BvhClip in = load_bvh(test::source_dir() / "tests/data/synthetic_walk.bvh");
  const Skeleton sk = skeleton_from_bvh(in);
  const Frames src = read_back(in);
  const std::string text =
      format_bvh(sk, {in.frame_count, in.frame_time, src.rotations, src.roots});
  const BvhClip out = parse_bvh(text, "written.bvh", LengthUnit::Centimetres);
  ASSERT_EQ(out.joints.size(), in.joints.size());
  EXPECT_EQ(out.frame_count, in.frame_count);
  EXPECT_DOUBLE_EQ(out.frame_time, in.frame_time);
  const Skeleton back = skeleton_from_bvh(out);
  for (int j = 0; j < sk.joint_count(); ++j) {
    EXPECT_EQ(back.names[j], sk.names[j]);
    EXPECT_EQ(back.parents[j], sk.parents[j]);
    EXPECT_EQ(back.is_end_site[j], sk.is_end_site[j]);
    EXPECT_LT(glm::length(back.offsets[j] - sk.offsets[j]), 1e-6f) << sk.names[j];
  }
  const Frames again = read_back(out);
  for (size_t i = 0; i < src.rotations.size(); ++i)
    EXPECT_LT(angle_deg(again.rotations[i], src.rotations[i]), 1e-4);
  for (size_t f = 0; f < src.roots.size(); ++f)
    EXPECT_LT(glm::length(again.roots[f] - src.roots[f]), 1e-6f);
  // The file's second frame moves the root 30 cm along +Z: positions are written, not offsets.
  EXPECT_NEAR(again.roots[1].z - again.roots[0].z, 0.3f, 1e-6f);
}

TEST(BvhWrite, RandomRotationsAndGimbalLockRoundTrip) {
  Skeleton sk;
  sk.names = {"root", "spine", "left arm", "spine_end"};
  sk.parents = {-1, 0, 1, 1};
  sk.offsets = {glm::vec3(0, 1, 0), glm::vec3(0, 0.5f, 0), glm::vec3(0.2f, 0.1f, 0),
                glm::vec3(0, 0.3f, 0)};
  sk.is_end_site = {0, 0, 0, 1};
  std::mt19937 rng(7);  // fixed seed: the same rotations every run
  const int frames = 200;
  std::vector<glm::quat> rotations;
  std::vector<glm::vec3> roots;
  for (int f = 0; f < frames; ++f) {
    for (int j = 0; j < 4; ++j) {
      glm::quat q = random_rotation(rng);
      // Every 10th frame: Rz(a) Rx(+-90 deg) Ry(b), where Z and Y turn about the same axis.
      if (f % 10 == 0 && j < 3)
        q = glm::angleAxis(0.3f * j, glm::vec3(0, 0, 1)) *
            glm::angleAxis(glm::radians(f % 20 == 0 ? 90.0f : -90.0f), glm::vec3(1, 0, 0)) *
            glm::angleAxis(-0.7f, glm::vec3(0, 1, 0));
      rotations.push_back(j == 3 ? glm::quat(1, 0, 0, 0) : q);
    }
    roots.emplace_back(0.01f * f, 0.9f, -0.02f * f);
  }
  const BvhClip out =
      parse_bvh(format_bvh(sk, {frames, 0.01, rotations, roots}), "r.bvh", LengthUnit::Centimetres);
  ASSERT_EQ(out.frame_count, frames);
  EXPECT_EQ(out.joints[2].name, "left arm");
  EXPECT_TRUE(out.joints[3].end_site);
  const Frames again = read_back(out);
  double worst = 0.0;
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < 3; ++j)
      worst = std::max(worst, angle_deg(again.rotations[f * 4 + j], rotations[f * 4 + j]));
  EXPECT_LT(worst, 1e-4);
}

TEST(BvhWrite, SkeletonOutOfDepthFirstOrderIsNestedCorrectly) {
  // Breadth-first storage: root, two children, then a grandchild of the first child.
  Skeleton sk;
  sk.names = {"root", "a", "b", "a2"};
  sk.parents = {-1, 0, 0, 1};
  sk.offsets = {glm::vec3(0, 1, 0), glm::vec3(0.1f, 0, 0), glm::vec3(-0.1f, 0, 0),
                glm::vec3(0, -0.4f, 0)};
  sk.is_end_site = {0, 0, 0, 0};
  const std::vector<glm::quat> r = {glm::quat(1, 0, 0, 0), glm::angleAxis(0.1f, glm::vec3(1, 0, 0)),
                                    glm::angleAxis(0.2f, glm::vec3(0, 1, 0)),
                                    glm::angleAxis(0.3f, glm::vec3(0, 0, 1))};
  const std::vector<glm::vec3> root = {glm::vec3(0, 1, 0)};
  const BvhClip out =
      parse_bvh(format_bvh(sk, {1, 0.5, r, root}), "bfs.bvh", LengthUnit::Centimetres);
  ASSERT_EQ(out.joints.size(), 4u);
  EXPECT_EQ(out.joints[1].name, "a");
  EXPECT_EQ(out.joints[2].name, "a2");  // depth-first in the file
  EXPECT_EQ(out.joints[2].parent, 1);
  EXPECT_EQ(out.joints[3].name, "b");
  const Frames again = read_back(out);
  EXPECT_LT(angle_deg(again.rotations[2], r[3]), 1e-4);
  EXPECT_LT(angle_deg(again.rotations[3], r[2]), 1e-4);
}

TEST(BvhWrite, BadArgumentsAreRejected) {
  Skeleton sk;
  sk.names = {"root", "leaf_end"};
  sk.parents = {-1, 0};
  sk.offsets = {glm::vec3(0), glm::vec3(0, 1, 0)};
  sk.is_end_site = {0, 1};
  const std::vector<glm::quat> r(2, glm::quat(1, 0, 0, 0));
  const std::vector<glm::vec3> p(1, glm::vec3(0));
  EXPECT_NO_THROW(format_bvh(sk, {1, 0.1, r, p}));
  EXPECT_THROW(format_bvh(sk, {0, 0.1, {}, {}}), std::invalid_argument);
  EXPECT_THROW(format_bvh(sk, {1, 0.0, r, p}), std::invalid_argument);
  EXPECT_THROW(format_bvh(sk, {1, std::nan(""), r, p}), std::invalid_argument);
  EXPECT_THROW(format_bvh(sk, {2, 0.1, r, p}), std::invalid_argument);  // spans too short
  const std::vector<glm::vec3> inf(1, glm::vec3(INFINITY, 0, 0));
  EXPECT_THROW(format_bvh(sk, {1, 0.1, r, inf}), std::invalid_argument);
  Skeleton bad = sk;
  bad.names[0] = "two\nlines";
  EXPECT_THROW(format_bvh(bad, {1, 0.1, r, p}), std::invalid_argument);
  bad = sk;
  bad.parents[1] = -1;  // a second root
  EXPECT_THROW(format_bvh(bad, {1, 0.1, r, p}), std::invalid_argument);
  bad = sk;
  bad.is_end_site[0] = 1;
  EXPECT_THROW(format_bvh(bad, {1, 0.1, r, p}), std::invalid_argument);
}

TEST(BvhWrite, WritesAtomically) {
  Skeleton sk;
  sk.names = {"root"};
  sk.parents = {-1};
  sk.offsets = {glm::vec3(0)};
  sk.is_end_site = {0};
  const std::vector<glm::quat> r(1, glm::quat(1, 0, 0, 0));
  const std::vector<glm::vec3> p(1, glm::vec3(0, 0.9f, 0));
  const std::filesystem::path dir = test::scratch_dir("bvh_write");
  write_bvh(dir / "one.bvh", sk, {1, 0.04, r, p});
  EXPECT_EQ(load_bvh(dir / "one.bvh", LengthUnit::Centimetres).frame_count, 1);
  EXPECT_FALSE(std::filesystem::exists(dir / "one.bvh.tmp"));
  EXPECT_THROW(write_bvh(dir / "missing_folder" / "x.bvh", sk, {1, 0.04, r, p}),
               std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir / "missing_folder"));
}

}  // namespace
}  // namespace crowdsynth
