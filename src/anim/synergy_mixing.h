#pragma once
// Runtime evaluation of the synergy model (the CPU reference of the GPU mixing pass):
//   mix_sources:   x_i = m_i + sum_j w_ij s_j(t_j - tau_ij) for a blend of styles
//   pose_from_dofs: DOF vector -> canonical local rotations and root height
#include <span>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "anim/synergy_model.h"

namespace crowdsynth {

// Periodic Catmull-Rom interpolation of source j at time `t` samples (any real t).
float sample_source(const SynergyModel& model, int source, double t);

// Blended style weights and means: blend[s] >= 0 per style (normalized here; all zero -> style 0).
// Writes `weights` (learned x sources) and `means` (learned). Allocates nothing.
void blend_styles(const SynergyModel& model, std::span<const float> blend, std::span<float> weights,
                  std::span<float> means);

// The full DOF vector (model.dofs order; dropped DOFs get their fill) from per-source times
// `source_time[j]` (samples; the phase of source j's oscillator or of the cycle), using blended
// `weights`/`means` from blend_styles. Allocates nothing.
void mix_sources(const SynergyModel& model, std::span<const float> weights, std::span<const float> means,
                 std::span<const double> source_time, std::span<float> dofs);

// Canonical local rotations (skeleton order, identity for End Sites and joints without DOFs)
// and root height (metres, returned) from a full DOF vector. The pelvis rotation is
// yaw(heading) * exp(root rotation vector). Rotation vectors use the exp map. Allocates nothing.
float pose_from_dofs(const SynergyModel& model, std::span<const float> dofs, float heading_yaw,
                     std::span<glm::quat> local_rotations);

// Exp map: unit quaternion of rotation vector r (axis * angle, radians).
glm::quat rotation_vector_to_quat(const glm::vec3& r);

}  // namespace crowdsynth
