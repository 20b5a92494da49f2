#include "anim/humanoid_mesh.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <glm/gtc/matrix_transform.hpp>

#include "anim/humanoid_rig.h"
#include "anim/humanoid_sweep.h"
#include "base/input_error.h"

namespace crowdsynth {
namespace {

// Every length below is a fraction of the estimated stature S. Girths are radii of rounded adult
// circumferences (approximate male means of the kind tabulated in ANSUR II, plus clothing), for
// S = 1.75 m: neck 38 cm, upper arm 35 cm at the deltoid, forearm 27 cm, wrist 17 cm, thigh up to
// 60 cm, knee 36 cm, calf 40 cm, ankle 23 cm. Breadths: hips 30-37 cm, waist 25-30 cm, chest
// 30-37 cm (from the joint spacing), depths 18-23 cm; head 16 x 20 x 23 cm (breadth, length, chin
// to crown), hand 9 cm wide, shoe 28 cm long. Then checked by eye on rendered silhouettes.
constexpr float kNeckRadius = 0.035f;
constexpr float kShoulderRadius = 0.032f;  // deltoid
constexpr float kElbowRadius = 0.0235f;
constexpr float kWristRadius = 0.016f;
constexpr float kKneeRadius = 0.033f;
constexpr float kCalfRadius = 0.037f;
constexpr float kAnkleRadius = 0.021f;
constexpr float kHeadHalfBreadth = 0.047f, kHeadHalfLength = 0.057f;
constexpr float kHipDepth = 0.060f, kWaistDepth = 0.052f, kChestDepth = 0.066f;
constexpr float kHandHalfWidth = 0.025f, kHandHalfThickness = 0.012f;

struct Builder {
  const HumanoidRig& rig;
  const HumanoidMeshParams& params;
  SkinnedMesh& mesh;
  float stature;  // S, the estimated standing height (metres): the unit of every length
  float girth;  // stature * girth_scale: the unit of every radius
  int r;        // ring segments
  const Skeleton& skeleton;

