#include "anim/synergy_mixing.h"

#include <cassert>
#include <cmath>

namespace crowdsynth {

float sample_source(const SynergyModel& model, int source, double t) {
  const int T = static_cast<int>(model.samples);
  const float* s = &model.source_samples[size_t(source) * T];
  double f = std::floor(t);
  const float a = static_cast<float>(t - f);
  int i1 = static_cast<int>(std::fmod(f, double(T)));
  if (i1 < 0) i1 += T;
  const int i0 = (i1 + T - 1) % T, i2 = (i1 + 1) % T, i3 = (i1 + 2) % T;
  const float p0 = s[i0], p1 = s[i1], p2 = s[i2], p3 = s[i3];
  // Catmull-Rom: passes through the samples, C1-continuous, exact for quadratics.
  return p1 + 0.5f * a * (p2 - p0 + a * (2.0f * p0 - 5.0f * p1 + 4.0f * p2 - p3 + a * (3.0f * (p1 - p2) + p3 - p0)));
}

void blend_styles(const SynergyModel& model, std::span<const float> blend, std::span<float> weights,
                  std::span<float> means) {
  assert(blend.size() == model.styles.size());
  float total = 0.0f;
  for (float b : blend) total += std::max(0.0f, b);
  std::fill(weights.begin(), weights.end(), 0.0f);
  std::fill(means.begin(), means.end(), 0.0f);
  for (size_t s = 0; s < model.styles.size(); ++s) {
    const float b = total > 0.0f ? std::max(0.0f, blend[s]) / total : (s == 0 ? 1.0f : 0.0f);
    if (b == 0.0f) continue;
    const SynergyStyle& st = model.styles[s];
    for (size_t i = 0; i < weights.size(); ++i) weights[i] += b * st.weights[i];
    for (size_t i = 0; i < means.size(); ++i) means[i] += b * st.means[i];
  }
}

void mix_sources(const SynergyModel& model, std::span<const float> weights, std::span<const float> means,
                 std::span<const double> source_time, std::span<float> dofs) {
  const int n = static_cast<int>(model.sources);
  size_t learned = 0;
  for (size_t d = 0; d < model.dofs.size(); ++d) {
    const DofChannel& c = model.dofs[d];
    if (!c.learned) {
      dofs[d] = c.fill;
      continue;
    }
    float x = means[learned];
    for (int j = 0; j < n; ++j) {
      const size_t ij = learned * n + j;
      x += weights[ij] * sample_source(model, j, source_time[j] - model.delays[ij]);
    }
    dofs[d] = x;
    ++learned;
  }
}

glm::quat rotation_vector_to_quat(const glm::vec3& r) {
  const float angle = glm::length(r);
  if (angle < 1e-8f) return glm::normalize(glm::quat(1.0f, 0.5f * r.x, 0.5f * r.y, 0.5f * r.z));
  return glm::angleAxis(angle, r / angle);
}

float pose_from_dofs(const SynergyModel& model, std::span<const float> dofs, float heading_yaw,
                     std::span<glm::quat> local_rotations) {
  const int joints = model.skeleton.joint_count();
  // Gather rotation vectors per joint: joints without DOFs stay at zero (identity).
  float root_height = 0.0f;
  glm::vec3 root_rv(0.0f);
  int root = 0;
  for (int j = 0; j < joints; ++j) local_rotations[j] = glm::quat(1, 0, 0, 0);
  // Each joint's three components are adjacent in model.dofs (the learner writes them so);
  // accumulate into the quaternion slots via a small per-joint pass.
  size_t d = 0;
  while (d < model.dofs.size()) {
    const DofChannel& c = model.dofs[d];
    if (c.kind == DofKind::RootHeight) {
      root_height = dofs[d];
      ++d;
      continue;
    }
    glm::vec3 rv(0.0f);
    const int joint = c.joint;
    const DofKind kind = c.kind;
    while (d < model.dofs.size() && model.dofs[d].kind == kind && model.dofs[d].joint == joint) {
      rv[model.dofs[d].axis] = dofs[d];
      ++d;
    }
    if (kind == DofKind::RootRotation) {
      root_rv = rv;
      root = joint;
    } else {
      local_rotations[joint] = rotation_vector_to_quat(rv);
    }
  }
  local_rotations[root] = glm::angleAxis(heading_yaw, glm::vec3(0, 1, 0)) * rotation_vector_to_quat(root_rv);
  return root_height;
}

}  // namespace crowdsynth
