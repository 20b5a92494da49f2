#include "anim/leg_ik.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace crowdsynth {
namespace {

glm::quat rotation_of(const glm::mat4& m) {
  return glm::normalize(glm::quat_cast(glm::mat3(m)));
}

int require(const Skeleton& s, const std::string& name) {
  const int j = s.find(name);
  if (j < 0) throw std::invalid_argument("leg IK: the skeleton has no joint \"" + name + "\"");
  return j;
}

// The shortest turn taking direction `from` to direction `to`: the half-way quaternion
// (1 + cos, sin axis) normalized. glm::rotation returns the identity below 5e-4 rad, which
// missed small targets by 0.3 mm at a leg's length. Identity for a zero vector; the hip's
// swing never reverses the leg (targets lie within centimetres of the posed ankle).
glm::quat turn_between(glm::vec3 from, glm::vec3 to) {
  const float lf = glm::length(from), lt = glm::length(to);
  if (!(lf > 1e-6f) || !(lt > 1e-6f)) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  const glm::vec3 a = from / lf, b = to / lt;
  const glm::vec3 c = glm::cross(a, b);
  const float w = 1.0f + glm::dot(a, b);
  if (w < 1e-6f) return glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  return glm::normalize(glm::quat(w, c.x, c.y, c.z));
}

// The two turns of a two-bone solve: `bend` about the knee (at k) so that the hip-ankle distance
// is the hip-goal one, then `swing` about the hip (at h) so that the ankle lies on the line to
// the goal; a the ankle, femur_x the femur's x axis (the bend axis of a straight leg). ok false
// for a degenerate leg (a bone shorter than 1e-6 m), which is then left alone.
struct LegTurns {
  bool ok = false;
  glm::quat bend{1.0f, 0.0f, 0.0f, 0.0f}, swing{1.0f, 0.0f, 0.0f, 0.0f};
  glm::vec3 from{0.0f};  // the bent ankle from the hip (swing * from + h: the ankle after both)
};

LegTurns leg_turns(glm::vec3 h, glm::vec3 k, glm::vec3 a, glm::vec3 goal, glm::vec3 femur_x) {
  LegTurns t;
  const glm::vec3 thigh = h - k, shin = a - k;
  const float l1 = glm::length(thigh), l2 = glm::length(shin);
  if (!(l1 > 1e-6f) || !(l2 > 1e-6f)) return t;
  // Knee: open or close the interior angle so that the hip-ankle distance is the goal's.
  // The reach is kept 1e-4 inside its ends so the bend plane stays defined.
  const float lo = std::abs(l1 - l2) + 1e-4f, hi = (l1 + l2) * (1.0f - 1e-4f);
  const float d = std::clamp(glm::length(goal - h), lo, hi);
  glm::vec3 axis = glm::cross(shin, thigh);
  if (glm::length(axis) < 1e-8f * l1 * l2) axis = femur_x;  // straight leg
  axis = glm::normalize(axis);
  const float now = std::acos(std::clamp(glm::dot(thigh, shin) / (l1 * l2), -1.0f, 1.0f));
  const float want = std::acos(std::clamp((l1 * l1 + l2 * l2 - d * d) / (2.0f * l1 * l2), -1.0f, 1.0f));
  // Turning the shin about shin x thigh by a positive angle moves it towards the thigh.
  t.bend = glm::angleAxis(now - want, axis);
  // Hip: swing the whole leg so that the ankle lies on the line from the hip to the goal.
  t.from = k + t.bend * shin - h;
  t.swing = turn_between(t.from, goal - h);
  t.ok = true;
  return t;
}

}  // namespace

LegJoints find_leg(const Skeleton& skeleton, int side) {
  const std::string p = side == 0 ? "l" : "r";
  LegJoints leg{require(skeleton, p + "femur"), require(skeleton, p + "tibia"),
                require(skeleton, p + "foot")};
  if (skeleton.parents[size_t(leg.knee)] != leg.hip ||
      skeleton.parents[size_t(leg.ankle)] != leg.knee)
    throw std::invalid_argument("leg IK: " + p + "femur, " + p + "tibia and " + p +
                                "foot are not a chain");
  return leg;
}

LegJoints leg_or_none(const Skeleton& skeleton, int side) {
  const std::string p = side == 0 ? "l" : "r";
  const LegJoints leg{skeleton.find(p + "femur"), skeleton.find(p + "tibia"), skeleton.find(p + "foot")};
  if (leg.hip < 0 || leg.knee < 0 || leg.ankle < 0 || skeleton.parents[size_t(leg.knee)] != leg.hip ||
      skeleton.parents[size_t(leg.ankle)] != leg.knee)
    return LegJoints{};
  return leg;
}

