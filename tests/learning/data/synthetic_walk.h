#pragma once
// A synthetic, exactly periodic "walk in place" on the canonical skeleton, written as BVH text so
// tests exercise parse_bvh like real data. Optionally a renamed, re-rested, rescaled copy of the
// same skeleton carrying the same world motion (for the retargeting tests).
//
// Motion (period P): the pelvis stays at x = z = 0 and bobs 1 cm; each leg swings during the
// first 40 % of its half of the cycle: hip flexion -A s(phi), knee flexion +2A s(phi), ankle -A
// s(phi) (foot level), with s = sin^2(pi phi / 0.4), so the ankle lifts ~11 cm and lands with zero
// speed. The left foot lands at phase 0.4 (t = 0.4 P + k P); the right leg is half a period later.
// Arms, spine and pelvis yaw swing sinusoidally.
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/euler_angles.hpp>

#include "data/canonical_skeleton.h"

namespace crowdsynth::learn::testing {

struct SyntheticWalk {
  double period_s = 1.0;
  double fps = 60.0;
  double duration_s = 6.0;
  double hip_amplitude_rad = 0.5;
  // Copy parameters: prefix for every joint name, per skeleton-joint rest rotation C_j (world
  // orientation of the copy's rest joint frame relative to the original), bone length scale.
  std::string prefix;
  std::function<glm::dquat(int skeleton_joint)> rest_rotation;
  double length_scale = 1.0;
  // Added to both ankles' flexion at every frame (radians about +X, > 0 toe down): a family whose
  // feet stand pitched as 100STYLE's do (26.9 deg ankle -> ball).
  double foot_pitch_rad = 0.0;
  // The root glides forward (+Z) at this speed, carrying the walk in place with it: its stance
  // foot then slides over the floor at this speed (0: the walk stays in place).
  double glide_speed_mps = 0.0;
};

inline double swing_profile(double phase) {  // phase in [0, 1)
  if (phase >= 0.4) return 0.0;
  const double s = std::sin(std::numbers::pi * phase / 0.4);
  return s * s;
}

// Analytic local rotation of skeleton joint `i` of the canonical skeleton at time t.
inline glm::dquat synthetic_local_rotation(const SyntheticWalk& w, int i, double t) {
  const glm::dvec3 X(1, 0, 0), Y(0, 1, 0), Z(0, 0, 1);
  const double ph = std::fmod(t / w.period_s, 1.0);
  const double pr = std::fmod(t / w.period_s + 0.5, 1.0);
  const double A = w.hip_amplitude_rad;
  const double c = std::cos(2.0 * std::numbers::pi * t / w.period_s);
  const double s = std::sin(2.0 * std::numbers::pi * t / w.period_s);
  const int j = canonical_joint_of_skeleton_index(i);
  switch (j) {
    case kPelvis:
      return glm::angleAxis(0.1 * s, Y) * glm::angleAxis(0.05 * c, Z);
    case kLFemur:
      return glm::angleAxis(-A * swing_profile(ph), X);
    case kLTibia:
      return glm::angleAxis(2.0 * A * swing_profile(ph), X);
    case kLFoot:
      return glm::angleAxis(w.foot_pitch_rad - A * swing_profile(ph), X);  // keeps the foot level
    case kRFemur:
      return glm::angleAxis(-A * swing_profile(pr), X);
    case kRTibia:
      return glm::angleAxis(2.0 * A * swing_profile(pr), X);
    case kRFoot:
      return glm::angleAxis(w.foot_pitch_rad - A * swing_profile(pr), X);
    case kThorax:
      return glm::angleAxis(-0.08 * s, Y);
    case kHead:
      return glm::angleAxis(0.05 * c, X);
    case kLHumerus:
      return glm::angleAxis(0.3 * s, X) * glm::angleAxis(-0.2, Z);
    case kRHumerus:
      return glm::angleAxis(-0.3 * s, X) * glm::angleAxis(0.2, Z);
    case kLRadius:
      return glm::angleAxis(-0.3 - 0.1 * c, X);
    case kRRadius:
      return glm::angleAxis(-0.3 + 0.1 * c, X);
    default:
      return glm::dquat(1, 0, 0, 0);
  }
}

inline glm::dvec3 synthetic_root_position(const SyntheticWalk& w, double t) {
  return {0.0, 0.83 + 0.01 * std::cos(4.0 * std::numbers::pi * t / w.period_s), w.glide_speed_mps * t};
}

inline int synthetic_frame_count(const SyntheticWalk& w) {
  return static_cast<int>(std::lround(w.duration_s * w.fps));
}

// BVH text (centimetres) of the walk on the canonical skeleton or on the described copy.
inline std::string synthetic_walk_bvh(const SyntheticWalk& w) {
  const Skeleton& sk = canonical_skeleton();
  const int n = sk.joint_count();
  auto C = [&](int i) { return w.rest_rotation ? w.rest_rotation(i) : glm::dquat(1, 0, 0, 0); };
  std::string out = "HIERARCHY\n";
  char buf[256];
  std::vector<int> depth(n, 0);
  std::vector<int> open;  // stack of open joints
  for (int i = 0; i < n; ++i) {
    const int p = sk.parents[i];
    while (!open.empty() && open.back() != p) {
      out += std::string(2 * (open.size() - 1), ' ') + "}\n";
      open.pop_back();
    }
    const std::string ind(2 * open.size(), ' ');
    glm::dvec3 o = glm::dvec3(sk.offsets[i]) * 100.0 * w.length_scale;
    if (p >= 0) o = glm::inverse(C(p)) * o;
    if (sk.is_end_site[i]) {
      out += ind + "End Site\n" + ind + "{\n";
    } else {
      out += ind + (p < 0 ? "ROOT " : "JOINT ") + w.prefix + sk.names[i] + "\n" + ind + "{\n";
    }
    std::snprintf(buf, sizeof buf, "%s  OFFSET %.6f %.6f %.6f\n", ind.c_str(), o.x, o.y, o.z);
    out += buf;
    if (!sk.is_end_site[i])
      out += ind +
             (p < 0 ? "  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n"
                    : "  CHANNELS 3 Zrotation Xrotation Yrotation\n");
    open.push_back(i);
  }
  while (!open.empty()) {
    out += std::string(2 * (open.size() - 1), ' ') + "}\n";
    open.pop_back();
  }
  const int frames = synthetic_frame_count(w);
  std::snprintf(buf, sizeof buf, "MOTION\nFrames: %d\nFrame Time: %.9f\n", frames, 1.0 / w.fps);
  out += buf;
  for (int f = 0; f < frames; ++f) {
    const double t = f / w.fps;
    const glm::dvec3 r = synthetic_root_position(w, t) * 100.0 * w.length_scale;
    std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f", r.x, r.y, r.z);
    out += buf;
    for (int i = 0; i < n; ++i) {
      if (sk.is_end_site[i]) continue;
      const int p = sk.parents[i];
      glm::dquat q = synthetic_local_rotation(w, i, t) * C(i);
      if (p >= 0) q = glm::inverse(C(p)) * q;
      double a = 0, b = 0, cc = 0;
      glm::extractEulerAngleZXY(glm::dmat4(glm::mat4_cast(q)), a, b, cc);
      std::snprintf(buf, sizeof buf, " %.7f %.7f %.7f", glm::degrees(a), glm::degrees(b),
                    glm::degrees(cc));
      out += buf;
    }
    out += "\n";
  }
  return out;
}

}  // namespace crowdsynth::learn::testing
