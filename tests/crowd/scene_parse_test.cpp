// Scene files: every shipped scene loads and sets up; every malformed scene in
// tests/bad_inputs/scene/ is rejected with an InputError naming the file and the field
// (EXPECTED.txt); random truncations of a good scene never crash the parser.
#include <algorithm>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "base/input_error.h"
#include "crowd/crowd_setup.h"
#include "crowd_test_util.h"

namespace crowdsynth {
namespace {

TEST(SceneParse, EveryShippedSceneLoadsAndSetsUp) {
  const std::vector<std::string> names = {"default", "march", "following", "crossing", "emotions", "folk-dance", "stadium"};
  for (const std::string& name : names) {
    SCOPED_TRACE(name);
    const Scene s = test::shipped_scene(name);
    EXPECT_EQ(s.name, name);
    const CrowdSetup setup = make_crowd_setup(s, test::default_model());
    EXPECT_EQ(setup.count(), s.count());
    for (const CharacterControl& c : setup.controls) {
      EXPECT_TRUE(std::isfinite(c.position.x) && std::isfinite(c.position.y) && std::isfinite(c.heading));
      EXPECT_GT(c.cadence_hz, 0.0f);
    }
  }
  EXPECT_EQ(test::shipped_scene("march").count(), 1000);
  EXPECT_GE(test::shipped_scene("stadium").count(), 10000);
  const int d = test::shipped_scene("default").count();
  EXPECT_GE(d, 100);
  EXPECT_LE(d, 200);
}

TEST(SceneParse, ValuesArriveWhereTheyBelong) {
  const Scene s = test::scene_from(R"({"duration": 12.5, "seed": 9, "dt": 0.02,
    "navigation": {"goal_gain": 0.7, "sigma_phi_deg": 30, "steer_hz": 15},
    "groups": [{"count": 3, "style": {"straight": 1, "angry": 3}, "heading": 90,
                "placement": {"pattern": "grid", "spacing": [2, 3], "columns": 3},
                "goals": [[1, 2], [3, 4]], "loop": true,
                "emotions": [{"at": 2, "over": 4, "style": "elated"}],
                "coupling": {"topology": "ring", "gain": 7}}],
    "coupling": {"radius": 2.5, "gain": 0.4, "pairs": [[0, 2, 3.5]]}})");
  EXPECT_DOUBLE_EQ(s.duration, 12.5);
  EXPECT_EQ(s.seed, 9u);
  EXPECT_DOUBLE_EQ(s.dt, 0.02);
  EXPECT_FLOAT_EQ(s.navigation.goal_gain, 0.7f);
  EXPECT_NEAR(s.navigation.sigma_phi, 30.0 * M_PI / 180.0, 1e-6);
  EXPECT_FLOAT_EQ(s.navigation.steer_hz, 15.0f);
  const SceneGroup& g = s.groups[0];
  const int straight = test::default_model().find_style("straight"), angry = test::default_model().find_style("angry");
  EXPECT_FLOAT_EQ(g.blend[size_t(straight)], 0.25f);
  EXPECT_FLOAT_EQ(g.blend[size_t(angry)], 0.75f);
  EXPECT_NEAR(g.heading, M_PI / 2, 1e-6);
  EXPECT_EQ(g.placement.spacing, glm::vec2(2, 3));
  ASSERT_EQ(g.goals.size(), 2u);
  EXPECT_TRUE(g.loop);
  ASSERT_EQ(g.emotions.size(), 1u);
  EXPECT_DOUBLE_EQ(g.emotions[0].over, 4.0);
  EXPECT_EQ(g.coupling.topology, GroupTopology::Ring);
  ASSERT_EQ(s.coupling.pairs.size(), 1u);
  EXPECT_FLOAT_EQ(s.coupling.pairs[0].gain, 3.5f);
  EXPECT_EQ(s.turn_left, test::default_model().find_style("veer_left"));
}

TEST(SceneParse, CameraKeysAndFollowArriveWhereTheyBelong) {
  const char* group = R"("groups": [{"count": 3, "style": "straight", "placement": {"pattern": "line", "from": [0, 0], "to": [4, 0]}}])";
  const Scene plain = test::scene_from(std::string(R"({"duration": 5, "camera": {"keys": [{"t": 0, "position": [0, 5, -9], "target": [0, 1, 0]}]}, )") + group + "}");
  EXPECT_EQ(plain.camera.interpolation, CameraInterpolation::Linear) << "the original format stays linear";
  EXPECT_FALSE(plain.camera.follow);
  ASSERT_EQ(plain.camera.keys.size(), 1u);
  EXPECT_EQ(plain.camera.keys[0].fov_y_degrees, 40.0f);
  const Scene smooth = test::scene_from(std::string(R"({"duration": 5, "camera": {"interpolation": "smooth", "keys": [
      {"t": 0, "position": [0, 5, -9], "target": [0, 1, 0], "fov": 30},
      {"t": 2, "position": [3, 5, -9], "target": [0, 1, 0], "fov": 50}]}, )") + group + "}");
  EXPECT_EQ(smooth.camera.interpolation, CameraInterpolation::Smooth);
  ASSERT_EQ(smooth.camera.keys.size(), 2u);
  EXPECT_EQ(smooth.camera.keys[1].fov_y_degrees, 50.0f);
  EXPECT_EQ(smooth.camera.keys[1].position, glm::vec3(3, 5, -9));
  const Scene follow = test::scene_from(std::string(R"({"duration": 5, "camera": {"follow": {"character": 2,
      "offset": [1, 2, -3], "target_height": 0.8, "smoothing": 1.5, "fov": 55}}, )") + group + "}");
  EXPECT_TRUE(follow.camera.follow);
  EXPECT_TRUE(follow.camera.keys.empty());
  EXPECT_EQ(follow.camera.follow_spec.character, 2);
  EXPECT_EQ(follow.camera.follow_spec.offset, glm::vec3(1, 2, -3));
  EXPECT_FLOAT_EQ(follow.camera.follow_spec.target_height, 0.8f);
  EXPECT_FLOAT_EQ(follow.camera.follow_spec.smoothing, 1.5f);
  EXPECT_FLOAT_EQ(follow.camera.follow_spec.fov_y_degrees, 55.0f);
}