glm::vec3 solve_leg_ik(const Skeleton& skeleton, const LegJoints& leg,
                       std::span<const glm::mat4> world, glm::vec3 target,
                       std::span<glm::quat> local_rotations) {
  const glm::vec3 h = glm::vec3(world[size_t(leg.hip)][3]);
  const glm::vec3 k = glm::vec3(world[size_t(leg.knee)][3]);
  const glm::vec3 a = glm::vec3(world[size_t(leg.ankle)][3]);
  const LegTurns t = leg_turns(h, k, a, target, glm::mat3(world[size_t(leg.hip)]) * glm::vec3(1.0f, 0.0f, 0.0f));
  if (!t.ok) return a;
  const glm::quat bend = t.bend, swing = t.swing;
  const glm::vec3 from = t.from;
  const int parent = skeleton.parents[size_t(leg.hip)];
  const glm::quat parent_w =
      parent >= 0 ? rotation_of(world[size_t(parent)]) : glm::quat(1.0f, 0.0f, 0.0f, 0.0f);
  const glm::quat hip_w = glm::normalize(swing * rotation_of(world[size_t(leg.hip)]));
  const glm::quat knee_w = glm::normalize(swing * bend * rotation_of(world[size_t(leg.knee)]));
  const glm::quat ankle_w = rotation_of(world[size_t(leg.ankle)]);
  local_rotations[size_t(leg.hip)] = glm::normalize(glm::inverse(parent_w) * hip_w);
  local_rotations[size_t(leg.knee)] = glm::normalize(glm::inverse(hip_w) * knee_w);
  local_rotations[size_t(leg.ankle)] = glm::normalize(glm::inverse(knee_w) * ankle_w);
  return h + swing * from;
}

std::vector<int> joints_below(const Skeleton& skeleton, int joint) {
  std::vector<int> out;
  std::vector<uint8_t> in(size_t(skeleton.joint_count()), 0);
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    const int p = skeleton.parents[size_t(j)];
    if (j == joint || (p >= 0 && in[size_t(p)])) {
      in[size_t(j)] = 1;
      out.push_back(j);
    }
  }
  return out;
}

// The hip and knee of a posed leg turned so that its ankle reaches `goal` (as far as the leg
// goes), the joints in `below` moved with the ankle, keeping their orientation. Returns the
// ankle's new position.
glm::vec3 reach_foot(const LegJoints& leg, std::span<const int> below, glm::vec3 goal, std::span<glm::mat4> world) {
  glm::mat4& hip = world[size_t(leg.hip)];
  glm::mat4& knee = world[size_t(leg.knee)];
  const glm::vec3 h(hip[3]), k(knee[3]), a(world[size_t(leg.ankle)][3]);
  const LegTurns t = leg_turns(h, k, a, goal, glm::vec3(hip[0]));
  if (!t.ok) return a;
  const glm::quat bend = t.bend, swing = t.swing;
  const glm::mat3 turn_hip = glm::mat3_cast(swing), turn_knee = glm::mat3_cast(glm::normalize(swing * bend));
  const glm::vec3 ankle = h + swing * t.from;
  const glm::mat3 hip_rot = turn_hip * glm::mat3(hip), knee_rot = turn_knee * glm::mat3(knee);
  hip = glm::mat4(glm::vec4(hip_rot[0], 0.0f), glm::vec4(hip_rot[1], 0.0f), glm::vec4(hip_rot[2], 0.0f), hip[3]);
  knee = glm::mat4(glm::vec4(knee_rot[0], 0.0f), glm::vec4(knee_rot[1], 0.0f), glm::vec4(knee_rot[2], 0.0f),
                   glm::vec4(h + swing * (k - h), 1.0f));
  const glm::vec3 moved = ankle - a;
  for (int j : below) world[size_t(j)][3] += glm::vec4(moved, 0.0f);
  return ankle;
}

glm::vec3 plant_foot(const LegJoints& leg, std::span<const int> below, glm::vec2 target, float weight,
                     std::span<glm::mat4> world) {
  if (leg.hip < 0) return glm::vec3(0.0f);
  const glm::vec3 a(world[size_t(leg.ankle)][3]);
  if (!(weight > 0.0f)) return a;
  return reach_foot(leg, below, glm::vec3(a.x + weight * (target.x - a.x), a.y, a.z + weight * (target.y - a.z)), world);
}

