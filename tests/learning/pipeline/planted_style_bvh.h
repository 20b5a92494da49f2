#pragma once
// A walk that is exactly a learned model's mixture x_i(t) = m_i + sum_j w_ij s_j(t - tau_ij) for
// planted weights and means, evaluated as the runtime evaluates it (src/anim/synergy_mixing.h) and
// written as BVH text on the model's skeleton (the canonical one: the CMU-16 hierarchy of
// 16_15_walk.bvh), so tests run it through parse_bvh, retargeting and cycle cutting like real data.
// The root glides forward (+Z) at a constant speed with the heading fixed.
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/euler_angles.hpp>

#include "anim/synergy_mixing.h"
#include "anim/synergy_model.h"

namespace crowdsynth::learn::testing {

struct PlantedStyleWalk {
  std::vector<float> weights;  // learned DOFs x sources
  std::vector<float> means;    // learned DOFs
  double cycle_s = 1.0;        // seconds per cycle (one model period)
  double fps = 120.0;
  double duration_s = 9.0;
  double speed_mps = 1.2;
};

inline std::string planted_style_bvh(const SynergyModel& model, const PlantedStyleWalk& w) {
  const Skeleton& sk = model.skeleton;
  const int n = sk.joint_count();
  std::string out = "HIERARCHY\n";
  char buf[256];
  std::vector<int> open;
  for (int i = 0; i < n; ++i) {
    const int p = sk.parents[i];
    while (!open.empty() && open.back() != p) {
      out += std::string(2 * (open.size() - 1), ' ') + "}\n";
      open.pop_back();
    }
    const std::string ind(2 * open.size(), ' ');
    const glm::dvec3 o = glm::dvec3(sk.offsets[i]) * 100.0;
    out += sk.is_end_site[i]
               ? ind + "End Site\n" + ind + "{\n"
               : ind + (p < 0 ? "ROOT " : "JOINT ") + sk.names[i] + "\n" + ind + "{\n";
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
  const int frames = static_cast<int>(std::lround(w.duration_s * w.fps));
  std::snprintf(buf, sizeof buf, "MOTION\nFrames: %d\nFrame Time: %.9f\n", frames, 1.0 / w.fps);
  out += buf;
  std::vector<double> source_time(model.sources);
  std::vector<float> dofs(model.dofs.size());
  std::vector<glm::quat> rotations(static_cast<size_t>(n));
  for (int f = 0; f < frames; ++f) {
    const double t = f / w.fps;
    for (double& s : source_time) s = t / w.cycle_s * model.samples;
    mix_sources(model, w.weights, w.means, source_time, dofs);
    const float height = pose_from_dofs(model, dofs, 0.0f, rotations);
    std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f", 0.0, height * 100.0, w.speed_mps * t * 100.0);
    out += buf;
    for (int i = 0; i < n; ++i) {
      if (sk.is_end_site[i]) continue;
      double a = 0, b = 0, c = 0;
      glm::extractEulerAngleZXY(glm::dmat4(glm::mat4_cast(rotations[size_t(i)])), a, b, c);
      std::snprintf(buf, sizeof buf, " %.7f %.7f %.7f", glm::degrees(a), glm::degrees(b),
                    glm::degrees(c));
      out += buf;
    }
    out += "\n";
  }
  return out;
}

}  // namespace crowdsynth::learn::testing
