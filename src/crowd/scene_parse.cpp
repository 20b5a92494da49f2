// Scene JSON -> Scene, validating every field (see scene.h and docs/scenes.md).
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "base/input_error.h"
#include "crowd/scene.h"
#include "io/input_file.h"
#include "io/readable_number.h"
#include "io/strict_json.h"

namespace crowdsynth {
namespace {

using nlohmann::json;

constexpr double kMaxDuration = 3600.0;
constexpr size_t kMaxObstacles = 10000;
constexpr float kMaxCoordinate = 1.0e5f;  // metres

std::string type_name(const json& j) {
  if (j.is_object()) return "an object";
  if (j.is_array()) return "an array";
  if (j.is_string()) return "a string";
  if (j.is_boolean()) return "a boolean";
  if (j.is_number()) return "a number";
  return "null";
}

// A JSON value with the path that reached it, for messages.
class Node {
 public:
  Node(const json& j, std::string path, const std::string& source) : j_(j), path_(std::move(path)), source_(source) {}

  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(source_ + ": " + (path_.empty() ? std::string("top level") : path_) + ": " + what);
  }
  const json& raw() const { return j_; }
  const std::string& path() const { return path_; }

  // Object access; `allowed` lists every key this object may have (others are errors).
  void require_object(std::initializer_list<const char*> allowed) const {
    if (!j_.is_object()) fail("expected an object, got " + type_name(j_));
    for (auto it = j_.begin(); it != j_.end(); ++it) {
      bool ok = false;
      for (const char* a : allowed) ok |= it.key() == a;
      if (!ok) {
        std::string list;
        for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
        child_path_fail(it.key(), "unknown field (allowed: " + list + ")");
      }
    }
  }
  bool has(const char* key) const { return j_.contains(key); }
  Node operator[](const char* key) const { return Node(j_.at(key), join(key), source_); }
  Node at(size_t i) const { return Node(j_.at(i), path_ + "[" + std::to_string(i) + "]", source_); }
  size_t array_size(size_t min, size_t max) const {
    if (!j_.is_array()) fail("expected an array, got " + type_name(j_));
    if (j_.size() < min) fail("needs at least " + std::to_string(min) + " entries, got " + std::to_string(j_.size()));
    if (j_.size() > max) fail("at most " + std::to_string(max) + " entries, got " + std::to_string(j_.size()));
    return j_.size();
  }

  double number(double lo, double hi) const {
    if (!j_.is_number()) fail("expected a number, got " + type_name(j_));
    const double v = j_.get<double>();
    if (!std::isfinite(v)) fail("must be finite");
    if (v < lo || v > hi) fail("must be in [" + fmt(lo) + ", " + fmt(hi) + "], got " + fmt(v));
    // Scene values are used as 32-bit floats: one that underflows there (sigma_d 1e-46 became 0
    // and failed later, naming no field) is refused here.
    if (v != 0.0 && std::abs(v) < double(std::numeric_limits<float>::min()))
      fail("is too small for a 32-bit float (it underflows to 0), got " + fmt(v));
    return v;
  }
  double positive(double hi) const {
    const double v = number(0.0, hi);
    if (!(v > 0.0)) fail("must be > 0, got " + fmt(v));
    return v;
  }
  int64_t integer(int64_t lo, int64_t hi) const {
    if (!j_.is_number_integer() && !j_.is_number_unsigned()) fail("expected an integer, got " + type_name(j_) +
                                                                  (j_.is_number() ? " with a fraction" : ""));
    if (j_.is_number_unsigned() && j_.get<uint64_t>() > uint64_t(INT64_MAX)) fail("is too large");
    const int64_t v = j_.get<int64_t>();
    if (v < lo || v > hi) fail("must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " + std::to_string(v));
    return v;
  }
  uint64_t unsigned_integer() const {
    if (!j_.is_number_unsigned() && !(j_.is_number_integer() && j_.get<int64_t>() >= 0))
      fail("expected a non-negative integer, got " + type_name(j_));
    return j_.get<uint64_t>();
  }
  std::string string() const {
    if (!j_.is_string()) fail("expected a string, got " + type_name(j_));
    return j_.get<std::string>();
  }
  bool boolean() const {
    if (!j_.is_boolean()) fail("expected true or false, got " + type_name(j_));
    return j_.get<bool>();
  }
  glm::vec2 point() const {
    if (!j_.is_array() || j_.size() != 2) fail("expected [x, z] (two numbers)");
    return glm::vec2(float(at(0).number(-kMaxCoordinate, kMaxCoordinate)), float(at(1).number(-kMaxCoordinate, kMaxCoordinate)));
  }
  glm::vec3 point3() const {
    if (!j_.is_array() || j_.size() != 3) fail("expected [x, y, z] (three numbers)");
    return glm::vec3(float(at(0).number(-kMaxCoordinate, kMaxCoordinate)), float(at(1).number(-kMaxCoordinate, kMaxCoordinate)),
                     float(at(2).number(-kMaxCoordinate, kMaxCoordinate)));
  }
  template <typename E>
  E choice(std::initializer_list<std::pair<const char*, E>> options) const {
    const std::string s = string();
    std::string list;
    for (const auto& [name, value] : options) {
      if (s == name) return value;
      list += (list.empty() ? "" : ", ") + std::string(name);
    }
    fail("unknown value '" + s + "' (expected one of: " + list + ")");
  }

