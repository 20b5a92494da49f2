// Recorded bodies (crowd/scene_bodies.h, state format version 2): a scene's bodies -> what a state
// file records -> the bodies render --state rebuilds are the same bodies (types, fingerprints,
// meshes, per-character sizes); the body fingerprint changes with any value a body is drawn or
// posed with; a changed or missing character file is refused naming the body type and file. Uses
// the small valid character tests/bad_inputs/character/tiny_legs.gltf (no ../shared needed).
#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>

#include <gtest/gtest.h>

#include "anim/humanoid_mesh.h"
#include "base/input_error.h"
#include "crowd/scene_bodies.h"
#include "crowd_test_util.h"

namespace crowdsynth {
namespace {

void write_character(const std::filesystem::path& path, const std::string& extra) {
  const std::filesystem::path gltf =
      test::source_dir() / "tests" / "bad_inputs" / "character" / "tiny_legs.gltf";
  std::ofstream(path) << "{\"gltf\": \"" << gltf.string() << "\", " << extra
                      << "\"joint_map\": {\"pelvis\": \"hips\", \"lfemur\": \"legL\", \"lfoot\": "
                         "\"footL\", \"rfemur\": \"legR\", \"rfoot\": \"footR\", \"thorax\": "
                         "\"chest\"}}";
}

Scene tiny_scene(const std::filesystem::path& character) {
  return test::scene_from(R"({"name": "b", "duration": 1, "seed": 4, "groups": [
    {"name": "tiny", "count": 2, "character": ")" +
                          character.string() +
                          R"(", "style": "straight", "height_jitter": 0.2,
     "placement": {"pattern": "line", "from": [-1, 0], "to": [1, 0]}},
    {"name": "walkers", "count": 3, "style": "straight", "height_scale": 1.1, "width_jitter": 0.3,
     "placement": {"pattern": "line", "from": [-1, -2], "to": [1, -2]}}]})");
}

std::string message_of(const CrowdStateBodies& rec, const SynergyModel& model,
                       const SkinnedMesh& humanoid) {
  try {
    make_recorded_bodies(rec, model, humanoid, "s.state");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SceneBodies, RecordedBodiesRebuildTheSceneBodies) {
  const std::filesystem::path dir = test::scratch_dir("scene_bodies_recorded");
  const std::filesystem::path character = dir / "tiny.json";
  write_character(character, "");
  const SynergyModel& model = test::default_model();
  const SkinnedMesh humanoid = make_humanoid_mesh(model.skeleton);
  const SceneBodies bodies = make_scene_bodies(tiny_scene(character), model, humanoid);
  ASSERT_EQ(bodies.bodies.types.size(), 2u);
  const CrowdStateBodies rec = record_bodies(bodies);
  ASSERT_EQ(rec.files.size(), 1u);
  EXPECT_EQ(rec.files[0].path, std::filesystem::weakly_canonical(character).string());
  EXPECT_EQ(rec.files[0].body_fingerprint, body_type_fingerprint(bodies, 1));
  ASSERT_EQ(rec.characters.size(), 5u);
  EXPECT_EQ(rec.characters[0].type, 1u);
  EXPECT_EQ(rec.characters[4].type, 0u);
  EXPECT_NE(rec.characters[0].height_scale, rec.characters[1].height_scale);  // jittered
  EXPECT_NE(rec.characters[2].width_scale, 1.0f);

  const SceneBodies back = make_recorded_bodies(rec, model, humanoid, "s.state");
  ASSERT_EQ(back.bodies.types.size(), 2u);
  for (size_t t = 0; t < 2; ++t) {
    EXPECT_EQ(body_type_fingerprint(back, t), body_type_fingerprint(bodies, t));
    EXPECT_EQ(back.meshes[t].positions, bodies.meshes[t].positions);
    EXPECT_EQ(back.bodies.types[t].inverse_bind, bodies.bodies.types[t].inverse_bind);
    EXPECT_EQ(back.bodies.types[t].root_height_offset, bodies.bodies.types[t].root_height_offset);
  }
  ASSERT_EQ(back.bodies.characters.size(), 5u);
  for (size_t c = 0; c < 5; ++c) {
    EXPECT_EQ(back.bodies.characters[c].type, bodies.bodies.characters[c].type);
    EXPECT_EQ(back.bodies.characters[c].height_scale, bodies.bodies.characters[c].height_scale);
    EXPECT_EQ(back.bodies.characters[c].width_scale, bodies.bodies.characters[c].width_scale);
  }
  back.bodies.validate(model.skeleton, 5);

  // An edit that leaves the body as it was still loads; another scale or no file is refused.
  write_character(character, "\"scale\": 1.0,\n ");
  EXPECT_EQ(message_of(rec, model, humanoid), "");
  write_character(character, "\"scale\": 0.9, ");
  const std::string changed = message_of(rec, model, humanoid);
  EXPECT_EQ(changed.rfind("s.state: character files: body type 1 (" + rec.files[0].path + "): ", 0),
            0u)
      << changed;
  EXPECT_NE(changed.find("the character has changed since the recording"), std::string::npos)
      << changed;
  std::filesystem::remove(character);
  EXPECT_NE(message_of(rec, model, humanoid).find("the character file is missing"),
            std::string::npos);
}

TEST(SceneBodies, FingerprintChangesWithEveryPartOfTheBody) {
  const std::filesystem::path dir = test::scratch_dir("scene_bodies_fingerprint");
  write_character(dir / "tiny.json", "");
  const SynergyModel& model = test::default_model();
  const SceneBodies bodies =
      make_scene_bodies(tiny_scene(dir / "tiny.json"), model, make_humanoid_mesh(model.skeleton));
  const uint64_t base = body_type_fingerprint(bodies, 1);
  EXPECT_NE(base, body_type_fingerprint(bodies, 0));
  auto nudge = [](float& v) { v = std::nextafter(v, 1e9f); };
  std::vector<std::function<void(SceneBodies&)>> edits = {
      [&](SceneBodies& b) { nudge(b.bodies.types[1].skeleton.offsets[1].y); },
      [&](SceneBodies& b) { nudge(b.bodies.types[1].inverse_bind[0][3][1]); },
      [&](SceneBodies& b) { nudge(b.bodies.types[1].root_height_offset); },
      [&](SceneBodies& b) { nudge(b.bodies.types[1].root_height_scale); },
      [&](SceneBodies& b) { nudge(b.meshes[1].positions.back().x); },
      [&](SceneBodies& b) { nudge(b.meshes[1].normals[0].z); },
      [&](SceneBodies& b) { nudge(b.meshes[1].weights[0].x); },
      [&](SceneBodies& b) { nudge(b.meshes[1].colors[0].w); },
      [&](SceneBodies& b) { std::swap(b.meshes[1].indices[0], b.meshes[1].indices[1]); },
      [&](SceneBodies& b) { b.meshes[1].joints[0].x ^= 1; },
      [&](SceneBodies& b) { nudge(b.textures[1].factor.g); },
      [&](SceneBodies& b) { b.textures[1].rgba.push_back(7); },
  };
  for (size_t i = 0; i < edits.size(); ++i) {
    SceneBodies copy = bodies;
    edits[i](copy);
    EXPECT_NE(body_type_fingerprint(copy, 1), base) << "edit " << i;
  }
  const SceneBodies same = bodies;
  EXPECT_EQ(body_type_fingerprint(same, 1), base);
}

}  // namespace
}  // namespace crowdsynth
