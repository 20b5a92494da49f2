#pragma once
// A crowd scene: who walks where, in which style, coupled to whom, seen from where, for how
// long. Read from JSON (docs/scenes.md) by load_scene/parse_scene, which validate every field and
// throw InputError naming the file and the field ("crossing.json: groups[1].goal: ..."). Style
// names are resolved against the model the scene runs on, so parsing needs its style names.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "crowd/camera_path.h"
#include "crowd/navigation.h"

namespace crowdsynth {

enum class PlacementPattern { Grid, Ring, Line, Random, Points };

struct ScenePlacement {
  PlacementPattern pattern = PlacementPattern::Grid;
  glm::vec2 center{0.0f};
  int columns = 0;                  // grid: 0 = ceil(sqrt(count))
  glm::vec2 spacing{1.5f, 1.5f};    // grid: metres across (x) and along (z)
  float radius = 5.0f;              // ring
  glm::vec2 from{0.0f}, to{10.0f, 0.0f};  // line
  glm::vec2 size{10.0f, 10.0f};     // random: rectangle around center
  std::vector<glm::vec2> points;    // points: one per character
  float jitter = 0.0f;              // metres, uniform +-jitter/2 added to every position
};

enum class HeadingMode { Fixed, ToGoal, Tangent };  // tangent: along the ring/circle

enum class Behaviour { Walk, FollowChain, FollowLeader, Circle };

// What a walker does at its last goal (not on a looping route): stop and stand on it, or walk on
// in its last direction.
enum class ArrivalMode { Stop, Continue };

struct FollowSpec {
  float distance = 1.5f;  // d*, metres
  float kappa = 1.0f;     // gain of w0 = w_nom clamp(1 + kappa (d - d*) / d*, g_min, g_max)
  float min_factor = 0.5f, max_factor = 1.6f;
};

struct CircleSpec {
  glm::vec2 center{0.0f};
  float radius = 5.0f;
  float direction = 1.0f;    // +1: heading increases along the circle, -1: decreases
  float radial_gain = 1.0f;  // 1/m: steering back onto the circle
};

// A change of the group's base style: from the blend in force at `at` to `blend`, linearly over
// `over` seconds (the paper's w = mu w^a + (1 - mu) w^b with mu linear in time).
struct EmotionKey {
  double at = 0.0, over = 1.0;
  std::vector<float> blend;  // one weight per model style
};

enum class GroupTopology { None, Complete, Ring, Random };

struct GroupCoupling {
  GroupTopology topology = GroupTopology::None;
  int degree = 6;      // random: edges drawn per member
  float gain = 1.0f;   // 1/s, effective between-character coupling per edge
};

struct SceneGroup {
  std::string name;
  int count = 1;
  ScenePlacement placement;
  HeadingMode heading_mode = HeadingMode::Fixed;
  float heading = 0.0f;                // radians, Fixed
  std::vector<float> blend;            // base style blend, one weight per model style
  std::vector<EmotionKey> emotions;    // sorted by `at`, non-overlapping
  Behaviour behaviour = Behaviour::Walk;
  std::vector<glm::vec2> goals;        // waypoints; empty: walk on
  bool goals_relative = false;         // goals are offsets from each character's start
  bool loop = false;                   // cycle through the waypoints
  ArrivalMode on_arrival = ArrivalMode::Stop;
  FollowSpec follow;
  CircleSpec circle;
  GroupCoupling coupling;
  float cadence_jitter = 0.0f;         // relative, uniform +-jitter around the style cadence
  float phase_spread = 1.0f;           // initial gait phases uniform in [0, spread)
  // Style jitter (seeded): each character mixes up to this fraction of one other model style,
  // drawn per character (turn styles excluded), into the group's blend: w = (1 - a) w_group + a e_k,
  // a uniform in [0, style_jitter]. 0 = every member walks exactly the group's blend.
  float style_jitter = 0.0f;
  // Look (docs/scenes.md "Characters"): the body the group wears, "" = the procedural humanoid;
  // otherwise a built-in name ("knight") or a character .json path relative to the scene file,
  // resolved by whoever builds the crowd (io/character_file.h resolve_character).
  std::string character;
  float height_scale = 1.0f;           // mean size factor of the group's characters
  float height_jitter = 0.0f;          // relative, uniform +-jitter around height_scale (seeded)
  float width_jitter = 0.0f;           // relative, uniform +-jitter of the lateral size (seeded)
};

struct CouplingPair {
  int a = 0, b = 0;
  float gain = 1.0f;
};

struct SceneCoupling {
  float radius = 0.0f;        // metres; 0 = no neighbour coupling
  float gain = 0.5f;          // 1/s per neighbour edge
  double rebuild_every = 0.5; // seconds between graph rebuilds
  // Seconds over which every coupling weight fades in from 0 (smoothstep) at the start. Switched
  // on at full strength, coupling yanks the phases of characters that start out of step, and the
  // gait runs up to several times too fast or too slow for the first steps: planted feet slid by
  // 120 mm (march) and 171 mm (folk-dance) in one step, against 16 and 7 mm
  // uncoupled (first 0.2 s) and 16 and 14 mm with the 1 s ramp (first 2 s).
  // 0 = full strength from the start.
  double ramp = 1.0;
  std::vector<CouplingPair> pairs;
};

// The scene's camera (crowd/camera_path.h): keys (interpolated linearly or smoothly), a
// character to follow, or neither (the renderer frames the crowd's centroid).
struct SceneCamera {
  std::vector<CameraKey> keys;  // empty: no keys
  CameraInterpolation interpolation = CameraInterpolation::Linear;
  bool follow = false;          // follow_spec is in use (keys are then empty)
  CameraFollowSpec follow_spec;
};

struct Scene {
  std::string source;         // file name for messages
  std::filesystem::path directory;  // the scene file's folder (load_scene), for relative paths
  std::string name;
  double duration = 20.0;     // seconds
  uint64_t seed = 1;
  double dt = 1.0 / 60.0;     // simulation step, seconds
  float body_radius = 0.25f;  // metres: collisions are pairs closer than 2 body radii
  float arrival_radius = 1.0f;
  NavigationParams navigation;
  std::vector<SceneGroup> groups;
  std::vector<CircleObstacle> circles;
  std::vector<SegmentObstacle> segments;
  SceneCoupling coupling;
  int turn_left = -1, turn_right = -1;  // model styles blended in for turns (-1: none)
  SceneCamera camera;                   // no keys and no follow: frame the crowd
  int count() const;
};

// Parses scene JSON text. `source` names the file in messages; `styles` are the model's style
// names (in model order). Throws InputError for malformed JSON ("file:line:column: invalid
// JSON (...)"), unknown or misspelled fields, wrong types, out-of-range values and unknown style
// names. A top-level "$schema" string (the JSON Schema editors check the file against,
// docs/scene.schema.json) is accepted and ignored.
Scene parse_scene(const std::string& text, const std::string& source, const std::vector<std::string>& styles);
Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& styles);

// Scales every group's count by total / scene.count() (at least 1 per group; `points`
// placements keep their count) and drops explicit pairs that fall out of range. A group that
// grows keeps its placement's spacing (a line longer beyond `to`, a ring and the circle its
// walkers walk wider, a random rectangle larger; a grid adds rows), so it is not squeezed.
void scale_scene(Scene& scene, int total);

// Limits (the parser rejects larger values): 1,000,000 characters, 1 h, 10,000 obstacles.
inline constexpr int kMaxSceneCharacters = 1000000;

}  // namespace crowdsynth