 private:
  std::string join(const char* key) const { return path_.empty() ? std::string(key) : path_ + "." + key; }
  [[noreturn]] void child_path_fail(const std::string& key, const std::string& what) const {
    throw InputError(source_ + ": " + (path_.empty() ? key : path_ + "." + key) + ": " + what);
  }
  static std::string fmt(double v) { return readable_number(v); }

  const json& j_;
  std::string path_;
  const std::string& source_;
};

// A style blend: a style name ("angry") or an object of weights ({"straight": 0.5, "angry": 0.5}).
std::vector<float> parse_blend(const Node& n, const std::vector<std::string>& styles) {
  std::vector<float> blend(styles.size(), 0.0f);
  auto index = [&](const std::string& name, const Node& where) {
    for (size_t s = 0; s < styles.size(); ++s)
      if (styles[s] == name) return s;
    std::string known;
    for (const std::string& s : styles) known += (known.empty() ? "" : ", ") + s;
    where.fail("unknown style '" + name + "' (the model has: " + known + ")");
  };
  if (n.raw().is_string()) {
    blend[index(n.string(), n)] = 1.0f;
    return blend;
  }
  if (!n.raw().is_object()) n.fail("expected a style name or an object of style weights, got " + type_name(n.raw()));
  if (n.raw().empty()) n.fail("needs at least one style weight");
  float total = 0.0f;
  for (auto it = n.raw().begin(); it != n.raw().end(); ++it) {
    const Node w = n[it.key().c_str()];
    const float v = float(w.number(0.0, 1.0e6));
    blend[index(it.key(), w)] += v;
    total += v;
  }
  if (!(total > 0.0f)) n.fail("style weights must not all be zero");
  for (float& b : blend) b /= total;
  return blend;
}

float radians_of(const Node& n) { return float(n.number(-3600.0, 3600.0) * std::numbers::pi / 180.0); }

ScenePlacement parse_placement(const Node& n, int count) {
  n.require_object({"pattern", "center", "columns", "spacing", "radius", "from", "to", "size", "points", "jitter"});
  if (!n.has("pattern")) n.fail("missing field 'pattern'");
  ScenePlacement p;
  p.pattern = n["pattern"].choice<PlacementPattern>({{"grid", PlacementPattern::Grid},
                                                     {"ring", PlacementPattern::Ring},
                                                     {"line", PlacementPattern::Line},
                                                     {"random", PlacementPattern::Random},
                                                     {"points", PlacementPattern::Points}});
  if (n.has("center")) p.center = n["center"].point();
  if (n.has("columns")) p.columns = int(n["columns"].integer(1, kMaxSceneCharacters));
  if (n.has("spacing")) {
    const Node s = n["spacing"];
    if (s.raw().is_number()) {
      const float v = float(s.positive(1000.0));
      p.spacing = glm::vec2(v, v);
    } else {
      p.spacing = s.point();
      if (!(p.spacing.x > 0.0f && p.spacing.y > 0.0f)) s.fail("both spacings must be > 0");
    }
  }
  if (n.has("radius")) p.radius = float(n["radius"].positive(kMaxCoordinate));
  if (n.has("from")) p.from = n["from"].point();
  if (n.has("to")) p.to = n["to"].point();
  if (n.has("size")) {
    p.size = n["size"].point();
    if (!(p.size.x > 0.0f && p.size.y > 0.0f)) n["size"].fail("both sides must be > 0");
  }
  if (n.has("jitter")) p.jitter = float(n["jitter"].number(0.0, 100.0));
  if (p.pattern == PlacementPattern::Points) {
    if (!n.has("points")) n.fail("pattern 'points' needs a 'points' array");
    const Node pts = n["points"];
    const size_t k = pts.array_size(1, kMaxSceneCharacters);
    if (int(k) != count)
      pts.fail("has " + std::to_string(k) + " points for a group of " + std::to_string(count) + " characters");
    for (size_t i = 0; i < k; ++i) p.points.push_back(pts.at(i).point());
  } else if (n.has("points")) {
    n["points"].fail("only pattern 'points' takes points");
  }
  if (p.pattern == PlacementPattern::Line && glm::length(p.to - p.from) <= 0.0f && count > 1)
    n.fail("a line needs 'from' and 'to' apart");
  return p;
}

// A group's "follow" object into `follow`: distance, gain and the cadence factor's bounds.
void parse_follow(const Node& f, FollowSpec& follow) {
  f.require_object({"distance", "kappa", "min", "max"});
  if (f.has("distance")) follow.distance = float(f["distance"].positive(100.0));
  if (f.has("kappa")) follow.kappa = float(f["kappa"].number(0.0, 100.0));
  if (f.has("min")) follow.min_factor = float(f["min"].positive(10.0));
  if (f.has("max")) follow.max_factor = float(f["max"].positive(10.0));
  if (follow.min_factor > 1.0f || follow.max_factor < 1.0f)
    f.fail("needs min <= 1 <= max (the nominal cadence must be reachable)");
}

// A group's "circle" object into `circle`.
void parse_circle(const Node& c, CircleSpec& circle) {
  c.require_object({"center", "radius", "direction", "radial_gain"});
  if (c.has("center")) circle.center = c["center"].point();
  if (c.has("radius")) circle.radius = float(c["radius"].positive(kMaxCoordinate));
  if (c.has("direction"))
    circle.direction = c["direction"].choice<float>({{"increasing", 1.0f}, {"decreasing", -1.0f}});
  if (c.has("radial_gain")) circle.radial_gain = float(c["radial_gain"].number(0.0, 100.0));
}

// A group's "emotions" array, appended to `emotions`: style changes in time order, none
// starting before the previous one has ended.
void parse_emotions(const Node& es, const std::vector<std::string>& styles, std::vector<EmotionKey>& emotions) {
  const size_t k = es.array_size(1, 1000);
  double last_end = -1.0;
  for (size_t i = 0; i < k; ++i) {
    const Node e = es.at(i);
    e.require_object({"at", "over", "style"});
    if (!e.has("at")) e.fail("missing field 'at'");
    if (!e.has("style")) e.fail("missing field 'style'");
    EmotionKey key;
    key.at = e["at"].number(0.0, kMaxDuration);
    if (e.has("over")) key.over = e["over"].positive(kMaxDuration);
    key.blend = parse_blend(e["style"], styles);
    if (key.at < last_end) e["at"].fail("starts before the previous change has ended (changes must not overlap)");
    last_end = key.at + key.over;
    emotions.push_back(std::move(key));
  }
}

// A group's "coupling" object into `coupling`, for a group of `count` characters.
void parse_group_coupling(const Node& c, int count, GroupCoupling& coupling) {
  c.require_object({"topology", "degree", "gain"});
  if (!c.has("topology")) c.fail("missing field 'topology'");
  coupling.topology = c["topology"].choice<GroupTopology>({{"none", GroupTopology::None},
                                                              {"complete", GroupTopology::Complete},
                                                              {"ring", GroupTopology::Ring},
                                                              {"random", GroupTopology::Random}});
  if (c.has("degree")) coupling.degree = int(c["degree"].integer(1, 64));
  if (c.has("gain")) coupling.gain = float(c["gain"].positive(1000.0));
  if (coupling.topology == GroupTopology::Complete && count > 64)
    c["topology"].fail("'complete' coupling is limited to groups of 64 (use 'random' for larger groups)");
}

SceneGroup parse_group(const Node& n, const std::vector<std::string>& styles) {
  n.require_object({"name", "count", "placement", "heading", "style", "emotions", "behaviour", "goal", "goals",
                    "goals_relative", "loop", "on_arrival", "follow", "circle", "coupling", "cadence_jitter", "phase_spread",
                    "style_jitter", "character", "height_scale", "height_jitter", "width_jitter"});
  SceneGroup g;
  if (n.has("name")) g.name = n["name"].string();
  if (!n.has("count")) n.fail("missing field 'count'");
  g.count = int(n["count"].integer(1, kMaxSceneCharacters));
  if (!n.has("placement")) n.fail("missing field 'placement'");
  g.placement = parse_placement(n["placement"], g.count);
  if (n.has("heading")) {
    const Node h = n["heading"];
    if (h.raw().is_string()) {
      g.heading_mode = h.choice<HeadingMode>({{"goal", HeadingMode::ToGoal}, {"tangent", HeadingMode::Tangent}});
    } else {
      g.heading = radians_of(h);
    }
  }
  if (!n.has("style")) n.fail("missing field 'style'");
  g.blend = parse_blend(n["style"], styles);
  if (n.has("behaviour"))
    g.behaviour = n["behaviour"].choice<Behaviour>({{"walk", Behaviour::Walk},
                                                    {"follow_chain", Behaviour::FollowChain},
                                                    {"follow_leader", Behaviour::FollowLeader},
                                                    {"circle", Behaviour::Circle}});
  if (n.has("goal") && n.has("goals")) n.fail("give either 'goal' or 'goals', not both");
  if (n.has("goal")) g.goals.push_back(n["goal"].point());
  if (n.has("goals")) {
    const Node gs = n["goals"];
    const size_t k = gs.array_size(1, 1000);
    for (size_t i = 0; i < k; ++i) g.goals.push_back(gs.at(i).point());
  }
  if (n.has("goals_relative")) g.goals_relative = n["goals_relative"].boolean();
  if (n.has("loop")) g.loop = n["loop"].boolean();
  if (g.loop && g.goals.size() < 2) n["loop"].fail("looping needs at least two goals");
  if (n.has("on_arrival"))
    g.on_arrival = n["on_arrival"].choice<ArrivalMode>({{"stop", ArrivalMode::Stop}, {"continue", ArrivalMode::Continue}});
  if (g.heading_mode == HeadingMode::ToGoal && g.goals.empty()) n["heading"].fail("'goal' heading needs a goal");
  if (n.has("follow")) parse_follow(n["follow"], g.follow);
  const bool follows = g.behaviour == Behaviour::FollowChain || g.behaviour == Behaviour::FollowLeader;
  if (follows && g.count < 2) n["count"].fail("following needs at least two characters (a leader and a follower)");
  if (n.has("circle")) {
    parse_circle(n["circle"], g.circle);
  } else if (g.behaviour == Behaviour::Circle) {
    n.fail("behaviour 'circle' needs a 'circle' object");
  }
  if (g.heading_mode == HeadingMode::Tangent && g.placement.pattern != PlacementPattern::Ring &&
      g.behaviour != Behaviour::Circle)
    n["heading"].fail("'tangent' heading needs a ring placement or the circle behaviour");
  if (n.has("emotions")) parse_emotions(n["emotions"], styles, g.emotions);
  if (n.has("coupling")) parse_group_coupling(n["coupling"], g.count, g.coupling);
  if (n.has("cadence_jitter")) g.cadence_jitter = float(n["cadence_jitter"].number(0.0, 0.5));
  if (n.has("phase_spread")) g.phase_spread = float(n["phase_spread"].number(0.0, 1.0));
  if (n.has("style_jitter")) g.style_jitter = float(n["style_jitter"].number(0.0, 0.5));
  if (n.has("character")) {
    g.character = n["character"].string();
    if (g.character.empty()) n["character"].fail("expected a built-in character name or a character file path");
  }
  if (n.has("height_scale")) g.height_scale = float(n["height_scale"].number(0.25, 4.0));
  if (n.has("height_jitter")) g.height_jitter = float(n["height_jitter"].number(0.0, 0.5));
  if (n.has("width_jitter")) g.width_jitter = float(n["width_jitter"].number(0.0, 0.5));
  return g;
}

void parse_navigation(const Node& n, NavigationParams& p) {
  n.require_object({"goal_gain", "avoid_gain", "predict_gain", "obstacle_gain", "sigma_phi_deg", "sigma_d",
                    "predict_sigma_phi_deg", "predict_sigma_d", "obstacle_sigma_d", "predict_radius", "horizon",
                    "max_turn_rate_deg", "cell_size", "slow_distance", "slow_time", "slow_stop", "slow_angle_deg", "slow_min", "predict_min_speed",
                    "predict_ramp", "predict_every", "steer_hz"});
  auto gain = [&](const char* k, float& v) { if (n.has(k)) v = float(n[k].number(0.0, 1000.0)); };
  auto width = [&](const char* k, float& v, double hi) { if (n.has(k)) v = float(n[k].positive(hi)); };
  auto angle = [&](const char* k, float& v) { if (n.has(k)) v = float(n[k].positive(360.0) * std::numbers::pi / 180.0); };
  gain("goal_gain", p.goal_gain);
  gain("avoid_gain", p.avoid_gain);
  gain("predict_gain", p.predict_gain);
  gain("obstacle_gain", p.obstacle_gain);
  angle("sigma_phi_deg", p.sigma_phi);
  width("sigma_d", p.sigma_d, 100.0);
  angle("predict_sigma_phi_deg", p.predict_sigma_phi);
  width("predict_sigma_d", p.predict_sigma_d, 100.0);
  width("obstacle_sigma_d", p.obstacle_sigma_d, 100.0);
  width("predict_radius", p.predict_radius, 1000.0);
  width("horizon", p.horizon, 100.0);
  angle("max_turn_rate_deg", p.max_turn_rate);
  width("cell_size", p.cell_size, 1000.0);
  if (n.has("slow_distance")) p.slow_distance = float(n["slow_distance"].number(0.0, 100.0));
  if (n.has("slow_time")) p.slow_time = float(n["slow_time"].number(0.0, 10.0));
  width("slow_stop", p.slow_stop, 100.0);
  angle("slow_angle_deg", p.slow_angle);
  if (n.has("predict_min_speed")) p.predict_min_speed = float(n["predict_min_speed"].number(0.0, 10.0));
  if (n.has("predict_ramp")) p.predict_ramp = float(n["predict_ramp"].number(0.0, 10.0));
  if (n.has("slow_min")) p.slow_min = float(n["slow_min"].number(0.05, 1.0));
  if (n.has("predict_every")) p.predict_every = int(n["predict_every"].integer(1, 60));
  if (n.has("steer_hz")) p.steer_hz = float(n["steer_hz"].number(1.0, 1000.0));
}

}  // namespace

