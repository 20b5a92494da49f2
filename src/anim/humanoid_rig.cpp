#include "anim/humanoid_rig.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include "base/input_error.h"

namespace crowdsynth {
namespace {

// Segment lengths as fractions of stature H (Drillis & Contini 1966, as tabulated in D. A. Winter,
// "Biomechanics and Motor Control of Human Movement", 4th ed., fig. 4.1).
constexpr float kThighPlusShin = 0.245f + 0.246f;
constexpr float kShoulderAboveAnkle = 0.818f - 0.039f;
constexpr float kShoulderToCrown = 0.182f;
constexpr float kHeadToShoulderCrown = 0.70f;  // chin-crown (0.130 H) / shoulder-crown (0.182 H)
// Toe tip in front of the ankle (foot length 0.152 H, about a quarter of it behind the ankle, plus
// a shoe) and hand length 0.108 H: used when the skeleton's end sites are shorter than this.
constexpr float kMinFootFront = 0.10f, kFootFront = 0.115f;
constexpr float kMinHand = 0.09f, kHand = 0.105f;
// Half-width of the linear-blend transition across a joint: about the limb radius at knees,
// elbows, hips, shoulders and along the spine, less at wrists, ankles and toes (so hands and feet
// stay rigid), and at most 0.3 of each adjacent bone (which keeps neighbouring transitions apart,
// so at most two bones influence a point).
constexpr float kMaxBlend = 0.04f, kMaxBlendDistal = 0.025f, kBlendFraction = 0.3f;

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool contains(const std::string& s, std::string_view word) {
  return s.find(word) != std::string::npos;
}

// `word` followed by a digit, e.g. DAZ "rMid1", "lRing2".
bool contains_numbered(const std::string& s, std::string_view word) {
  for (size_t p = s.find(word); p != std::string::npos; p = s.find(word, p + 1)) {
    size_t e = p + word.size();
    if (e < s.size() && std::isdigit(static_cast<unsigned char>(s[e]))) return true;
  }
  return false;
}

// Joints that carry no body geometry of their own.
bool ignored_name(const std::string& n) {
  for (std::string_view w :
       {"finger", "thumb", "index", "pinky", "pinkie", "eye", "jaw", "tongue", "carpal", "nub"})
    if (contains(n, w)) return true;
  return contains_numbered(n, "mid") || contains_numbered(n, "ring");
}

bool twist_name(const std::string& n) {
  return contains(n, "roll") || contains(n, "twist");
}

bool knee_name(const std::string& n) {
  for (std::string_view w : {"knee", "tibia", "shin", "calf", "lowerleg", "lowleg"})
    if (contains(n, w)) return true;
  return n.size() >= 3 && n.compare(n.size() - 3, 3, "leg") == 0 && !contains(n, "up");
}

bool elbow_name(const std::string& n) {
  for (std::string_view w : {"elbow", "radius", "ulna", "forearm", "lowerarm", "lowarm"})
    if (contains(n, w)) return true;
  return false;
}

enum class Part { None, Leg, Arm, Head };

Part classify(const std::vector<std::string>& names) {
  static const std::string_view kLeg[] = {"toe",   "foot",  "ankle", "knee", "tibia",  "shin",
                                          "femur", "thigh", "leg",   "calf", "buttock"};
  static const std::string_view kArm[] = {"hand",     "wrist",    "elbow",   "radius",
                                          "ulna",     "arm",      "humerus", "shldr",
                                          "shoulder", "clavicle", "collar"};
  static const std::string_view kHead[] = {"head", "neck", "skull"};
  int leg = 0, arm = 0, head = 0;
  for (const std::string& n : names) {
    for (auto w : kLeg) leg += contains(n, w);
    for (auto w : kArm) arm += contains(n, w);
    for (auto w : kHead) head += contains(n, w);
  }
  const int best = std::max({leg, arm, head});
  if (best == 0 || (leg == best) + (arm == best) + (head == best) > 1) return Part::None;
  return leg == best ? Part::Leg : arm == best ? Part::Arm : Part::Head;
}

struct Analysis {
  const Skeleton& sk;
  std::vector<glm::vec3> pos;
  std::vector<std::string> lname;
  std::vector<uint8_t> active;
  float eps = 1e-6f;