ToePoints toe_points(const Skeleton& skeleton, const LegJoints& leg) {
  ToePoints out;
  if (leg.ankle < 0) return out;
  for (int j = 0; j < skeleton.joint_count() && out.ball < 0; ++j)
    if (skeleton.parents[size_t(j)] == leg.ankle && !skeleton.is_end_site[size_t(j)]) out.ball = j;
  if (out.ball < 0) return out;
  for (int j = 0; j < skeleton.joint_count() && out.tip < 0; ++j)
    if (skeleton.parents[size_t(j)] == out.ball && skeleton.is_end_site[size_t(j)]) out.tip = j;
  return out;
}

float soft_clearance(float h) {
  const float d = h - kSwingClearance;
  if (d >= kSwingClearanceBlend) return h;
  if (d <= -kSwingClearanceBlend) return kSwingClearance;
  return kSwingClearance + (d + kSwingClearanceBlend) * (d + kSwingClearanceBlend) / (4.0f * kSwingClearanceBlend);
}

float toe_lift(glm::vec3 ankle, glm::vec3 axis, glm::vec3 point, float floor, float weight) {
  const float h = point.y - floor;
  const float want = h + weight * (soft_clearance(h) - h);
  if (h >= want) return 0.0f;
  // The point's height above the ankle turned by a about `axis`: a cos(a) + b sin(a), with
  // a = its height now (the part off the axis) and b = d/da at 0 = (axis x d).y.
  const glm::vec3 d = point - ankle;
  const glm::vec3 off = d - glm::dot(d, axis) * axis;
  const float a = off.y, b = glm::cross(axis, off).y;
  const float r = std::sqrt(a * a + b * b);
  if (!(r > 1e-6f) || !(b > 0.0f)) return 0.0f;  // turning toe up does not raise it
  const float top = std::atan2(b, a);            // the turn that puts it highest
  const float goal = want + floor - ankle.y;     // its wanted height above the ankle
  const float turn = goal >= r ? top : top - std::acos(std::max(-1.0f, goal / r));
  return std::clamp(turn, 0.0f, kMaxToeLift);
}

float clear_foot(const LegJoints& leg, std::span<const int> below, const FootGround& g, float weight,
                 std::span<glm::mat4> world) {
  if (leg.hip < 0) return 0.0f;
  // First the leg lifts the foot: so that neither end of the sole is below the ground, and by
  // `weight` an ankle that swings lower than the clearance above its planted height. Then the toe
  // turns up about the ankle.
  const int(&points)[2] = g.points;
  const float(&floors)[2] = g.floors;
  float lift = 0.0f;
  const glm::mat4& ankle = world[size_t(leg.ankle)];
  // A point (y, z) in a joint's frame: its world y (the ground is y = 0).
  auto height = [](const glm::mat4& m, glm::vec2 p) { return m[3][1] + p.x * m[1][1] + p.y * m[2][1]; };
  if (g.heel.x < 0.0f) lift = std::max(lift, -height(ankle, g.heel));
  if (g.toe.x < 0.0f && points[0] >= 0) lift = std::max(lift, -height(world[size_t(points[0])], g.toe));
  if (weight > 0.0f) {
    const float ankle_h = ankle[3][1] - g.ankle_floor;
    lift = std::max(lift, weight * (soft_clearance(ankle_h) - ankle_h));
  }
  if (lift > 0.0f) reach_foot(leg, below, glm::vec3(ankle[3]) + glm::vec3(0.0f, lift, 0.0f), world);
  if (!(weight > 0.0f)) return 0.0f;
  const glm::vec3 a(world[size_t(leg.ankle)][3]);
  int front = points[1] >= 0 ? points[1] : points[0];
  if (front < 0) return 0.0f;
  const glm::vec3 d = glm::vec3(world[size_t(front)][3]) - a;
  const glm::vec3 forward(d.x, 0.0f, d.z);
  if (glm::length(forward) < 1e-4f) return 0.0f;
  const glm::vec3 axis = glm::normalize(glm::cross(glm::normalize(forward), glm::vec3(0.0f, 1.0f, 0.0f)));
  float turn = 0.0f;
  for (int i = 0; i < 2; ++i)
    if (points[i] >= 0) turn = std::max(turn, toe_lift(a, axis, glm::vec3(world[size_t(points[i])][3]), floors[i], weight));
  if (turn <= 0.0f) return 0.0f;
  const glm::mat3 r = glm::mat3_cast(glm::angleAxis(turn, axis));
  for (int j : below) {
    glm::mat4& m = world[size_t(j)];
    const glm::mat3 rot = r * glm::mat3(m);
    const glm::vec3 p = a + r * (glm::vec3(m[3]) - a);
    m = glm::mat4(glm::vec4(rot[0], 0.0f), glm::vec4(rot[1], 0.0f), glm::vec4(rot[2], 0.0f), glm::vec4(p, 1.0f));
  }
  return turn;
}

}  // namespace crowdsynth