// "$schema" (the JSON Schema an editor checks the file against, docs/scene.schema.json) is
// accepted at the top level when it is a string, ignored, and refused anywhere else.
TEST(SceneParse, SchemaReferenceIsAcceptedAndIgnored) {
  const std::string group = R"("groups": [{"count": 2, "style": "straight", "placement": {"pattern": "grid"}}])";
  const Scene with = test::scene_from(R"({"$schema": "../../docs/scene.schema.json", "duration": 5, )" + group + "}");
  const Scene without = test::scene_from(R"({"duration": 5, )" + group + "}");
  EXPECT_EQ(with.count(), without.count());
  EXPECT_EQ(with.duration, without.duration);
  auto error_of = [](const std::string& json) -> std::string {
    try {
      (void)test::scene_from(json);
    } catch (const InputError& e) {
      return e.what();
    }
    return "accepted";
  };
  EXPECT_EQ(error_of(R"({"$schema": null, "duration": 5, )" + group + "}"),
            "test.json: $schema: expected a string, got null");
  EXPECT_EQ(error_of(R"({"duration": 5, "groups": [{"$schema": "x", "count": 2, "style": "straight",
                        "placement": {"pattern": "grid"}}]})")
                .rfind("test.json: groups[0].$schema: unknown field", 0),
            0u);
}

std::filesystem::path corpus_dir() { return test::source_dir() / "tests" / "bad_inputs" / "scene"; }

TEST(SceneParse, EveryCorpusFileIsRejectedWithFileFieldAndReason) {
  // EXPECTED.txt: file, text the message must contain, defect.
  for (const test::CorpusCase& c : test::corpus_cases(corpus_dir(), ".json", 3, 30)) {
    const std::filesystem::path& path = c.path;
    const std::string& name = c.name;
    SCOPED_TRACE(name);
    try {
      const Scene s = load_scene(path, style_names(test::default_model()));
      (void)make_crowd_setup(s, test::default_model());  // placement errors surface here
      ADD_FAILURE() << "accepted";
    } catch (const InputError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind(path.string() + ":", 0), 0u) << msg;
      EXPECT_NE(msg.find(c.fields[1]), std::string::npos) << msg;
    }
  }
}

