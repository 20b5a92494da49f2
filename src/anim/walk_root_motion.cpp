#include "anim/walk_root_motion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "anim/forward_kinematics.h"
#include "anim/leg_ik.h"

namespace crowdsynth {
namespace {

// 5 mm: above the frame-to-frame jitter of two planted ankles in double support (< 2 mm in the
// synthesized styles), far below a swing foot's lift (> 5 cm), so the planted foot changes once
// per step, when the landing foot has settled.
constexpr float kPlantSwitchMargin = 0.005f;
// Share of the leg's length a planted leg may stretch to: 0.999 keeps the knee's bend plane
// defined (solve_leg_ik stops 1e-4 short of the full length).
constexpr float kReachShare = 0.999f;

// Frames per gait cycle: twice the mean number of frames between the first and the last plant
// switch per step (a fraction: the oscillators' cycle is not a whole number of frames); 0 when
// the walk has fewer than three switches (too short to know its cycle).
double cycle_frames(const std::vector<int8_t>& planted) {
  int first = -1, last = -1, switches = 0;
  for (size_t f = 1; f < planted.size(); ++f)
    if (planted[f] != planted[f - 1]) {
      if (first < 0) first = int(f);
      last = int(f);
      ++switches;
    }
  if (switches < 3) return 0.0;
  return 2.0 * double(last - first) / double(switches - 1);
}

// Centred mean of `path` over a window of `width` frames: each frame weighs by how much of its
// own frame interval [d - 1/2, d + 1/2] lies in [-width/2, width/2], so a path periodic in
// `width` frames is averaged over one period. Near the ends the window shrinks symmetrically
// (to the frames that exist on both sides), so the first and last frames keep their positions.
std::vector<glm::vec2> cycle_mean(const std::vector<glm::vec2>& path, double width) {
  const int n = int(path.size());
  std::vector<glm::vec2> out(path.size());
  for (int f = 0; f < n; ++f) {
    const double half = std::min({0.5 * width, double(f) + 0.5, double(n - 1 - f) + 0.5});
    const int reach = int(std::ceil(half - 0.5));
    glm::dvec2 sum(0.0);
    double weight = 0.0;
    for (int d = -reach; d <= reach; ++d) {
      const double w = std::min(double(d) + 0.5, half) - std::max(double(d) - 0.5, -half);
      if (w <= 0.0) continue;
      sum += w * glm::dvec2(path[size_t(f + d)]);
      weight += w;
    }
    out[size_t(f)] = glm::vec2(sum / weight);
  }
  return out;
}

// Per foot, the horizontal correction that holds it planted: `error` on the frames where it is
// the planted foot, and between two such spans a smoothstep from the value where it lifted to
// the value of the frame before it is planted again (there the anchored path puts it where it
// will stay, so it does not jump on touch-down); held before the first and after the last span.
std::vector<glm::vec2> foot_correction(const std::vector<int8_t>& planted, int foot,
                                       const std::vector<glm::vec2>& error) {
  const int n = int(planted.size());
  std::vector<glm::vec2> out(planted.size(), glm::vec2(0.0f));
  int prev = -1;  // last planted frame of this foot
  for (int f = 0; f < n; ++f) {
    if (planted[size_t(f)] == foot) {
      out[size_t(f)] = error[size_t(f)];
      prev = f;
      continue;
    }
    int next = f;
    while (next < n && planted[size_t(next)] != foot) ++next;
    if (prev < 0 && next >= n) return out;  // never planted: no correction
    for (int g = f; g < next; ++g) {
      if (prev < 0) {
        out[size_t(g)] = error[size_t(next - 1)];
      } else if (next >= n) {
        out[size_t(g)] = error[size_t(prev)];
      } else {
        const float t = float(g - prev) / float(next - 1 - prev);
        const float s = t * t * (3.0f - 2.0f * t);
        out[size_t(g)] = (1.0f - s) * error[size_t(prev)] + s * error[size_t(next - 1)];
      }
    }
    f = next - 1;
  }
  return out;
}

// `target` raised, if need be, to where the leg (posed in `world`) reaches it from the hip within
// kReachShare of its full length: a stretched planted leg lifts its ankle a little (heel off)
// rather than sliding. Unchanged when the horizontal distance alone is out of reach (then
// solve_leg_ik falls short; no frame of the shipped model's styles, nor of a 4-source model's,
// does at 30 or 60 fps).
glm::vec3 within_reach(const Skeleton& sk, const LegJoints& leg, std::span<const glm::mat4> world,
                       glm::vec3 target) {
  const glm::vec3 hip = glm::vec3(world[size_t(leg.hip)][3]);
  const float reach = kReachShare * (glm::length(sk.offsets[size_t(leg.knee)]) +
                                     glm::length(sk.offsets[size_t(leg.ankle)]));
  const glm::vec3 d = target - hip;
  const float across = glm::length(glm::vec2(d.x, d.z));
  if (glm::length(d) <= reach || across >= reach) return target;
  target.y = std::max(target.y, hip.y - std::sqrt(reach * reach - across * across));
  return target;
}

// Poses the walk's frame f with its root at a given position (forward kinematics into world).
struct WalkPoser {
  const Skeleton& sk;
  const SynthesizedWalk& walk;
  std::vector<glm::vec3> translations;
  std::vector<glm::mat4> world;

  WalkPoser(const Skeleton& skeleton, const SynthesizedWalk& w)
      : sk(skeleton), walk(w), translations(skeleton.offsets),
        world(static_cast<size_t>(skeleton.joint_count())) {}

