#include "anim/walk_root_motion.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <glm/gtc/constants.hpp>

#include "anim/forward_kinematics.h"
#include "anim/humanoid_mesh.h"
#include "anim/leg_ik.h"
#include "anim/sole_points.h"

namespace crowdsynth {
namespace {

// 5 mm: above the frame-to-frame jitter of two planted ankles in double support (< 2 mm in the
// synthesized styles), far below a swing foot's lift (> 5 cm), so the planted foot changes once
// per step, when the landing foot has settled.
constexpr float kPlantSwitchMargin = 0.005f;
// Share of the leg's length a planted leg may stretch to: 0.999 keeps the knee's bend plane
// defined (solve_leg_ik stops 1e-4 short of the full length).
constexpr float kReachShare = 0.999f;
// Swing clearance (step 3): a foot that is not planted and moves faster than kFast[0] (fully from
// kFast[1]; the horizontal speed of its sole's centroid in the pose of step 2, averaged over
// kWeightWindow) is turned toe up about its ankle,
// and where that is not enough lifted by its leg, so that the lowest sole vertex of the
// procedural humanoid stays above the ground by leg_ik.h's soft_clearance (1.5 cm); the toe turns
// at most kMaxToeLift. The synthesized CMU styles bring the landing foot down toe first
// while it still swings forwards at 4 m/s (straight: its toe passed 3 mm over the floor before the
// heel came down), brisk's heel skims the floor at 5 m/s, and the 100STYLE styles drag the toe at
// 2-3 m/s as they push off (docs/feet.md). A slow foot (a planted one, a toe pivoting on the
// ground, a heel settling) keeps the model's pose.
constexpr float kFast[2] = {0.75f, 1.5f};  // m/s
constexpr double kWeightWindow = 0.1;       // seconds
// Step 2b: a planted foot keeps the heading it was planted with; the correction fades out over
// this long once it is let go (the toe-off), so the foot turns back to the model's heading
// smoothly.
constexpr double kHeadingRelease = 0.2;    // seconds
// Step 3a: a sole lower than this is lifted towards the ground on a quadratic (below -kFloorBlend
// fully onto it; at 0, 1.25 mm up), so the lift's slope has no kink.
constexpr float kFloorBlend = 0.005f;  // metres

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

// Lowest of `points` (world) turned by `angle` about `axis` through `pivot`.
float lowest_turned(std::span<const glm::vec3> points, glm::vec3 pivot, glm::vec3 axis, float angle) {
  const glm::quat r = glm::angleAxis(angle, axis);
  float low = INFINITY;
  for (const glm::vec3& p : points) low = std::min(low, pivot.y + (r * (p - pivot)).y);
  return low;
}

// The smallest toe-up turn in [0, kMaxToeLift] that lifts the lowest point to `want` (the best
// of a 1-degree scan where none does), refined by bisection.
float toe_lift_angle(std::span<const glm::vec3> points, glm::vec3 pivot, glm::vec3 axis, float want) {
  const float step = glm::radians(1.0f);
  float best = 0.0f, best_low = lowest_turned(points, pivot, axis, 0.0f);
  if (best_low >= want) return 0.0f;
  for (float a = step; a <= kMaxToeLift + 1e-6f; a += step) {
    const float low = lowest_turned(points, pivot, axis, a);
    if (low >= want) {
      float lo = a - step, hi = a;
      for (int i = 0; i < 20; ++i) {
        const float mid = 0.5f * (lo + hi);
        (lowest_turned(points, pivot, axis, mid) >= want ? hi : lo) = mid;
      }
      return hi;
    }
    if (low > best_low) best = a, best_low = low;
  }
  return best;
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

// Turns joint `j` of a pose by the world rotation `turn` about its own origin: its local rotation
// becomes parent^-1 * turn * parent * local, `parent` being its parent's world rotation.
void turn_in_world(std::span<glm::quat> rotations, int j, glm::quat parent, glm::quat turn) {
  glm::quat& local = rotations[size_t(j)];
  local = glm::normalize(glm::inverse(parent) * turn * parent * local);
}

// Step 2b: each planted foot turned about the vertical through its ankle back to the heading
// (yaw of ankle -> toe joint) it had in its first planted frame: a turning walk's pelvis turns the
// planted foot with it, and the toe then slid 2-3 cm per stance around the held ankle. After the
// foot is let go the last correction fades out over kHeadingRelease.
void hold_planted_headings(const LegJoints (&legs)[2], SynthesizedWalk& walk, WalkPoser& poser,
                           const std::vector<int8_t>& planted) {
  const Skeleton& sk = poser.sk;
  const size_t joints = size_t(sk.joint_count());
  const std::vector<glm::mat4>& world = poser.world;
  const int fade = std::max(1, int(std::lround(kHeadingRelease / walk.frame_time)));
  const int toe[2] = {toe_points(sk, legs[0]).ball, toe_points(sk, legs[1]).ball};
  if (toe[0] < 0 || toe[1] < 0) return;
  float held[2] = {0.0f, 0.0f}, last[2] = {0.0f, 0.0f};
  int since[2] = {-1, -1};  // frames since the foot was let go; -1: nothing to fade
  for (size_t f = 0; f < size_t(walk.frame_count); ++f) {
    poser.pose(f, walk.root_positions[f]);
    const std::span<glm::quat> rotations(walk.local_rotations.data() + f * joints, joints);
    for (int k = 0; k < 2; ++k) {
      const glm::vec3 d = glm::vec3(world[size_t(toe[k])][3] - world[size_t(legs[k].ankle)][3]);
      if (glm::length(glm::vec2(d.x, d.z)) < 1e-4f) continue;
      const float yaw = std::atan2(d.x, d.z);
      float turn = 0.0f;
      if (planted[f] == k) {
        const bool starts = f == 0 || planted[f - 1] != k;
        if (starts) {  // keep any correction still fading from the last stance: no jump
          const float fading = since[k] >= 0 ? last[k] * (1.0f - glm::smoothstep(0.0f, float(fade), float(since[k]))) : 0.0f;
          held[k] = yaw + fading;
        }
        turn = std::remainder(held[k] - yaw, 2.0f * glm::pi<float>());
        last[k] = turn;
        since[k] = 0;
      } else if (since[k] >= 0) {
        turn = last[k] * (1.0f - glm::smoothstep(0.0f, float(fade), float(++since[k])));
        if (since[k] >= fade) since[k] = -1;
      }
      if (turn == 0.0f) continue;
      turn_in_world(rotations, legs[k].ankle, glm::quat_cast(glm::mat3(world[size_t(legs[k].knee)])),
                    glm::angleAxis(turn, glm::vec3(0.0f, 1.0f, 0.0f)));
    }
  }
}

// The humanoid's sole points of foot k posed by `world` (skinned with mesh.inverse_bind).
void posed_sole(const SkinnedMesh& mesh, const SolePoints& soles, int k, std::span<const glm::mat4> world,
                std::vector<glm::vec3>& out) {
  out.clear();
  for (size_t i = 0; i < soles.position[k].size(); ++i) {
    glm::vec3 p(0.0f);
    for (int c = 0; c < 4; ++c) {
      const size_t j = soles.joints[k][i][c];
      p += soles.weights[k][i][c] * glm::vec3(world[j] * mesh.inverse_bind[j] * glm::vec4(soles.position[k][i], 1.0f));
    }
    out.push_back(p);
  }
}

glm::vec2 ground_centroid(std::span<const glm::vec3> points) {
  glm::vec2 c(0.0f);
  for (const glm::vec3& p : points) c += glm::vec2(p.x, p.z);
  return c / float(std::max<size_t>(1, points.size()));
}

// Per foot and frame, how much of the swing clearance applies: smoothstep(kFast) of the horizontal
// speed of the sole's centroid (0 on the frames the foot is planted), then averaged over a centred
// window of kWeightWindow seconds so that it rises and falls over several frames. One pose per
// frame for both feet.
void clearance_weights(const SkinnedMesh& mesh, const SolePoints& soles, const SynthesizedWalk& walk,
                       WalkPoser& poser, const std::vector<int8_t>& planted, std::vector<float> (&out)[2]) {
  const size_t n = size_t(walk.frame_count);
  std::vector<float> raw[2] = {std::vector<float>(n, 0.0f), std::vector<float>(n, 0.0f)};
  std::vector<glm::vec3> points;
  glm::vec2 prev[2]{};
  for (size_t f = 0; f < n; ++f) {
    poser.pose(f, walk.root_positions[f]);
    for (int k = 0; k < 2; ++k) {
      posed_sole(mesh, soles, k, poser.world, points);
      const glm::vec2 c = ground_centroid(points);
      const float speed = f > 0 ? glm::length(c - prev[k]) / float(walk.frame_time) : 0.0f;
      if (planted[f] != k) raw[k][f] = glm::smoothstep(kFast[0], kFast[1], speed);
      prev[k] = c;
    }
  }
  const int half = std::max(0, int(std::lround(0.5 * kWeightWindow / walk.frame_time)));
  for (int k = 0; k < 2; ++k) {
    out[k].assign(n, 0.0f);
    for (size_t f = 0; f < n; ++f) {
      if (planted[f] == k) continue;
      float sum = 0.0f;
      int count = 0;
      for (int d = -half; d <= half; ++d) {
        const long g = long(f) + d;
        if (g < 0 || g >= long(n)) continue;
        sum += raw[k][size_t(g)];
        ++count;
      }
      out[k][f] = sum / float(count);
    }
  }
}

// Step 3a: every foot whose sole is below the ground, y = 0, lifted by its leg until its lowest
// sole vertex is on it (the foot's orientation kept): a planted foot pushing off toe down into
// the floor, or a flat one the model puts a few millimetres low. The scenes' ground contact does
// the same with the sole's fitted heel and toe (leg_ik.h: clear_foot). `points` gets both feet's
// sole points in the final pose.
void lift_feet_to_the_ground(const LegJoints (&legs)[2], const SkinnedMesh& mesh, const SolePoints& soles,
                             size_t f, SynthesizedWalk& walk, WalkPoser& poser, std::vector<glm::vec3> (&points)[2]) {
  const size_t joints = size_t(poser.sk.joint_count());
  const std::span<glm::quat> rotations(walk.local_rotations.data() + f * joints, joints);
  bool moved = false;
  for (int k = 0; k < 2; ++k) {
    posed_sole(mesh, soles, k, poser.world, points[k]);
    float low = INFINITY;
    for (const glm::vec3& p : points[k]) low = std::min(low, p.y);
    // A soft floor, as max(low, 0) but with a continuous slope (a kink would jerk the knee).
    const float b = kFloorBlend;
    if (!(low < b)) continue;
    const float lift = (low > -b ? (low + b) * (low + b) / (4.0f * b) : 0.0f) - low;
    const glm::vec3 ankle(poser.world[size_t(legs[k].ankle)][3]);
    solve_leg_ik(poser.sk, legs[k], poser.world, ankle + glm::vec3(0.0f, lift, 0.0f), rotations);
    poser.pose(f, walk.root_positions[f]);
    moved = true;
  }
  if (moved)
    for (int k = 0; k < 2; ++k) posed_sole(mesh, soles, k, poser.world, points[k]);
}

// Step 3: every foot kept out of the ground (3a); then each fast foot that is not planted
// turned toe up, and lifted by its leg where that is not enough, so that the humanoid's sole
// stays above the soft floor (the ankle's position and the other joints stay where the lift is
// not needed).
void clear_feet(const LegJoints (&legs)[2], SynthesizedWalk& walk, WalkPoser& poser,
                const std::vector<int8_t>& planted) {
  const Skeleton& sk = poser.sk;
  const size_t joints = size_t(sk.joint_count());
  const SkinnedMesh mesh = make_humanoid_mesh(sk);
  const SolePoints soles = make_sole_points(mesh, sk);
  const std::vector<glm::mat4>& world = poser.world;
  std::vector<float> weight[2];
  clearance_weights(mesh, soles, walk, poser, planted, weight);
  std::vector<glm::vec3> points[2];
  for (size_t f = 0; f < size_t(walk.frame_count); ++f) {
    poser.pose(f, walk.root_positions[f]);
    lift_feet_to_the_ground(legs, mesh, soles, f, walk, poser, points);
    if (weight[0][f] <= 0.0f && weight[1][f] <= 0.0f) continue;
    const std::span<glm::quat> rotations(walk.local_rotations.data() + f * joints, joints);
    for (int k = 0; k < 2; ++k) {
      if (weight[k][f] <= 0.0f) continue;
      const size_t ankle = size_t(legs[k].ankle);
      const glm::vec3 pivot(world[ankle][3]);
      const glm::vec3 dir = glm::mat3(world[ankle] * mesh.inverse_bind[ankle]) * soles.bind_foot_direction[k];
      const glm::vec3 fwd(dir.x, 0.0f, dir.z);
      if (glm::length(fwd) < 1e-4f) continue;
      const glm::vec3 axis = glm::normalize(glm::cross(glm::normalize(fwd), glm::vec3(0.0f, 1.0f, 0.0f)));
      const float low = lowest_turned(points[k], pivot, axis, 0.0f);
      const float want = low + weight[k][f] * (soft_clearance(low) - low);
      const float angle = toe_lift_angle(points[k], pivot, axis, want);
      // What turning the toe up cannot lift (a heel or a whole foot swinging too low), the leg
      // lifts: its ankle raised by the rest, the foot's orientation kept.
      const float rest = want - lowest_turned(points[k], pivot, axis, angle);
      if (rest > 0.0f) {
        solve_leg_ik(sk, legs[k], world, pivot + glm::vec3(0.0f, rest, 0.0f), rotations);
        poser.pose(f, walk.root_positions[f]);
      }
      if (angle <= 0.0f) continue;
      turn_in_world(rotations, legs[k].ankle, glm::quat_cast(glm::mat3(world[size_t(legs[k].knee)])),
                    glm::angleAxis(angle, axis));
      poser.pose(f, walk.root_positions[f]);
    }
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
  hold_planted_headings(legs, walk, poser, planted);
  clear_feet(legs, walk, poser, planted);
}

}  // namespace crowdsynth