int Scene::count() const {
  int n = 0;
  for (const SceneGroup& g : groups) n += g.count;
  return n;
}

namespace {

// "camera": {"keys": [...], "interpolation": "linear" | "smooth"} or {"follow": {...}}.
void parse_camera(const Node& c, int64_t characters, SceneCamera& out) {
  c.require_object({"keys", "interpolation", "follow"});
  if (c.has("keys") == c.has("follow")) c.fail("expected exactly one of 'keys' or 'follow'");
  if (c.has("follow")) {
    if (c.has("interpolation")) c["interpolation"].fail("applies to 'keys' only, not to 'follow'");
    const Node f = c["follow"];
    f.require_object({"character", "offset", "target_height", "smoothing", "fov"});
    if (!f.has("character")) f.fail("missing field 'character'");
    CameraFollowSpec& spec = out.follow_spec;
    spec.character = int(f["character"].integer(0, std::max<int64_t>(0, characters - 1)));
    if (f.has("offset")) spec.offset = f["offset"].point3();
    if (f.has("target_height")) spec.target_height = float(f["target_height"].number(-100.0, 100.0));
    if (f.has("smoothing")) spec.smoothing = float(f["smoothing"].number(0.01, 60.0));
    if (f.has("fov")) spec.fov_y_degrees = float(f["fov"].number(1.0, 170.0));
    if (glm::length(spec.offset - glm::vec3(0.0f, spec.target_height, 0.0f)) <= 1e-3f)
      f["offset"].fail("puts the camera on the point it looks at");
    out.follow = true;
    return;
  }
  if (c.has("interpolation"))
    out.interpolation = c["interpolation"].choice<CameraInterpolation>(
        {{"linear", CameraInterpolation::Linear}, {"smooth", CameraInterpolation::Smooth}});
  const Node ks = c["keys"];
  const size_t k = ks.array_size(1, 10000);
  for (size_t i = 0; i < k; ++i) {
    const Node key = ks.at(i);
    key.require_object({"t", "position", "target", "fov"});
    if (!key.has("t") || !key.has("position") || !key.has("target")) key.fail("a key needs 't', 'position' and 'target'");
    CameraKey ck;
    ck.t = key["t"].number(0.0, kMaxDuration);
    ck.position = key["position"].point3();
    ck.target = key["target"].point3();
    if (key.has("fov")) ck.fov_y_degrees = float(key["fov"].number(1.0, 170.0));
    if (!out.keys.empty() && ck.t <= out.keys.back().t) key["t"].fail("camera keys must have increasing times");
    if (glm::length(ck.position - ck.target) <= 1e-3f) key.fail("position and target coincide");
    out.keys.push_back(ck);
  }
}

}  // namespace