  void pose(size_t f, glm::vec3 root) {
    const size_t joints = size_t(sk.joint_count());
    translations[0] = root;
    forward_kinematics(sk, std::span<const glm::quat>(walk.local_rotations.data() + f * joints, joints),
                       translations, glm::mat4(1.0f), world);
  }
};

// Step 1: the path (written into the walk's root x and z) that keeps the planted ankle still,
// with the planted foot of every frame.
void anchor_planted_path(const LegJoints (&legs)[2], SynthesizedWalk& walk, WalkPoser& poser,
                         std::vector<glm::vec2>& anchored, std::vector<int8_t>& planted) {
  const size_t frames = size_t(walk.frame_count);
  const std::vector<glm::mat4>& world = poser.world;
  anchored.assign(frames, glm::vec2(0.0f));
  planted.assign(frames, 0);
  glm::vec2 prev_rel[2]{};
  int plant = -1;
  for (size_t f = 0; f < frames; ++f) {
    glm::vec3& root = walk.root_positions[f];
    poser.pose(f, glm::vec3(0.0f, root.y, 0.0f));
    glm::vec2 rel[2];
    float height[2];
    for (int k = 0; k < 2; ++k) {
      rel[k] = glm::vec2(world[size_t(legs[k].ankle)][3].x, world[size_t(legs[k].ankle)][3].z);
      height[k] = world[size_t(legs[k].ankle)][3].y;
    }
    // A landing ankle is the lower one while it still swings forwards for a few frames; the
    // planted ankle travels backwards under the pelvis. So the plant changes to a lower ankle
    // that also travels backwards (along the pelvis's forward direction) at least as fast, as
    // the scenes' locomotion decides (crowd/foot_locomotion.h); the lower-ankle rule alone
    // anchored the root to the swinging foot and the walk fell 13-36 % short of the style's speed.
    const glm::vec3 ahead = glm::mat3(world[0]) * glm::vec3(0.0f, 0.0f, 1.0f);
    const glm::vec2 flat(ahead.x, ahead.z);
    const glm::vec2 forward =
        glm::length(flat) > 1e-6f ? glm::normalize(flat) : glm::vec2(0.0f, 1.0f);
    if (plant < 0) {
      plant = height[0] <= height[1] ? 0 : 1;
    } else {
      const int other = 1 - plant;
      const bool back = glm::dot(rel[other] - prev_rel[other], forward) <=
                        glm::dot(rel[plant] - prev_rel[plant], forward);
      if (height[other] < height[plant] - kPlantSwitchMargin && back) plant = other;
    }
    if (f > 0) {
      const glm::vec2 xz = anchored[f - 1] + prev_rel[plant] - rel[plant];
      root.x = xz.x;
      root.z = xz.y;
    }
    anchored[f] = glm::vec2(root.x, root.z);
    planted[f] = int8_t(plant);
    prev_rel[0] = rel[0];
    prev_rel[1] = rel[1];
  }
}

// Step 2: the root on the anchored path's mean over one gait cycle (no speed ripple within the
// stride); the legs take up the difference so the planted ankle stays where step 1 put it.
void smooth_root_turn_legs(const LegJoints (&legs)[2], SynthesizedWalk& walk, WalkPoser& poser,
                           const std::vector<glm::vec2>& anchored,
                           const std::vector<int8_t>& planted, double cycle) {
  const Skeleton& sk = poser.sk;
  const size_t joints = size_t(sk.joint_count());
  const size_t frames = size_t(walk.frame_count);
  const std::vector<glm::mat4>& world = poser.world;
  const std::vector<glm::vec2> smooth = cycle_mean(anchored, cycle);
  std::vector<glm::vec2> error(frames);
  for (size_t f = 0; f < frames; ++f) error[f] = anchored[f] - smooth[f];
  const std::vector<glm::vec2> correction[2] = {foot_correction(planted, 0, error),
                                                foot_correction(planted, 1, error)};
  for (size_t f = 0; f < frames; ++f) {
    const std::span<glm::quat> rotations(walk.local_rotations.data() + f * joints, joints);
    glm::vec3& root = walk.root_positions[f];
    root.x = smooth[f].x;
    root.z = smooth[f].y;
    poser.pose(f, root);
    glm::vec3 target[2];
    for (int k = 0; k < 2; ++k)
      target[k] = glm::vec3(world[size_t(legs[k].ankle)][3]) +
                  glm::vec3(correction[k][f].x, 0.0f, correction[k][f].y);
    const int p = planted[f];
    target[p] = within_reach(sk, legs[p], world, target[p]);
    for (int k = 0; k < 2; ++k) solve_leg_ik(sk, legs[k], world, target[k], rotations);
  }
}

}  // namespace

void plant_walk_feet(const SynergyModel& model, SynthesizedWalk& walk) {
  const Skeleton& sk = model.skeleton;
  const int joints = sk.joint_count();
  if (walk.local_rotations.size() != size_t(walk.frame_count) * size_t(joints) ||
      walk.root_positions.size() != size_t(walk.frame_count))
    throw std::invalid_argument("plant_walk_feet: the walk does not match the model's skeleton");
  const LegJoints legs[2] = {find_leg(sk, 0), find_leg(sk, 1)};
  WalkPoser poser(sk, walk);
  std::vector<glm::vec2> anchored;
  std::vector<int8_t> planted;
  anchor_planted_path(legs, walk, poser, anchored, planted);
  const double cycle = cycle_frames(planted);
  if (cycle < 2.0) return;
  smooth_root_turn_legs(legs, walk, poser, anchored, planted, cycle);
}

}  // namespace crowdsynth
