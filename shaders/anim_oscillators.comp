#version 460
#extension GL_GOOGLE_include_directive : require
// Pass a: Van der Pol oscillators, classic RK4 with fixed substeps (CPU twin: oscillator_step in
// src/anim/oscillator_network.cpp, same operation order). Two paths:
// - fused (P.coupled == 0): every invocation runs `substeps` RK4 substeps of its character in
//   registers (within-character coupling only);
// - staged (P.coupled == 1): one dispatch per RK4 stage, so that each stage reads the previous
//   stage of the neighbours (two-phase, order-independent). Stage 0 reads the state and writes
//   stage A; 1 reads A, writes B; 2 reads B, writes A; 3 reads A and writes the state.
#include "shared/render_layout.h"
#include "shared/anim_layout.h"
#include "anim_common.glsl"

layout(push_constant) uniform Push { OscillatorPush push; };

// v' of oscillator j of a character (within-character part) at (y, v), with sum_v = sum_l v_l.
float slope(float y, float v, float sum_v, float w2, float S) {
  return -P.lambda * (y * y - P.k) * v - w2 * y + P.alpha * (sum_v - S * v);
}

// Sources per character, fixed at pipeline creation so the loops unroll and the per-source
// arrays stay in registers.
layout(constant_id = 0) const uint kSources = 3;

void fused(uint c) {
  const uint n = P.characters * kSources;
  float y[kSources], v[kSources], sy[kSources], sv[kSources], dv[kSources], ay[kSources], av[kSources];
  for (uint j = 0; j < kSources; ++j) {
    y[j] = state[c * kSources + j];
    v[j] = state[n + c * kSources + j];
  }
  const float w0 = character_w0(c);
  const float w2 = w0 * w0;
  const float h = P.dt, half_h = h / 2.0, sixth = h / 6.0, fs = float(kSources);
  for (uint step = 0; step < push.substeps; ++step) {
    // k1 at the state.
    float sum_v = 0.0;
    for (uint j = 0; j < kSources; ++j) sum_v += v[j];
    for (uint j = 0; j < kSources; ++j) dv[j] = slope(y[j], v[j], sum_v, w2, fs);
    for (uint j = 0; j < kSources; ++j) {
      ay[j] = v[j];
      av[j] = dv[j];
      sy[j] = y[j] + half_h * v[j];
      sv[j] = v[j] + half_h * dv[j];
    }
    // k2 and k3 at the midpoints.
    for (uint stage = 1; stage < 3; ++stage) {
      const float hh = stage == 1 ? half_h : h;
      sum_v = 0.0;
      for (uint j = 0; j < kSources; ++j) sum_v += sv[j];
      for (uint j = 0; j < kSources; ++j) dv[j] = slope(sy[j], sv[j], sum_v, w2, fs);
      for (uint j = 0; j < kSources; ++j) {
        ay[j] += 2.0 * sv[j];
        av[j] += 2.0 * dv[j];
        sy[j] = y[j] + hh * sv[j];
        sv[j] = v[j] + hh * dv[j];
      }
    }
    // k4 at the end.
    sum_v = 0.0;
    for (uint j = 0; j < kSources; ++j) sum_v += sv[j];
    for (uint j = 0; j < kSources; ++j) dv[j] = slope(sy[j], sv[j], sum_v, w2, fs);
    for (uint j = 0; j < kSources; ++j) {
      y[j] += sixth * (ay[j] + sv[j]);
      v[j] += sixth * (av[j] + dv[j]);
    }
  }
  for (uint j = 0; j < kSources; ++j) {
    state[c * kSources + j] = y[j];
    state[n + c * kSources + j] = v[j];
  }
}

// Stage buffers: 0 = the state, 1 = stage A, 2 = stage B (y at [i], v at [n + i]).
float load_stage(uint which, uint i) {
  return which == 0 ? state[i] : (which == 1 ? stage_a[i] : stage_b[i]);
}

void staged(uint c) {
  const uint S = P.sources;
  const uint n = P.characters * S;
  const uint stage = push.stage;
  const uint src = stage == 0 ? 0 : (stage == 2 ? 2 : 1);
  const float w0 = character_w0(c);
  const float w2 = w0 * w0;
  const float h = P.dt, half_h = h / 2.0, sixth = h / 6.0, fs = float(S);
  float sum_v = 0.0;
  for (uint j = 0; j < S; ++j) sum_v += load_stage(src, n + c * S + j);
  const int e0 = graph[c], e1 = graph[c + 1];
  const uint nodes = P.characters + 1;
  for (uint j = 0; j < S; ++j) {
    const uint i = c * S + j;
    const float sy = load_stage(src, i), sv = load_stage(src, n + i);
    float dv = slope(sy, sv, sum_v, w2, fs);
    for (int e = e0; e < e1; ++e) {
      const uint nb = uint(graph[nodes + uint(e)]) * S + j;
      // As the CPU twin (CpuCrowdAnimation::apply_coupling): the weight times the strength.
      const float gain = P.beta * ((P.weighted != 0 ? edge_weights[e] : 1.0) * push.coupling_strength);
      dv += gain * (load_stage(src, n + nb) - sv);
    }
    const float y = state[i], v = state[n + i];
    if (stage == 0) {
      sums[i] = v;
      sums[n + i] = dv;
      stage_a[i] = y + half_h * v;
      stage_a[n + i] = v + half_h * dv;
    } else if (stage < 3) {
      sums[i] += 2.0 * sv;
      sums[n + i] += 2.0 * dv;
      const float hh = stage == 1 ? half_h : h;
      if (stage == 1) {
        stage_b[i] = y + hh * sv;
        stage_b[n + i] = v + hh * dv;
      } else {
        stage_a[i] = y + hh * sv;
        stage_a[n + i] = v + hh * dv;
      }
    } else {
      state[i] = y + sixth * (sums[i] + sv);
      state[n + i] = v + sixth * (sums[n + i] + dv);
    }
  }
}

void main() {
  const uint c = gl_GlobalInvocationID.x;
  if (c >= P.characters) return;
  if (P.coupled == 0) fused(c); else staged(c);
}