namespace {

// The scene's "obstacles" array, appended to `circles` and `segments`.
void parse_obstacles(const Node& obs, std::vector<CircleObstacle>& circles, std::vector<SegmentObstacle>& segments) {
  const size_t k = obs.array_size(0, kMaxObstacles);
  for (size_t i = 0; i < k; ++i) {
    const Node o = obs.at(i);
    o.require_object({"circle", "segment"});
    if (o.has("circle") == o.has("segment")) o.fail("expected exactly one of 'circle' or 'segment'");
    if (o.has("circle")) {
      const Node c = o["circle"];
      c.require_object({"center", "radius"});
      if (!c.has("center") || !c.has("radius")) c.fail("a circle needs 'center' and 'radius'");
      circles.push_back({c["center"].point(), float(c["radius"].positive(kMaxCoordinate))});
    } else {
      const Node g = o["segment"];
      g.require_object({"from", "to"});
      if (!g.has("from") || !g.has("to")) g.fail("a segment needs 'from' and 'to'");
      segments.push_back({g["from"].point(), g["to"].point()});
    }
  }
}

// The scene's "coupling" object into `coupling`; its pairs name characters 0 .. total - 1.
void parse_scene_coupling(const Node& c, int64_t total, SceneCoupling& coupling) {
  c.require_object({"radius", "gain", "rebuild_every", "ramp", "pairs"});
  if (c.has("radius")) coupling.radius = float(c["radius"].number(0.0, 100.0));
  if (c.has("gain")) coupling.gain = float(c["gain"].positive(1000.0));
  if (c.has("rebuild_every")) coupling.rebuild_every = c["rebuild_every"].positive(kMaxDuration);
  if (c.has("ramp")) coupling.ramp = c["ramp"].number(0.0, kMaxDuration);
  if (c.has("pairs")) {
    const Node ps = c["pairs"];
    const size_t k = ps.array_size(0, 1000000);
    for (size_t i = 0; i < k; ++i) {
      const Node p = ps.at(i);
      if (!p.raw().is_array() || (p.raw().size() != 2 && p.raw().size() != 3))
        p.fail("expected [a, b] or [a, b, gain]");
      CouplingPair pair;
      pair.a = int(p.at(0).integer(0, total - 1));
      pair.b = int(p.at(1).integer(0, total - 1));
      if (pair.a == pair.b) p.fail("couples character " + std::to_string(pair.a) + " with itself");
      if (p.raw().size() == 3) pair.gain = float(p.at(2).positive(1000.0));
      else pair.gain = coupling.gain;
      coupling.pairs.push_back(pair);
    }
  }
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& source, const std::vector<std::string>& styles) {
  const json doc = parse_json_input(text, source);
  const Node root(doc, "", source);
  root.require_object({"$schema", "name", "duration", "seed", "dt", "body_radius", "arrival_radius", "navigation",
                       "groups", "obstacles", "coupling", "turn_styles", "camera"});
  Scene s;
  s.source = source;
  // The JSON Schema an editor validates the file with (docs/scene.schema.json); not used here.
  if (root.has("$schema")) (void)root["$schema"].string();
  if (root.has("name")) s.name = root["name"].string();
  if (!root.has("duration")) root.fail("missing field 'duration'");
  s.duration = root["duration"].positive(kMaxDuration);
  if (root.has("seed")) s.seed = root["seed"].unsigned_integer();
  if (root.has("dt")) s.dt = root["dt"].number(1.0 / 1000.0, 0.1);
  if (root.has("body_radius")) s.body_radius = float(root["body_radius"].positive(5.0));
  if (root.has("arrival_radius")) s.arrival_radius = float(root["arrival_radius"].positive(100.0));
  if (root.has("navigation")) parse_navigation(root["navigation"], s.navigation);
  if (!root.has("groups")) root.fail("missing field 'groups'");
  const Node groups = root["groups"];
  const size_t ng = groups.array_size(1, 10000);
  int64_t total = 0;
  for (size_t i = 0; i < ng; ++i) {
    s.groups.push_back(parse_group(groups.at(i), styles));
    total += s.groups.back().count;
    if (total > kMaxSceneCharacters)
      groups.at(i)["count"].fail("the scene exceeds " + std::to_string(kMaxSceneCharacters) + " characters");
  }
  if (root.has("obstacles")) parse_obstacles(root["obstacles"], s.circles, s.segments);
  if (root.has("coupling")) parse_scene_coupling(root["coupling"], total, s.coupling);
  if (root.has("turn_styles")) {
    const Node t = root["turn_styles"];
    t.require_object({"left", "right"});
    auto style = [&](const char* k) {
      const std::vector<float> b = parse_blend(t[k], styles);
      return int(std::max_element(b.begin(), b.end()) - b.begin());
    };
    if (!t.has("left") || !t.has("right")) t.fail("needs both 'left' and 'right'");
    if (!t["left"].raw().is_string()) t["left"].fail("expected a style name");
    if (!t["right"].raw().is_string()) t["right"].fail("expected a style name");
    s.turn_left = style("left");
    s.turn_right = style("right");
  } else {
    for (size_t i = 0; i < styles.size(); ++i) {
      if (styles[i] == "veer_left") s.turn_left = int(i);
      if (styles[i] == "veer_right") s.turn_right = int(i);
    }
  }
  if (root.has("camera")) parse_camera(root["camera"], total, s.camera);
  return s;
}

Scene load_scene(const std::filesystem::path& path, const std::vector<std::string>& styles) {
  // 64 MiB: the stadium's 10,000 characters take 3 KB (groups, not characters, are listed).
  Scene scene = parse_scene(read_input_text(path, "scene file", uintmax_t{64} << 20), path.string(), styles);
  scene.directory = path.parent_path();
  return scene;
}

namespace {
// A group grown from `before` to `after` characters keeps its placement's spacing: a line goes on
// beyond `to` at its spacing, a ring (and the circle its walkers walk, where they share the
// centre) widens to keep its arc spacing, a random rectangle grows to keep its density. A grid
// keeps its spacing by itself (more rows). Nothing changes for a group that shrinks.
void keep_spacing(SceneGroup& g, int before, int after) {
  if (after <= before) return;
  ScenePlacement& p = g.placement;
  switch (p.pattern) {
    case PlacementPattern::Line:
      if (before > 1) p.to = p.from + (p.to - p.from) * (float(after - 1) / float(before - 1));
      break;
    case PlacementPattern::Ring: {
      const float grow = float(after) / float(before);
      if (g.behaviour == Behaviour::Circle && g.circle.center == p.center && g.circle.radius == p.radius)
        g.circle.radius *= grow;
      p.radius *= grow;
      break;
    }
    case PlacementPattern::Random:
      p.size *= std::sqrt(float(after) / float(before));
      break;
    case PlacementPattern::Grid:
    case PlacementPattern::Points:
      break;
  }
}
}  // namespace

void scale_scene(Scene& scene, int total) {
  const int before = scene.count();
  if (total <= 0 || before == total) return;
  for (SceneGroup& g : scene.groups) {
    if (g.placement.pattern == PlacementPattern::Points) continue;
    const int min_count = (g.behaviour == Behaviour::FollowChain || g.behaviour == Behaviour::FollowLeader) ? 2 : 1;
    const int old_count = g.count;
    g.count = std::max(min_count, int(std::lround(double(g.count) * total / before)));
    if (g.coupling.topology == GroupTopology::Complete) g.count = std::min(g.count, 64);
    keep_spacing(g, old_count, g.count);
  }
  const int after = scene.count();
  std::erase_if(scene.coupling.pairs, [&](const CouplingPair& p) { return p.a >= after || p.b >= after; });
}

}  // namespace crowdsynth
