// Character files (io/character_file.h): a good file loads and retargets, built-in names and
// relative paths resolve, and every malformed file of tests/bad_inputs/character (EXPECTED.txt:
// file, text, defect) is one InputError naming the file and the problem.
#include "io/character_file.h"

#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "base/input_error.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

// The canonical topology (as learning/canonical_skeleton.cpp, without end sites), metres.
Skeleton canonical() {
  Skeleton s;
  auto add = [&](const std::string& name, const std::string& parent, glm::vec3 offset) {
    s.names.push_back(name);
    s.parents.push_back(parent.empty() ? -1 : s.find(parent));
    s.offsets.push_back(offset);
    s.is_end_site.push_back(0);
  };
  add("pelvis", "", {0, 0.87f, 0});
  for (const std::string p : {"l", "r"}) {
    const float x = p == "l" ? 1.0f : -1.0f;
    add(p + "femur", "pelvis", {0.1145f * x, 0, 0});
    add(p + "tibia", p + "femur", {0, -0.4203f, 0});
    add(p + "foot", p + "tibia", {0, -0.3993f, 0});
    add(p + "toes", p + "foot", {0, 0, 0.1178f});
  }
  add("thorax", "pelvis", {0, 0.1126f, -0.05f});
  add("head", "thorax", {0, 0.438f, 0});
  s.validate();
  return s;
}

std::filesystem::path corpus_dir() {
  return test::source_dir() / "tests" / "bad_inputs" / "character";
}

TEST(CharacterFile, GoodFileLoadsAndRetargets) {
  const std::string text = R"({"name": "legs", "gltf": "tiny_legs.gltf", "scale": 2,
    "joint_map": {"pelvis": "hips", "lfemur": "legL", "lfoot": "footL", "rfemur": "legR", "rfoot": "footR",
                  "thorax": "chest"}})";
  const std::filesystem::path path = test::scratch_dir("character_file") / "legs.json";
  std::filesystem::copy_file(corpus_dir() / "tiny_legs.gltf",
                             path.parent_path() / "tiny_legs.gltf");
  std::ofstream(path) << text;
  const CharacterFile f = load_character_file(path);
  EXPECT_EQ(f.name, "legs");
  EXPECT_EQ(f.scale, 2.0f);
  EXPECT_EQ(f.gltf, path.parent_path() / "tiny_legs.gltf");
  EXPECT_EQ(f.joint_map.pairs.size(), 6u);
  const LoadedCharacter c = load_character_body(path, canonical(), 0.08f);
  EXPECT_TRUE(c.texture.empty());
  // Scaled by 2: the thigh-to-ankle chain (0.8 units) is 1.6 m; canonical 0.82 m.
  const float leg =
      glm::length(c.body.skeleton.offsets[2]) + glm::length(c.body.skeleton.offsets[3]);
  EXPECT_NEAR(leg, 1.6f, 1e-4f);
  EXPECT_EQ(c.body.driven[canonical().find("ltibia")], -1);
}

TEST(CharacterFile, NamesAndPathsResolve) {
  EXPECT_EQ(resolve_character("knight", "/somewhere", "s.json: groups[0].character"),
            test::source_dir() / "assets" / "characters" / "knight.json");
  EXPECT_EQ(resolve_character("chars/k.json", "/scenes", "x"),
            std::filesystem::path("/scenes/chars/k.json"));
  try {
    resolve_character("dragon", "/scenes", "s.json: groups[2].character");
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "s.json: groups[2].character: unknown built-in character 'dragon'"),
              std::string::npos)
        << e.what();
  }
}

TEST(CharacterFile, EveryCorpusFileIsRejectedWithFileAndReason) {
  // EXPECTED.txt: file, text the message must contain, defect.
  for (const test::CorpusCase& c : test::corpus_cases(corpus_dir(), ".json", 3, 16)) {
    const std::filesystem::path& path = c.path;
    const std::string& name = c.name;
    SCOPED_TRACE(name);
    try {
      load_character_body(path, canonical(), 0.08f);
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      // The message names the character file, or the glTF it names (its own errors).
      EXPECT_TRUE(msg.find(name) != std::string::npos || msg.find(".gltf") != std::string::npos ||
                  msg.find(".glb") != std::string::npos)
          << msg;
      EXPECT_NE(msg.find(c.fields[1]), std::string::npos) << msg;
    }
  }
}

}  // namespace
}  // namespace crowdsynth