TEST(SceneParse, TruncationsNeverCrash) {
  std::ifstream in(test::source_dir() / "assets" / "scenes" / "default.json");
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  int rejected = 0;
  for (size_t n = 0; n < text.size(); n += 7) {
    try {
      (void)test::scene_from(text.substr(0, n));
    } catch (const InputError&) {
      ++rejected;
    }
  }
  EXPECT_EQ(rejected, int((text.size() + 6) / 7));  // a prefix is never a whole scene
}

// The nearest start-position distance within each group of a set-up scene.
std::vector<float> nearest_in_groups(const Scene& scene) {
  const CrowdSetup setup = make_crowd_setup(scene, test::default_model());
  std::vector<float> nearest(scene.groups.size(), 1e9f);
  for (size_t a = 0; a < setup.controls.size(); ++a)
    for (size_t b = a + 1; b < setup.controls.size(); ++b)
      if (setup.group_of[a] == setup.group_of[b])
        nearest[size_t(setup.group_of[a])] =
            std::min(nearest[size_t(setup.group_of[a])],
                     glm::length(setup.controls[a].position - setup.controls[b].position));
  return nearest;
}

TEST(SceneParse, AGrownSceneKeepsEveryPlacementsSpacing) {
  // A line, a ring of walkers on its circle, a random rectangle, a grid and fixed points, grown
  // about 5x: each group's nearest neighbours stay as far apart (the line and ring used to keep
  // their length, squeezing 5x as many walkers onto them; a random rectangle packed them 5x as
  // densely, or refused them where they did not fit: the default scene at --count 1500).
  const Scene s = test::scene_from(R"({"duration": 10, "seed": 3, "groups": [
    {"count": 8, "style": "straight", "behaviour": "follow_chain", "heading": 90,
     "placement": {"pattern": "line", "from": [0, 0], "to": [-10.5, 0]}, "goals": [[20, 0]]},
    {"count": 12, "style": "elated", "behaviour": "circle", "heading": "tangent",
     "placement": {"pattern": "ring", "center": [30, 30], "radius": 3.5},
     "circle": {"center": [30, 30], "radius": 3.5}},
    {"count": 20, "style": "straight", "placement": {"pattern": "random", "center": [-40, 0], "size": [12, 5]}},
    {"count": 16, "style": "straight", "placement": {"pattern": "grid", "center": [0, -40], "spacing": 1.5}},
    {"count": 2, "style": "straight", "placement": {"pattern": "points", "points": [[60, 0], [62, 0]]}}]})");
  Scene grown = s;
  scale_scene(grown, 5 * s.count());
  EXPECT_EQ(grown.groups[0].count, 40);
  EXPECT_EQ(grown.groups[4].count, 2);
  const std::vector<float> before = nearest_in_groups(s), after = nearest_in_groups(grown);
  for (size_t g = 0; g < before.size(); ++g) {
    SCOPED_TRACE(g);
    // The random rectangle's rejection sampling keeps 2.2 body radii at its density either way.
    EXPECT_GE(after[g], (g == 2 ? 0.8f : 0.999f) * std::min(before[g], 2.2f * s.body_radius));
  }
  // The ring's walkers keep walking on the ring they start on.
  EXPECT_FLOAT_EQ(grown.groups[1].circle.radius, grown.groups[1].placement.radius);
  EXPECT_NEAR(grown.groups[1].placement.radius, 3.5f * 60.0f / 12.0f, 1e-4f);
  // A shrunk scene leaves every placement as it was.
  Scene shrunk = s;
  scale_scene(shrunk, s.count() / 2);
  EXPECT_EQ(shrunk.groups[0].placement.to, s.groups[0].placement.to);
  EXPECT_EQ(shrunk.groups[1].placement.radius, s.groups[1].placement.radius);
}

TEST(SceneParse, MissingFileNamesThePath) {
  try {
    (void)load_scene("/nonexistent/scene.json", {"straight"});
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/scene.json: the scene file does not exist"), std::string::npos);
  }
}

}  // namespace
}  // namespace crowdsynth