  float height(glm::vec3 p) const { return glm::dot(p - rig.hip_centre, rig.up); }
};

// Position on a limb's polyline at arc length s (extrapolated along the end segments).
glm::vec3 limb_point(const HumanoidLimb& limb, float s) {
  size_t k = 0;
  while (k + 2 < limb.points.size() && s > limb.arc[k + 1]) ++k;
  const float len = limb.arc[k + 1] - limb.arc[k];
  return limb.points[k] + (limb.points[k + 1] - limb.points[k]) * ((s - limb.arc[k]) / len);
}

// The mean direction of two unit segment directions at a joint (the ring's axis there). Throws
// InputError naming the joint when the second folds back onto the first (their sum vanishes: the
// ring had no axis and every vertex around it came out NaN, e.g. a hand End Site pointing back
// along the forearm).
glm::vec3 bisector(const Builder& b, glm::vec3 a, glm::vec3 c, int joint, const char* what) {
  const glm::vec3 sum = a + c;
  if (!(glm::length(sum) > 1e-3f))
    throw InputError("humanoid mesh: the " + std::string(what) + " at joint '" +
                     b.skeleton.names[size_t(joint)] + "' folds back onto itself (the next bone points " +
                     "back along the previous one)");
  return glm::normalize(sum);
}

glm::vec3 direction(glm::vec3 from, glm::vec3 to, glm::vec3 fallback) {
  const glm::vec3 d = to - from;
  const float len = glm::length(d);
  return len > 1e-8f ? d / len : fallback;
}

SweepRing ring(const Builder& b, glm::vec3 centre, glm::vec3 t, glm::vec3 reference, float half_u,
               float half_v, const JointWeights& w, glm::vec4 color) {
  SweepRing ring;
  ring.centre = centre;
  ring_frame(t, reference, b.rig.up, ring.u, ring.v);
  ring.half_u = half_u;
  ring.half_v = half_v;
  ring.weights = w;
  ring.color = color;
  return ring;
}

// Half-width of the hips: the hip joints plus the upper thigh, within the adult range.
float torso_hip_half_width(const Builder& b) {
  return std::clamp(b.rig.hip_half_width + 0.033f * b.stature, 0.085f * b.stature, 0.105f * b.stature) *
         b.params.girth_scale;
}

// The top of a thigh tube at the hip joint. Wide-set hip joints (over 5.2 % S from the midline)
// get upper thighs moved towards the midline by `inset` so they meet at the crotch; the thigh's
// radius there (`radius`) makes it reach 1.5-2 % S beyond torso_hip_half_width (the greater
// trochanter), which `side` (its outermost point from the midline) measures.
struct ThighTop {
  float inset, radius, side;
};
ThighTop thigh_top(const Builder& b) {
  const float stature = b.stature;
  const float inset = std::clamp(b.rig.hip_half_width - 0.052f * stature, 0.0f, 0.03f * stature);
  const float radius = std::clamp(torso_hip_half_width(b) / b.params.girth_scale -
                                      b.rig.hip_half_width + inset + 0.02f * stature,
                                  0.047f * stature, 0.056f * stature) *
                       b.params.girth_scale;
  return {inset, radius, b.rig.hip_half_width - inset + radius};
}

// Torso: an elliptical tube along the spine from the crotch to above the shoulders (heights as
// fractions tau of the hip-to-shoulder height; the belt at tau = 0.22 splits trousers/shirt).
// At the hip joints it is wider than the thighs' tops (their side plus 0.2 % S, 3 mm), so the
// thighs leave it below, where it narrows (0.92 of the hips' width at tau = -0.10, then the
// crotch) and the two surfaces cross steeply: two faceted surfaces that cross nearly tangent
// (as the thighs did, reaching out of the hips by millimetres) meet along a jagged edge.
void add_torso(const Builder& b) {
  const HumanoidRig& rig = b.rig;
  const float stature = b.stature, girth = b.girth;
  const float hip_w = torso_hip_half_width(b);
  const float trochanter_w = std::max(hip_w, thigh_top(b).side + 0.002f * stature * b.params.girth_scale);
  const float chest_w =
      std::clamp(0.9f * rig.shoulder_half_width, 0.085f * stature, 0.105f * stature) * b.params.girth_scale;
  const float waist_w = 0.84f * std::min(hip_w, chest_w);
  const float top_w =
      std::clamp(0.88f * rig.shoulder_half_width, 0.075f * stature, 0.10f * stature) * b.params.girth_scale;
  struct Key {
    float tau, w, d;
    bool shirt;
  };
  const Key keys[] = {
      {-0.17f, 0.50f * hip_w, 0.55f * kHipDepth * girth, false},  // crotch, between the thighs
      {-0.10f, 0.92f * hip_w, 0.88f * kHipDepth * girth, false},
      {0.00f, trochanter_w, kHipDepth * girth, false},           // hip joints
      {0.16f, 0.95f * hip_w, 0.95f * kHipDepth * girth, false},  // iliac crest
      {0.21f, 0.0f, 0.0f, false},                            // belt (interpolated)
      {0.23f, 0.0f, 0.0f, true},
      {0.36f, waist_w, kWaistDepth * girth, true},  // waist
      {0.58f, 0.94f * chest_w, 0.97f * kChestDepth * girth, true},
      {0.78f, chest_w, kChestDepth * girth, true},                  // chest
      {0.93f, 0.99f * chest_w, 0.92f * kChestDepth * girth, true},  // armpits
      {1.02f, top_w, 0.80f * kChestDepth * girth, true},            // shoulders
      {1.09f, 0.70f * top_w, 0.62f * kChestDepth * girth, true},    // shoulder tops
  };
  std::vector<SweepRing> rings;
  for (size_t k = 0; k < std::size(keys); ++k) {
    Key key = keys[k];
    if (key.w == 0.0f) {  // belt rings: interpolate between the iliac crest and the waist
      const float t = (key.tau - keys[3].tau) / (keys[6].tau - keys[3].tau);
      key.w = glm::mix(keys[3].w, keys[6].w, t);
      key.d = glm::mix(keys[3].d, keys[6].d, t);
    }
    const float h = key.tau * rig.shoulder_height;
    const glm::vec4 color = key.shirt ? b.params.shirt_color : b.params.trouser_color;
    rings.push_back(ring(b, rig.spine_point(h), rig.up, rig.lateral, key.w, key.d,
                         rig.torso_weights.at(h), color));
  }
  append_tube(b.mesh, rings, 2 * b.r, rings.front().centre - rig.up * (0.012f * stature),
              rings.back().centre + rig.up * (0.008f * stature));
}

// Head ellipsoid from chin to crown (hair on the crown and the back) and the neck below it.
void add_neck_and_head(const Builder& b) {
  const HumanoidRig& rig = b.rig;
  const float stature = b.stature;
  const glm::vec3 neck_base = rig.spine_point(rig.shoulder_height + 0.03f * stature);
  glm::vec3 head_up = direction(neck_base, rig.crown, rig.up);
  if (glm::dot(head_up, rig.up) < 0.8f) head_up = rig.up;
  const float half_height = 0.5f * rig.head_height;
  const glm::vec3 centre = rig.crown - head_up * half_height;
  glm::vec3 axis[3];
  axis[1] = head_up;
  ring_frame(head_up, rig.forward, rig.lateral, axis[2], axis[0]);  // forward, lateral
  const float k = std::clamp(rig.head_height / (0.13f * stature), 0.85f, 1.05f);
  const int segments = std::max(8, 2 * ((4 * b.r + 3) / 6));
  const int stacks = std::max(4, b.r - 2);
  const size_t first = append_ellipsoid(
      b.mesh, centre, axis,
      glm::vec3(kHeadHalfBreadth * stature * k, half_height, kHeadHalfLength * stature * k), segments, stacks,
      static_cast<uint16_t>(rig.head_joint), b.params.skin_color);
  for (size_t v = first; v < b.mesh.positions.size(); ++v) {
    const glm::vec3 d = b.mesh.positions[v] - centre;
    const float up = glm::dot(d, axis[1]) / half_height;
    const float front = glm::dot(d, axis[2]) / (kHeadHalfLength * stature * k);
    if (up > 0.45f || (front < -0.2f && up > -0.45f)) b.mesh.colors[v] = b.params.hair_color;
  }

  // Neck: from inside the torso to inside the head.
  const float h0 = rig.shoulder_height - 0.03f * stature;
  const glm::vec3 p0 = rig.spine_point(h0);
  glm::vec3 p3 = centre - head_up * (0.25f * rig.head_height);
  if (b.height(p3) < h0 + 0.05f * stature) p3 = p0 + rig.up * (0.05f * stature);
  const glm::vec3 t = direction(p0, p3, rig.up);
  const float fractions[] = {0.0f, 0.35f, 0.7f, 1.0f};
  const float radii[] = {1.12f, 1.03f, 0.97f, 0.97f};
  std::vector<SweepRing> rings;
  for (int i = 0; i < 4; ++i) {
    const glm::vec3 c = glm::mix(p0, p3, fractions[i]);
    const float rad = radii[i] * kNeckRadius * b.girth;
    rings.push_back(ring(b, c, t, rig.forward, rad, rad, rig.neck_weights.at(b.height(c)),
                         b.params.skin_color));
  }
  append_tube(b.mesh, rings, b.r, p0 - t * (0.01f * stature), p3 + t * (0.01f * stature));
}

// Leg tube from just above the hip joint to the ankle (the shoe covers the ankle end). The part
// above the hip joint (0.70 of the top radius) stays inside the torso, and down to 30 % of the
// thigh the tube is flattened front to back (0.75, then 0.92, of its width), so that its front
// and back stay inside the torso's hips too (see add_torso).
void add_leg(const Builder& b, const HumanoidLimb& leg) {
  const float stature = b.stature, girth = b.girth;
  const ThighTop thigh = thigh_top(b);
  const float inset = thigh.inset, top = thigh.radius;
  const glm::vec3 hip = leg.points[leg.upper], knee = leg.points[leg.middle],
                  ankle = leg.points[leg.lower];
  const glm::vec3 t_thigh = direction(hip, knee, -b.rig.up),
                  t_shin = direction(knee, ankle, -b.rig.up);
  const float s_hip = leg.arc[leg.upper], s_knee = leg.arc[leg.middle],
              s_ankle = leg.arc[leg.lower];
  glm::vec3 medial = b.rig.hip_centre - hip;
  medial -= t_thigh * glm::dot(medial, t_thigh);
  medial = glm::length(medial) > 1e-6f ? glm::normalize(medial) : glm::vec3(0.0f);
  struct Key {
    float s, radius, inset;
    glm::vec3 t;
    float depth = 1.0f;  // front-to-back half-axis / radius
  };
  const Key keys[] = {
      {s_hip - 0.03f * stature, 0.70f * top, 1.0f, t_thigh, 0.75f},
      {s_hip, top, 1.0f, t_thigh, 0.75f},
      {glm::mix(s_hip, s_knee, 0.3f), 0.94f * top, 0.7f, t_thigh, 0.92f},
      {glm::mix(s_hip, s_knee, 0.65f), 0.82f * top, 0.3f, t_thigh},
      {s_knee, kKneeRadius * girth, 0.0f, bisector(b, t_thigh, t_shin, leg.owners[size_t(leg.middle)], "leg")},
      {glm::mix(s_knee, s_ankle, 0.22f), kCalfRadius * girth, 0.0f, t_shin},
      {glm::mix(s_knee, s_ankle, 0.5f), 0.031f * girth, 0.0f, t_shin},
      {glm::mix(s_knee, s_ankle, 0.8f), 0.024f * girth, 0.0f, t_shin},
      {s_ankle, kAnkleRadius * girth, 0.0f, t_shin},
  };
  std::vector<SweepRing> rings;
  for (const Key& key : keys) {
    glm::vec3 c = key.s < s_hip ? hip - t_thigh * (s_hip - key.s) : limb_point(leg, key.s);
    c += medial * (inset * key.inset);
    rings.push_back(ring(b, c, key.t, b.rig.forward, key.depth * key.radius, key.radius,
                         leg.weights.at(key.s), b.params.trouser_color));
  }
  append_tube(b.mesh, rings, b.r, rings.front().centre - t_thigh * (0.015f * stature),
              rings.back().centre + t_shin * (0.01f * stature));
}

// Shoe: a boxy tube from behind the ankle to the toe tip with a flat sole. Its axis is horizontal
// (the sole flat in the rest pose) unless the rest foot points down steeply (> 50 degrees, as in
// ASF-derived skeletons), where it follows the ankle -> toe line.
void add_foot(const Builder& b, const HumanoidLimb& leg) {
  const float stature = b.stature;
  const glm::vec3 world_up(0, 1, 0);
  const glm::vec3 ankle = leg.points[leg.lower], tip = leg.points.back();
  const glm::vec3 d = tip - ankle;
  glm::vec3 horizontal = d - world_up * glm::dot(d, world_up);
  glm::vec3 a = glm::length(horizontal) >= 0.643f * glm::length(d) && glm::length(horizontal) > 0.0f
                    ? glm::normalize(horizontal)
                    : direction(ankle, tip, b.rig.forward);
  glm::vec3 vf = world_up - a * glm::dot(world_up, a);
  vf = glm::length(vf) > 1e-3f ? glm::normalize(vf) : b.rig.up;
  const float x_tip = std::max(glm::dot(d, a), 0.09f * stature);
  float sole = std::min(-0.035f * stature, glm::dot(d, vf) - 0.006f * stature);
  float x_ball = 0.6f * x_tip;
  if (leg.toe >= 0) {
    const glm::vec3 db = leg.points[leg.toe] - ankle;
    sole = std::min(sole, glm::dot(db, vf) - 0.012f * stature);
    x_ball = std::clamp(glm::dot(db, a), 0.2f * x_tip, 0.9f * x_tip);
  }
  // Arc length on the leg chain for a distance x in front of the ankle (never behind the ankle's
  // blend, so the whole shoe moves with the foot).
  const size_t after = static_cast<size_t>(leg.lower) + 1;
  const float s_ankle = leg.arc[leg.lower];
  const float s_min = s_ankle + 0.31f * (leg.arc[after] - s_ankle);
  const float s_ball = leg.toe >= 0 ? leg.arc[leg.toe] : glm::mix(s_ankle, leg.arc.back(), 0.6f);
  auto arc_at = [&](float x) {
    float s = x <= x_ball ? s_ankle + (x / x_ball) * (s_ball - s_ankle)
                          : s_ball + (x - x_ball) / (x_tip - x_ball) * (leg.arc.back() - s_ball);
    return std::max(s, s_min);
  };
  struct Key {
    float x, half_width, bottom, top;
  };
  const float mid_top = glm::mix(0.016f * stature, sole + 0.042f * stature, 0.55f);
  const Key keys[] = {
      {-0.044f * stature, 0.016f, sole + 0.010f * stature, 0.004f * stature},
      {-0.036f * stature, 0.025f, sole, 0.012f * stature},
      {-0.015f * stature, 0.029f, sole, 0.018f * stature},
      {0.015f * stature, 0.031f, sole, 0.016f * stature},
      {0.38f * x_tip, 0.034f, sole, std::max(mid_top, sole + 0.04f * stature)},
      {0.66f * x_tip, 0.036f, sole, sole + 0.038f * stature},
      {0.87f * x_tip, 0.033f, sole + 0.002f * stature, sole + 0.032f * stature},
      {0.97f * x_tip, 0.022f, sole + 0.006f * stature, sole + 0.025f * stature},
  };
  const glm::vec3 lateral = glm::cross(vf, a);
  std::vector<SweepRing> rings;
  for (const Key& key : keys) {
    SweepRing ring;
    ring.centre = ankle + a * key.x + vf * (0.5f * (key.bottom + key.top));
    ring.u = lateral;
    ring.v = vf;
    ring.half_u = key.half_width * stature * b.params.girth_scale;
    ring.half_v = 0.5f * (key.top - key.bottom);
    ring.exponent = 3.0f;
    ring.weights = leg.weights.at(arc_at(key.x));
    ring.color = b.params.shoe_color;
    rings.push_back(ring);
  }
  append_tube(b.mesh, rings, b.r, ankle + a * (-0.047f * stature) + vf * (sole + 0.012f * stature),
              ankle + a * x_tip + vf * (sole + 0.014f * stature));
}

// Arm: a rounded shoulder cap, upper arm, elbow, forearm, cuff, then a flattened hand whose width
// lies along the facing direction (palms towards the body for hanging arms, down in a T-pose).
void add_arm(const Builder& b, const HumanoidLimb& arm) {
  const float girth = b.girth;
  const glm::vec3 sh = arm.points[arm.upper], el = arm.points[arm.middle],
                  wr = arm.points[arm.lower], tip = arm.points.back();
  const glm::vec3 t_up = direction(sh, el, -b.rig.up), t_fore = direction(el, wr, t_up),
                  t_hand = direction(wr, tip, t_fore);
  const float s_sh = arm.arc[arm.upper], s_el = arm.arc[arm.middle], s_wr = arm.arc[arm.lower],
              s_tip = arm.arc.back();
  const float r_sh = kShoulderRadius * girth;
  struct Key {
    float s, half_u, half_v;
    glm::vec3 t;
    bool skin;
  };
  const float hw = kHandHalfWidth * girth, ht = kHandHalfThickness * girth;
  const Key keys[] = {
      {s_sh - 0.62f * r_sh, 0.72f * r_sh, 0.72f * r_sh, t_up, false},
      {s_sh - 0.30f * r_sh, 0.95f * r_sh, 0.95f * r_sh, t_up, false},
      {s_sh, r_sh, r_sh, t_up, false},
      {glm::mix(s_sh, s_el, 0.35f), 0.030f * girth, 0.030f * girth, t_up, false},
      {glm::mix(s_sh, s_el, 0.7f), 0.027f * girth, 0.027f * girth, t_up, false},
      {s_el, kElbowRadius * girth, kElbowRadius * girth, bisector(b, t_up, t_fore, arm.owners[size_t(arm.middle)], "arm"), false},
      {glm::mix(s_el, s_wr, 0.3f), 0.0245f * girth, 0.0245f * girth, t_fore, false},
      {glm::mix(s_el, s_wr, 0.7f), 0.020f * girth, 0.020f * girth, t_fore, false},
      {glm::mix(s_el, s_wr, 0.96f), 0.0175f * girth, 0.0175f * girth, t_fore, false},  // cuff
      {s_wr, 1.1f * kWristRadius * girth, 0.8f * kWristRadius * girth,
       bisector(b, t_fore, t_hand, arm.owners[size_t(arm.lower)], "arm"), true},
      {glm::mix(s_wr, s_tip, 0.30f), 0.96f * hw, ht, t_hand, true},
      {glm::mix(s_wr, s_tip, 0.62f), hw, 0.92f * ht, t_hand, true},
      {glm::mix(s_wr, s_tip, 0.84f), 0.80f * hw, 0.78f * ht, t_hand, true},
      {glm::mix(s_wr, s_tip, 0.95f), 0.52f * hw, 0.55f * ht, t_hand, true},
  };
  std::vector<SweepRing> rings;
  for (const Key& key : keys) {
    const glm::vec3 c = key.s < s_sh ? sh - t_up * (s_sh - key.s) : limb_point(arm, key.s);
    const glm::vec4 color = key.skin ? b.params.skin_color : b.params.shirt_color;
    rings.push_back(
        ring(b, c, key.t, b.rig.forward, key.half_u, key.half_v, arm.weights.at(key.s), color));
  }
  append_tube(b.mesh, rings, b.r, sh - t_up * (0.9f * r_sh), tip);
}

}  // namespace

SkinnedMesh make_humanoid_mesh(const Skeleton& skeleton, const HumanoidMeshParams& params) {
  if (params.ring_segments < 6 || params.ring_segments > 64)
    throw std::invalid_argument("humanoid mesh: ring_segments " +
                                std::to_string(params.ring_segments) + " is outside 6..64");
  if (!(params.girth_scale >= 0.25f && params.girth_scale <= 4.0f))
    throw std::invalid_argument("humanoid mesh: girth_scale " + std::to_string(params.girth_scale) +
                                " is outside 0.25..4");
  const HumanoidRig rig = analyse_humanoid(skeleton);
  SkinnedMesh mesh;
  const Builder b{rig,         params, mesh, rig.stature, rig.stature * params.girth_scale,
                  params.ring_segments, skeleton};
  add_torso(b);
  add_neck_and_head(b);
  for (const HumanoidLimb& leg : rig.legs) {
    add_leg(b, leg);
    add_foot(b, leg);
  }
  for (const HumanoidLimb& arm : rig.arms) add_arm(b, arm);
  compute_vertex_normals(mesh);
  // Tint regions in the colour's alpha (SkinnedMesh::colors): clothing takes the per-character
  // tints, skin, hair and shoes do not.
  for (glm::vec4& c : mesh.colors) {
    const glm::vec3 rgb(c);
    c.a = rgb == glm::vec3(params.shirt_color) ? 1.0f : rgb == glm::vec3(params.trouser_color) ? 0.5f : 0.0f;
  }

  const int n = skeleton.joint_count();
  std::vector<glm::vec3> world(n);
  mesh.inverse_bind.resize(n);
  for (int j = 0; j < n; ++j) {
    world[j] = (skeleton.parents[j] >= 0 ? world[skeleton.parents[j]] : glm::vec3(0.0f)) +
               skeleton.offsets[j];
    mesh.inverse_bind[j] = glm::translate(glm::mat4(1.0f), -world[j]);
  }
  try {
    mesh.validate(n);
  } catch (const std::invalid_argument& e) {  // a skeleton shape the builder does not handle
    throw InputError(std::string("humanoid mesh: ") + e.what());
  }
  return mesh;
}

SkinnedMesh make_humanoid_mesh(const Skeleton& skeleton, const std::string& source,
                               const HumanoidMeshParams& params) {
  try {
    return make_humanoid_mesh(skeleton, params);
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  }
}

}  // namespace crowdsynth
