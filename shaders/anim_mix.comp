#version 460
#extension GL_GOOGLE_include_directive : require
// Pass b: joint angles from the baked maps (CPU twin: OscillatorDrive::mix with blend_styles):
//     x_i = sum_s b_s m_si + sum_j (sum_s b_s w_sij) f_ij(u_j, v_j),  (u, v) = (y / A, y' / (A w0))
// with the blend b normalized (all zero -> style 0). The maps are an RGBA32F texture array with
// four DOFs per texel (layer j * groups + g holds DOFs 4g..4g+3 of source j), sampled with the
// hardware's bilinear filter and clamp-to-edge: texel coordinate (u + e) / 2e * res - 0.5 as
// sample_lut (src/anim/lut_sampling.cpp). One sample gives four DOFs, so a character costs
// sources x groups samples (3 x 15 for the default model) instead of 4 x 174 scalar reads.
#include "shared/render_layout.h"
#include "shared/anim_layout.h"
#include "anim_common.glsl"

layout(constant_id = 0) const uint kSources = 3;
layout(constant_id = 1) const uint kStyles = 7;

void main() {
  const uint c = gl_GlobalInvocationID.x;
  if (c >= P.characters) return;
  const uint n = P.characters * kSources;
  const uint G = P.groups;
  const float A = P.lut_amplitude;
  const float w0 = character_w0(c);

  float b[kStyles];
  float total = 0.0;
  for (uint s = 0; s < kStyles; ++s) {
    b[s] = max(0.0, blends[c * kStyles + s]);
    total += b[s];
  }
  for (uint s = 0; s < kStyles; ++s) b[s] = total > 0.0 ? b[s] / total : (s == 0 ? 1.0 : 0.0);

  vec2 coord[kSources];
  for (uint j = 0; j < kSources; ++j) {
    const float u = state[c * kSources + j] / A;
    const float v = state[n + c * kSources + j] / (A * w0);
    coord[j] = (vec2(u, v) + P.lut_extent) / (2.0 * P.lut_extent);
  }
  const uint means_base = kStyles * G * kSources;
  for (uint g = 0; g < G; ++g) {
    vec4 x = vec4(0.0);
    for (uint s = 0; s < kStyles; ++s) x += b[s] * style_data[means_base + s * G + g];
    for (uint j = 0; j < kSources; ++j) {
      vec4 w = vec4(0.0);
      for (uint s = 0; s < kStyles; ++s) w += b[s] * style_data[(s * G + g) * kSources + j];
      x += w * textureLod(lut, vec3(coord[j], float(j * G + g)), 0.0);
    }
    dofs[c * G + g] = x;
  }
}