  std::vector<int> path_to(int j) const {
    std::vector<int> p;
    for (; j >= 0; j = sk.parents[j]) p.push_back(j);
    std::reverse(p.begin(), p.end());
    return p;
  }
};

float path_length(const Analysis& a, const std::vector<int>& path) {
  float len = 0.0f;
  for (size_t i = 1; i < path.size(); ++i) len += glm::length(a.pos[path[i]] - a.pos[path[i - 1]]);
  return len;
}

// Distinct points of a joint path with the first and last joint found at each.
struct PointJoints {
  std::vector<glm::vec3> points;
  std::vector<int> first, last;
};

PointJoints distinct_points(const Analysis& a, const std::vector<int>& path) {
  PointJoints pj;
  for (int j : path) {
    if (!pj.points.empty() && glm::length(a.pos[j] - pj.points.back()) <= a.eps) {
      pj.last.back() = j;
      continue;
    }
    pj.points.push_back(a.pos[j]);
    pj.first.push_back(j);
    pj.last.push_back(j);
  }
  return pj;
}

// Chain over increasing coordinates: owners_between[k] owns (coords[k], coords[k+1]).
// max_blend[k] limits the transition at coords[k].
WeightChain make_chain(const std::vector<float>& coords, const std::vector<int>& owners_between,
                       int before, int after, const std::vector<float>& max_blend) {
  WeightChain c;
  c.owners.push_back(before);
  std::vector<float> limit;
  for (size_t k = 0; k < coords.size(); ++k) {
    const int next = k < owners_between.size() ? owners_between[k] : after;
    if (next == c.owners.back()) continue;
    c.knots.push_back(coords[k]);
    c.owners.push_back(next);
    limit.push_back(max_blend[k]);
  }
  const size_t n = c.knots.size();
  c.blend.resize(n);
  for (size_t k = 0; k < n; ++k) {
    float b = limit[k];
    if (k > 0) b = std::min(b, kBlendFraction * (c.knots[k] - c.knots[k - 1]));
    if (k + 1 < n) b = std::min(b, kBlendFraction * (c.knots[k + 1] - c.knots[k]));
    c.blend[k] = std::max(b, 1e-6f);
  }
  return c;
}

HumanoidLimb make_limb(const Analysis& a, const std::vector<int>& path, bool is_leg) {
  const PointJoints pj = distinct_points(a, path);
  HumanoidLimb limb;
  limb.points = pj.points;
  const int n = static_cast<int>(pj.points.size());
  const std::string what = is_leg ? "leg" : "arm";
  if (n < 3)
    throw InputError("humanoid mesh: the " + what + " ending at joint '" + a.sk.names[path.back()] +
                     "' has fewer than three distinct joints");
  for (int k = 1; k < n; ++k) limb.owners.push_back(a.sk.parents[pj.first[k]]);
  // Knee / elbow by name, else between the two consecutive bones of greatest total length.
  int middle = -1;
  for (int k = 1; k + 1 < n && middle < 0; ++k)
    if (is_leg ? knee_name(a.lname[pj.first[k]]) : elbow_name(a.lname[pj.first[k]])) middle = k;
  if (middle < 0) {
    float best = -1.0f;
    for (int k = 1; k + 1 < n; ++k) {
      float len = glm::length(pj.points[k] - pj.points[k - 1]) +
                  glm::length(pj.points[k + 1] - pj.points[k]);
      if (len > best) best = len, middle = k;
    }
  }
  limb.middle = middle;
  limb.upper = middle - 1;
  if (limb.upper > 0 && twist_name(a.lname[pj.first[limb.upper]])) --limb.upper;
  limb.lower = middle + 1;
  if (limb.lower + 1 < n && twist_name(a.lname[pj.first[limb.lower]])) ++limb.lower;
  if (is_leg && limb.lower + 1 < n && !a.sk.is_end_site[pj.first[limb.lower + 1]])
    limb.toe = limb.lower + 1;
  // The owner of an extrapolated tip: the last joint at the tip that is not an end site.
  const int last_joint = pj.last.back();
  int tip_owner = limb.owners.back();
  if (!a.sk.is_end_site[last_joint])
    tip_owner = last_joint;
  else if (pj.first.back() != last_joint)
    tip_owner = a.sk.parents[last_joint];
  limb.owners.push_back(tip_owner);
  return limb;
}

void update_arc(HumanoidLimb& limb) {
  limb.arc.assign(limb.points.size(), 0.0f);
  for (size_t k = 1; k < limb.points.size(); ++k)
    limb.arc[k] = limb.arc[k - 1] + glm::length(limb.points[k] - limb.points[k - 1]);
}

// Makes the part beyond `lower` (foot or hand) at least min_len long, extending to `len`
// along the last bone after `lower`, or along `fallback_dir` when there is none.
void extend_tip(HumanoidLimb& limb, float min_len, float len, glm::vec3 fallback_dir) {
  update_arc(limb);
  const float have = limb.arc.back() - limb.arc[limb.lower];
  if (have >= min_len) {
    limb.owners.pop_back();  // no extrapolated segment
    return;
  }
  glm::vec3 dir = fallback_dir;
  const size_t last = limb.points.size() - 1;
  if (static_cast<int>(last) > limb.lower) {
    glm::vec3 d = limb.points[last] - limb.points[last - 1];
    if (glm::length(d) > 1e-3f * len) dir = glm::normalize(d);
  }
  limb.points.push_back(limb.points[last] + dir * (len - have));
  update_arc(limb);
}

glm::vec3 safe_normalize(glm::vec3 v, glm::vec3 fallback) {
  const float l = glm::length(v);
  return l > 1e-8f ? v / l : fallback;
}

// Joint positions, lower-case names and the active joints (those with body geometry).
Analysis analyse_joints(const Skeleton& sk) {
  sk.validate();
  const int n = sk.joint_count();
  if (n > 65535)
    throw InputError("humanoid mesh: " + std::to_string(n) + " joints (at most 65535)");
  Analysis a{sk, std::vector<glm::vec3>(n), std::vector<std::string>(n), std::vector<uint8_t>(n)};
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (int j = 0; j < n; ++j) {
    a.pos[j] = (sk.parents[j] >= 0 ? a.pos[sk.parents[j]] : glm::vec3(0.0f)) + sk.offsets[j];
    a.lname[j] = lower(sk.names[j]);
    a.active[j] = !ignored_name(a.lname[j]) && (sk.parents[j] < 0 || a.active[sk.parents[j]]);
    lo = glm::min(lo, a.pos[j]);
    hi = glm::max(hi, a.pos[j]);
  }
  const float extent = glm::length(hi - lo);
  if (!(extent > 0.0f) || !std::isfinite(extent))
    throw InputError("humanoid mesh: skeleton has no extent (all joints at one point)");
  a.eps = 1e-5f * extent;
  return a;
}

struct LimbEnds {
  std::vector<int> legs, arms, heads;  // two legs, zero or two arms, at least one head
};

// The leaves of the active tree that end the legs, the arms and the head.
LimbEnds find_limb_ends(const Analysis& a) {
  const Skeleton& sk = a.sk;
  const int n = sk.joint_count();
  // Leaves of the active tree, classified by the names along their paths.
  std::vector<int> child_count(n, 0);
  for (int j = 1; j < n; ++j)
    if (a.active[j]) ++child_count[sk.parents[j]];
  std::vector<int> leaves;
  for (int j = 1; j < n; ++j)
    if (a.active[j] && child_count[j] == 0) leaves.push_back(j);
  std::vector<int> legs, arms, heads;
  for (int leaf : leaves) {
    std::vector<std::string> names;
    for (int j : a.path_to(leaf))
      if (j != 0) names.push_back(a.lname[j]);
    switch (classify(names)) {
      case Part::Leg:
        legs.push_back(leaf);
        break;
      case Part::Arm:
        arms.push_back(leaf);
        break;
      case Part::Head:
        heads.push_back(leaf);
        break;
      case Part::None:
        break;
    }
  }
  // Longest chains first (real limbs over IK targets and props that share their names).
  auto by_length = [&](int x, int y) {
    auto px = a.path_to(x), py = a.path_to(y);
    if (px.size() != py.size()) return px.size() > py.size();
    return path_length(a, px) > path_length(a, py);
  };
  std::sort(legs.begin(), legs.end(), by_length);
  std::sort(arms.begin(), arms.end(), by_length);
  auto by_height = [&](int x, int y) { return a.pos[x].y > a.pos[y].y; };
  std::sort(heads.begin(), heads.end(), by_height);
  if (legs.size() < 2 || heads.empty()) {
    // Geometric fallback: the two lowest leaves are feet, the highest is the head, the rest arms.
    std::vector<int> sorted = leaves;
    std::sort(sorted.begin(), sorted.end(), by_height);
    if (sorted.size() < 3)
      throw InputError("humanoid mesh: skeleton has " + std::to_string(sorted.size()) +
                       " limb ends; need two legs and a spine with a head");
    heads = {sorted.front()};
    legs = {sorted[sorted.size() - 1], sorted[sorted.size() - 2]};
    arms.assign(sorted.begin() + 1, sorted.end() - 2);
    std::sort(arms.begin(), arms.end(), by_length);
  }
  legs.resize(2);
  if (arms.size() < 2) {
    // Arms not named: the two longest remaining chains.
    arms.clear();
    for (int leaf : leaves)
      if (leaf != legs[0] && leaf != legs[1] && leaf != heads.front()) arms.push_back(leaf);
    std::sort(arms.begin(), arms.end(), by_length);
  }
  if (arms.size() > 2) arms.resize(2);
  if (arms.size() == 1) arms.clear();
  return {legs, arms, heads};
}

// The rig's legs and arms from where they branch off the spine; returns the joint the arms hang
// from (-1 without arms).
int build_limbs(const Analysis& a, const std::vector<int>& spine, const LimbEnds& ends,
                HumanoidRig& rig) {
  const Skeleton& sk = a.sk;
  const std::vector<int>& legs = ends.legs;
  const std::vector<int>& arms = ends.arms;
  auto branch_index = [&](const std::vector<int>& path) {
    size_t b = 0;
    while (b + 1 < path.size() && b + 1 < spine.size() && path[b + 1] == spine[b + 1]) ++b;
    return b;
  };
  for (int i = 0; i < 2; ++i) {
    const std::vector<int> path = a.path_to(legs[i]);
    const size_t b = branch_index(path);
    if (b + 1 >= path.size())
      throw InputError("humanoid mesh: leg '" + sk.names[legs[i]] +
                       "' does not branch off the spine");
    rig.legs[i] = make_limb(a, std::vector<int>(path.begin() + b, path.end()), true);
  }
  int arm_branch = -1;
  size_t arm_branch_depth = 0;
  for (int leaf : arms) {
    const std::vector<int> path = a.path_to(leaf);
    const size_t b = branch_index(path);
    rig.arms.push_back(make_limb(a, std::vector<int>(path.begin() + b, path.end()), false));
    if (b >= arm_branch_depth) arm_branch_depth = b, arm_branch = path[b];
  }
  return arm_branch;
}

// The head joint, the axes, the stature, the widths and long enough feet and hands; returns the
// shoulder centre.
glm::vec3 fit_axes(const Analysis& a, const std::vector<int>& spine, HumanoidRig& rig) {
  const Skeleton& sk = a.sk;
  // Axes and stature.
  const glm::vec3 world_up(0, 1, 0);
  glm::vec3 hip0 = rig.legs[0].points[rig.legs[0].upper],
            hip1 = rig.legs[1].points[rig.legs[1].upper];
  rig.hip_centre = 0.5f * (hip0 + hip1);
  glm::vec3 ankles =
      0.5f * (rig.legs[0].points[rig.legs[0].lower] + rig.legs[1].points[rig.legs[1].lower]);
  int head_joint = -1;
  for (size_t k = 1; k < spine.size() && head_joint < 0; ++k)
    if (!sk.is_end_site[spine[k]] && contains(a.lname[spine[k]], "head")) head_joint = spine[k];
  for (size_t k = spine.size(); k-- > 0 && head_joint < 0;)
    if (!sk.is_end_site[spine[k]]) head_joint = spine[k];
  rig.head_joint = head_joint;
  glm::vec3 shoulder_centre = a.pos[head_joint];
  if (!rig.arms.empty())
    shoulder_centre =
        0.5f * (rig.arms[0].points[rig.arms[0].upper] + rig.arms[1].points[rig.arms[1].upper]);
  rig.up = safe_normalize(shoulder_centre - rig.hip_centre, world_up);
  if (glm::dot(rig.up, world_up) < 0.7f) rig.up = world_up;
  float leg_len = 0.0f;
  for (auto& leg : rig.legs) {
    update_arc(leg);
    leg_len += 0.5f * (leg.arc[leg.lower] - leg.arc[leg.upper]);
  }
  float stature = leg_len / kThighPlusShin;
  if (!rig.arms.empty())
    stature = 0.5f * (stature + glm::dot(shoulder_centre - ankles, rig.up) / kShoulderAboveAnkle);
  if (!(stature > 0.0f) || !std::isfinite(stature))
    throw InputError("humanoid mesh: cannot estimate the body height (legs of zero length?)");
  rig.stature = stature;

  // Feet and hands long enough to see; then the facing from the feet.
  glm::vec3 fwd_guess(0.0f);
  for (auto& leg : rig.legs) {
    glm::vec3 d = leg.points.back() - leg.points[leg.lower];
    fwd_guess += d - world_up * glm::dot(d, world_up);
  }
  glm::vec3 lateral = hip0 - hip1;
  lateral = safe_normalize(lateral - rig.up * glm::dot(lateral, rig.up), glm::vec3(1, 0, 0));
  glm::vec3 forward = glm::cross(lateral, rig.up);
  if (glm::dot(forward, fwd_guess) < 0.0f) forward = -forward;
  for (auto& leg : rig.legs) extend_tip(leg, kMinFootFront * stature, kFootFront * stature, forward);
  for (auto& arm : rig.arms) {
    glm::vec3 fore = safe_normalize(arm.points[arm.lower] - arm.points[arm.middle], -world_up);
    extend_tip(arm, kMinHand * stature, kHand * stature, fore);
  }
  rig.lateral = lateral;
  rig.forward = forward;
  rig.hip_half_width = 0.5f * std::abs(glm::dot(hip0 - hip1, lateral));
  rig.shoulder_half_width = 0.1f * stature;
  if (!rig.arms.empty()) {
    glm::vec3 d = rig.arms[0].points[rig.arms[0].upper] - rig.arms[1].points[rig.arms[1].upper];
    rig.shoulder_half_width = 0.5f * std::abs(glm::dot(d, lateral));
  }
  return shoulder_centre;
}

// The shoulder, head and crown heights and the spine centreline knots.
void fit_head_and_spine(const Analysis& a, const std::vector<int>& spine, glm::vec3 shoulder_centre,
                        HumanoidRig& rig) {
  const float stature = rig.stature;
  const int head_joint = rig.head_joint;
  // Heights along the torso axis; the head and the crown.
  auto height = [&](glm::vec3 p) { return glm::dot(p - rig.hip_centre, rig.up); };
  rig.shoulder_height = rig.arms.empty() ? 0.288f * stature : height(shoulder_centre);
  const float h_head = height(a.pos[head_joint]);
  const int leaf = spine.back();
  const float h_leaf = height(a.pos[leaf]);
  const bool trusted = leaf != head_joint && h_leaf - h_head >= 0.05f * stature &&
                       h_leaf >= rig.shoulder_height + 0.1f * stature;
  rig.crown = trusted ? a.pos[leaf]
                      : a.pos[head_joint] +
                            rig.up * std::max(0.03f * stature,
                                              rig.shoulder_height + kShoulderToCrown * stature - h_head);
  const float h_crown = height(rig.crown);
  rig.head_height =
      std::clamp(kHeadToShoulderCrown * (h_crown - rig.shoulder_height), 0.10f * stature, 0.135f * stature);

  // Spine centreline knots: hip centre, spine joints in increasing height, crown.
  auto offset_of = [&](glm::vec3 p) { return p - rig.hip_centre - rig.up * height(p); };
  rig.spine_height = {0.0f};
  rig.spine_offset = {glm::vec3(0.0f)};
  for (int j : spine) {
    const float h = height(a.pos[j]);
    if (h > rig.spine_height.back() + 0.02f * stature && h < h_crown - 0.02f * stature) {
      rig.spine_height.push_back(h);
      rig.spine_offset.push_back(offset_of(a.pos[j]));
    }
  }
  rig.spine_height.push_back(std::max(h_crown, rig.spine_height.back() + 0.02f * stature));
  rig.spine_offset.push_back(offset_of(rig.crown));
}

// The skinning weight chains of the torso, the neck and the limbs.
void build_weight_chains(const Analysis& a, const std::vector<int>& spine, int arm_branch,
                         HumanoidRig& rig) {
  const Skeleton& sk = a.sk;
  const float stature = rig.stature;
  const int head_joint = rig.head_joint;
  auto height = [&](glm::vec3 p) { return glm::dot(p - rig.hip_centre, rig.up); };
  // Height-based weight chains of the spine: the torso stops at the joint the arms hang from.
  auto height_chain = [&](int top_joint) {
    std::vector<int> joints;
    for (int j : spine) {
      joints.push_back(j);
      if (j == top_joint) break;
    }
    const PointJoints pj = distinct_points(a, joints);
    std::vector<float> coords;
    std::vector<int> owners;
    float last = -std::numeric_limits<float>::max();
    for (size_t k = 0; k < pj.points.size(); ++k) {
      const float h = height(pj.points[k]);
      if (k > 0 && h <= last + 0.005f * stature) continue;
      if (k > 0) owners.push_back(sk.parents[pj.first[k]]);
      coords.push_back(h);
      last = h;
    }
    // owners[i] is the bone arriving at coords[i+1]; re-index as "owns (coords[i], coords[i+1])".
    std::vector<int> between(owners.begin(), owners.end());
    return make_chain(coords, between, spine.front(), top_joint,
                      std::vector<float>(coords.size(), kMaxBlend * stature));
  };
  rig.torso_weights = height_chain(arm_branch >= 0 ? arm_branch : head_joint);
  rig.neck_weights = height_chain(head_joint);
  auto limb_chain = [&](HumanoidLimb& limb) {
    std::vector<float> max_blend(limb.arc.size(), kMaxBlend * stature);
    for (size_t k = static_cast<size_t>(limb.lower); k < max_blend.size(); ++k)
      max_blend[k] = kMaxBlendDistal * stature;
    limb.weights =
        make_chain(limb.arc, limb.owners, limb.owners.front(), limb.owners.back(), max_blend);
  };
  for (auto& limb : rig.arms) limb_chain(limb);
  for (auto& limb : rig.legs) limb_chain(limb);
}

}  // namespace

JointWeights WeightChain::at(float x) const {
  JointWeights w;
  size_t k = 0;
  while (k < knots.size() && x > knots[k] + blend[k]) ++k;
  if (k < knots.size() && x >= knots[k] - blend[k]) {
    float u = std::clamp((x - (knots[k] - blend[k])) / (2.0f * blend[k]), 0.0f, 1.0f);
    u = u * u * (3.0f - 2.0f * u);
    w.joints = glm::u16vec4(owners[k], owners[k + 1], 0, 0);
    w.weights = glm::vec4(1.0f - u, u, 0.0f, 0.0f);
    if (u >= 1.0f) w.joints = glm::u16vec4(owners[k + 1], 0, 0, 0), w.weights = {1, 0, 0, 0};
    if (u <= 0.0f) w.joints = glm::u16vec4(owners[k], 0, 0, 0), w.weights = {1, 0, 0, 0};
    return w;
  }
  w.joints = glm::u16vec4(owners[k], 0, 0, 0);
  w.weights = glm::vec4(1, 0, 0, 0);
  return w;
}

glm::vec3 HumanoidRig::spine_point(float height) const {
  glm::vec3 offset = spine_offset.front();
  if (height >= spine_height.back()) {
    offset = spine_offset.back();
  } else if (height > spine_height.front()) {
    size_t k = 1;
    while (spine_height[k] < height) ++k;
    float t = (height - spine_height[k - 1]) / (spine_height[k] - spine_height[k - 1]);
    offset = glm::mix(spine_offset[k - 1], spine_offset[k], t);
  }
  return hip_centre + up * height + offset;
}

HumanoidRig analyse_humanoid(const Skeleton& sk) {
  const Analysis a = analyse_joints(sk);
  const LimbEnds ends = find_limb_ends(a);
  const std::vector<int> spine = a.path_to(ends.heads.front());
  HumanoidRig rig;
  const int arm_branch = build_limbs(a, spine, ends, rig);
  const glm::vec3 shoulder_centre = fit_axes(a, spine, rig);
  fit_head_and_spine(a, spine, shoulder_centre, rig);
  build_weight_chains(a, spine, arm_branch, rig);
  return rig;
}

}  // namespace crowdsynth
