// Canonical skeleton and joint-map files.
#include "data/canonical_skeleton.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "base/input_error.h"
#include "data/retarget_to_canonical.h"
#include "io/bvh.h"
#include "support/test_data.h"

namespace crowdsynth::learn {
namespace {

std::filesystem::path map_dir() {
  return test::source_dir() / "learning/configs/joint_maps";
}

TEST(CanonicalSkeleton, NineteenJointsPlusFiveEndSites) {
  const Skeleton& s = canonical_skeleton();
  EXPECT_NO_THROW(s.validate());
  ASSERT_EQ(s.joint_count(), 24);
  int ends = 0;
  for (int i = 0; i < s.joint_count(); ++i) ends += s.is_end_site[i];
  EXPECT_EQ(ends, 5);
  for (int j = 0; j < kCanonicalJointCount; ++j) {
    const int i = canonical_skeleton_index(j);
    EXPECT_EQ(s.names[i], canonical_joint_names()[j]);
    EXPECT_EQ(canonical_joint_of_skeleton_index(i), j);
  }
  EXPECT_EQ(canonical_joint_of_skeleton_index(s.find("ltoes_end")), -1);
  EXPECT_NEAR(s.offsets[canonical_skeleton_index(kLTibia)].y, -0.420304f, 1e-6f);
}

TEST(JointMaps, EveryShippedMapParses) {
  for (const char* name : {"cmu16_retargeted", "style100", "cgspeed", "imusim"}) {
    const JointMap m = load_joint_map(map_dir() / (std::string(name) + ".json"));
    EXPECT_EQ(m.name, name);
    for (const std::string& s : m.source_joint) EXPECT_FALSE(s.empty());
  }
  const JointMap id = load_joint_map(map_dir() / "cmu16_retargeted.json");
  EXPECT_EQ(id.source_joint, identity_joint_map().source_joint);
}

void expect_error(const std::string& json, const std::string& fragment) {
  try {
    parse_joint_map(json, "bad.json");
    FAIL() << "expected InputError for " << json;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bad.json"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(JointMaps, BadMapsNameTheField) {
  expect_error("{", "bad.json:1:2: invalid JSON");
  expect_error("{\n  \"format\": \"crowdsynth-joint-map\"\n  \"version\": 1}", "bad.json:3:11: invalid JSON");
  // A number beyond double (out_of_range.406, not a parse_error) escaped as a non-InputError.
  expect_error(R"({"format":"crowdsynth-joint-map","version":1e999})", "bad.json: invalid JSON (number overflow");
  expect_error("[]", "object");
  expect_error(R"({"format":"x","version":1,"name":"a","joints":{}})", "format");
  expect_error(R"({"format":"crowdsynth-joint-map","version":2,"name":"a","joints":{}})",
               "version");
  expect_error(R"({"format":"crowdsynth-joint-map","version":1,"joints":{}})", "name");
  expect_error(R"({"format":"crowdsynth-joint-map","version":1,"name":"a","joints":{}})",
               "joints.pelvis");
  expect_error(R"({"format":"crowdsynth-joint-map","version":1,"name":"a","joints":{"hips":"x"}})",
               "joints.hips");
  nlohmann::json j =
      nlohmann::json::parse(R"({"format":"crowdsynth-joint-map","version":1,"name":"a"})");
  for (std::string_view n : canonical_joint_names()) j["joints"][std::string(n)] = std::string(n);
  j["joints"]["rfemur"] = "lfemur";
  expect_error(j.dump(), "already used");
  j["joints"]["rfemur"] = 3;
  expect_error(j.dump(), "joints.rfemur");
}

TEST(CanonicalSkeletonRealData, OffsetsMatch16_15) {
  CROWDSYNTH_REQUIRE_MOCAP(dir);
  const BvhClip clip = load_bvh(dir / "lasagnaphil-gengine_cmu16-retargeted-30fps/16_15_walk.bvh");
  const Skeleton file = skeleton_from_bvh(clip);
  const Skeleton& s = canonical_skeleton();
  ASSERT_EQ(file.joint_count(), s.joint_count());
  for (int i = 0; i < s.joint_count(); ++i) {
    EXPECT_EQ(file.names[i], s.names[i]);
    EXPECT_EQ(file.parents[i], s.parents[i]);
    EXPECT_LT(glm::length(file.offsets[i] - s.offsets[i]), 1e-6f) << s.names[i];
  }
}

// Each shipped map resolves on a clip of its family; the wrong family is an InputError.
TEST(CanonicalSkeletonRealData, MapsResolveOnTheirFamilies) {
  CROWDSYNTH_REQUIRE_MOCAP(dir);
  const std::pair<const char*, const char*> cases[] = {
      {"cmu16_retargeted", "lasagnaphil-gengine_cmu16-retargeted-30fps/16_58_walk.bvh"},
      {"style100", "buttercutter-RSMT_100STYLE/rushed_reference.bvh"},
      {"cgspeed", "yuki-koyama-bvh11/131_01.bvh"},
      {"imusim", "martinling-imusim/16_15.bvh"},
  };
  for (const auto& [map, file] : cases) {
    SCOPED_TRACE(map);
    const JointMap m = load_joint_map(map_dir() / (std::string(map) + ".json"));
    const BvhClip clip = load_bvh(dir / file);
    const RetargetRig rig = make_retarget_rig(clip, m);
    // Every family faces +Z in its rest pose (left hip at +X): the facing correction is identity.
    EXPECT_GT(std::abs(rig.facing.w), 1.0 - 1e-6);
    EXPECT_GT(rig.scale, 0.8);
    EXPECT_LT(rig.scale, 1.2);
    const JointMap wrong = load_joint_map(
        map_dir() /
        (std::string(std::string(map) == "style100" ? "imusim" : "style100") + ".json"));
    EXPECT_THROW(make_retarget_rig(clip, wrong), InputError);
  }
}

}  // namespace
}  // namespace crowdsynth::learn
