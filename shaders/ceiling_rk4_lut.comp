#version 460
#extension GL_GOOGLE_include_directive : require
// RK4 + LUT ceiling: the arithmetic and table reads of the oscillator and mix passes per character
// (anim_oscillators.comp, fused path; anim_mix.comp) without their per-character inputs and the
// style blend: classic RK4 substeps of the character's Van der Pol oscillators, then the bilinear
// lookup of every source in every DOF group's maps, summed (shared/ceiling_layout.h). Reads and
// writes the state and writes one vec4 per group, as the two passes do.
#include "shared/ceiling_layout.h"

layout(local_size_x = kCeilingWorkgroup) in;
layout(constant_id = 0) const uint kSources = 3;

layout(std430, set = 0, binding = kCeilingBindingState) buffer State { float state[]; };
layout(std430, set = 0, binding = kCeilingBindingOutput) writeonly buffer Dofs { vec4 dofs[]; };
layout(set = 0, binding = kCeilingBindingLut) uniform sampler2DArray lut;
layout(push_constant) uniform Push { CeilingRk4Push push; };

// a = v' of every source at (y, v): -lambda (y^2 - k) v - w0^2 y + alpha (sum_l v_l - S v).
void acceleration(const float y[kSources], const float v[kSources], float w2, out float a[kSources]) {
  float sum_v = 0.0;
  for (uint j = 0; j < kSources; ++j) sum_v += v[j];
  for (uint j = 0; j < kSources; ++j)
    a[j] = -push.lambda * (y[j] * y[j] - push.k) * v[j] - w2 * y[j] + push.alpha * (sum_v - float(kSources) * v[j]);
}

void main() {
  const uint c = gl_GlobalInvocationID.x;
  if (c >= push.characters) return;
  const uint n = push.characters * kSources;
  float y[kSources], v[kSources];
  for (uint j = 0; j < kSources; ++j) {
    y[j] = state[c * kSources + j];
    v[j] = state[n + c * kSources + j];
  }
  const float h = push.dt, w2 = push.w0 * push.w0;
  for (uint step = 0; step < push.substeps; ++step) {
    // Stages at t, t + h/2, t + h/2, t + h, weighted 1, 2, 2, 1.
    float ty[kSources], tv[kSources], sum_y[kSources], sum_v[kSources], a[kSources];
    for (uint j = 0; j < kSources; ++j) {
      ty[j] = y[j];
      tv[j] = v[j];
      sum_y[j] = sum_v[j] = 0.0;
    }
    for (uint stage = 0; stage < 4; ++stage) {
      acceleration(ty, tv, w2, a);
      const float weight = (stage == 0 || stage == 3) ? 1.0 : 2.0;
      const float advance = stage == 2 ? h : 0.5 * h;
      for (uint j = 0; j < kSources; ++j) {
        sum_y[j] += weight * tv[j];
        sum_v[j] += weight * a[j];
        ty[j] = y[j] + advance * tv[j];
        tv[j] = v[j] + advance * a[j];
      }
    }
    for (uint j = 0; j < kSources; ++j) {
      y[j] += h / 6.0 * sum_y[j];
      v[j] += h / 6.0 * sum_v[j];
    }
  }
  for (uint j = 0; j < kSources; ++j) {
    state[c * kSources + j] = y[j];
    state[n + c * kSources + j] = v[j];
  }

  const float A = push.lut_amplitude, extent = push.lut_extent;
  vec2 coord[kSources];
  for (uint j = 0; j < kSources; ++j)
    coord[j] = (vec2(y[j] / A, v[j] / (A * push.w0)) + extent) / (2.0 * extent);
  for (uint g = 0; g < push.groups; ++g) {
    vec4 x = vec4(0.0);
    for (uint j = 0; j < kSources; ++j) x += textureLod(lut, vec3(coord[j], float(j * push.groups + g)), 0.0);
    dofs[c * push.groups + g] = x;
  }
}
