#version 460
#extension GL_GOOGLE_include_directive : require
// Pass b: joint angles from the baked maps (CPU twin: OscillatorDrive::mix with blend_styles):
//     x_i = sum_s b_s m_si + g sum_j (sum_s b_s w_sij) f_ij(u_j, v_j),  (u, v) = (y / A, y' / (A w0))
// with the blend b normalized (all zero -> style 0) and g the character's stride amplitude
// (gaits[c], CharacterControl::gait); the root height also gets (1 - g) sum_s b_s r_s, the
// styles' standing rises (standing_root_offsets). The maps are an RGBA32F texture array with
// four DOFs per texel (layer j * groups + g holds DOFs 4g..4g+3 of source j), sampled with the
// hardware's bilinear filter and clamp-to-edge: texel coordinate (u + e) / 2e * res - 0.5 as
// sample_lut (src/anim/lut_sampling.cpp). One sample gives four DOFs, so a character costs
// sources x groups samples (3 x 19 for the default model) instead of 4 x 174 scalar reads.
//
// Only the styles a character uses are blended: their bits are gathered first and each group
// loops over them in style order (as blend_styles, which skips zero weights, so the sums are
// the same). A crowd's characters mostly use one style, a morph two: 4 x 19 weight and mean reads
// per used style instead of 4 x 19 x 7 (58 -> 31 ms at 100,000 one-style characters,
// tools/anim_pass_bench). The reads are per-lane (gathers) where the loop over all styles read
// at constant offsets; the gathers of the used styles are still cheaper.
#include "shared/render_layout.h"
#include "shared/anim_layout.h"
#include "anim_common.glsl"

layout(constant_id = 0) const uint kSources = 3;
layout(constant_id = 1) const uint kStyles = 7;
// DOF groups: a constant, so that every group below is its own block with constant offsets.
layout(constant_id = 2) const uint kGroups = 1;

void main() {
  const uint c = gl_GlobalInvocationID.x;
  if (c >= P.characters) return;
  const uint n = P.characters * kSources;
  const float A = P.lut_amplitude;
  const float w0 = character_w0(c);
  const float gait = gaits[c];

  float b[kStyles];
  float total = 0.0;
  for (uint s = 0; s < kStyles; ++s) {
    b[s] = max(0.0, blends[c * kStyles + s]);
    total += b[s];
  }
  uint used = 0u;  // bit s: style s has a non-zero weight
  for (uint s = 0; s < kStyles; ++s) {
    b[s] = total > 0.0 ? b[s] / total : (s == 0 ? 1.0 : 0.0);
    if (b[s] != 0.0) used |= 1u << s;
  }

  vec2 coord[kSources];
  for (uint j = 0; j < kSources; ++j) {
    const float u = state[c * kSources + j] / A;
    const float v = state[n + c * kSources + j] / (A * w0);
    coord[j] = (vec2(u, v) + P.lut_extent) / (2.0 * P.lut_extent);
  }
  const uint means_base = kStyles * kGroups * kSources;
  const uint standing_base = means_base + kStyles * kGroups;
  // b[s] of a per-lane style index by selects: an indexed read would put b[] in scratch memory.
#define STYLE_WEIGHT(s, out_weight)                                                              \
  float out_weight = b[0];                                                                       \
  for (uint t = 1; t < kStyles; ++t) out_weight = s == t ? b[t] : out_weight;
#define MIX_GROUP(g)                                                                             \
  if (g < kGroups) {                                                                             \
    vec4 x = vec4(0.0), w[kSources];                                                             \
    float rise = 0.0;                                                                            \
    for (uint j = 0; j < kSources; ++j) w[j] = vec4(0.0);                                        \
    for (uint rest = used; rest != 0u; rest &= rest - 1u) {                                      \
      const uint s = uint(findLSB(rest));                                                        \
      STYLE_WEIGHT(s, bs)                                                                        \
      x += bs * style_data[means_base + s * kGroups + g];                                        \
      rise += bs * style_data[standing_base + s].x;                                              \
      for (uint j = 0; j < kSources; ++j) w[j] += bs * style_data[(s * kGroups + g) * kSources + j]; \
    }                                                                                            \
    for (uint j = 0; j < kSources; ++j)                                                          \
      x += (gait * w[j]) * textureLod(lut, vec3(coord[j], float(j * kGroups + g)), 0.0);                  \
    if (g + 1u == P.root_height_dof) x.w += (1.0 - gait) * rise;                                 \
    dofs[c * kGroups + g] = x;                                                                   \
  }
  MIX_GROUP(0) MIX_GROUP(1) MIX_GROUP(2) MIX_GROUP(3) MIX_GROUP(4) MIX_GROUP(5) MIX_GROUP(6) MIX_GROUP(7)
  MIX_GROUP(8) MIX_GROUP(9) MIX_GROUP(10) MIX_GROUP(11) MIX_GROUP(12) MIX_GROUP(13) MIX_GROUP(14) MIX_GROUP(15)
  MIX_GROUP(16) MIX_GROUP(17) MIX_GROUP(18) MIX_GROUP(19) MIX_GROUP(20) MIX_GROUP(21) MIX_GROUP(22) MIX_GROUP(23)
  MIX_GROUP(24) MIX_GROUP(25) MIX_GROUP(26) MIX_GROUP(27) MIX_GROUP(28) MIX_GROUP(29) MIX_GROUP(30) MIX_GROUP(31)
}
