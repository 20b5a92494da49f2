#version 460
#extension GL_GOOGLE_include_directive : require
// Pass b: joint angles from the baked maps (CPU twin: OscillatorDrive::mix with blend_styles):
//     x_i = sum_s b_s m_si + sum_j (sum_s b_s w_sij) f_ij(u_j, v_j),  (u, v) = (y / A, y' / (A w0))
// with the blend b normalized (all zero -> style 0). Bilinear lookup as sample_lut
// (src/anim/lut_sampling.cpp): the cell and weights of source j are shared by every DOF, and the
// table stores the DOFs innermost, so a corner of all DOFs is one contiguous run.
#include "shared/render_layout.h"
#include "shared/anim_layout.h"
#include "anim_common.glsl"

void main() {
  const uint c = gl_GlobalInvocationID.x;
  if (c >= P.characters) return;
  const uint S = P.sources, L = P.learned, styles = P.styles;
  const uint n = P.characters * S;
  const int res = int(P.lut_resolution);
  const float A = P.lut_amplitude;
  const float w0 = character_w0(c);

  float b[kAnimMaxStyles];
  float total = 0.0;
  for (uint s = 0; s < styles; ++s) {
    b[s] = max(0.0, blends[c * styles + s]);
    total += b[s];
  }
  for (uint s = 0; s < styles; ++s) b[s] = total > 0.0 ? b[s] / total : (s == 0 ? 1.0 : 0.0);

  // Per source: the four corner offsets (in lut[] floats) and the bilinear weights.
  uint corner[kAnimMaxSources][4];
  float fa[kAnimMaxSources], fb[kAnimMaxSources];
  const uint plane = uint(res * res) * L;
  for (uint j = 0; j < S; ++j) {
    const float u = state[c * S + j] / A;
    const float v = state[n + c * S + j] / (A * w0);
    const float x = max(-1.0, min((u + P.lut_extent) / (2.0 * P.lut_extent) * float(res) - 0.5, float(res)));
    const float y = max(-1.0, min((v + P.lut_extent) / (2.0 * P.lut_extent) * float(res) - 0.5, float(res)));
    const float fx = floor(x), fy = floor(y);
    fa[j] = x - fx;
    fb[j] = y - fy;
    const int x0 = int(fx), y0 = int(fy);
    const int c0 = clamp(x0, 0, res - 1), c1 = clamp(x0 + 1, 0, res - 1);
    const int r0 = clamp(y0, 0, res - 1), r1 = clamp(y0 + 1, 0, res - 1);
    corner[j][0] = j * plane + uint(r0 * res + c0) * L;
    corner[j][1] = j * plane + uint(r0 * res + c1) * L;
    corner[j][2] = j * plane + uint(r1 * res + c0) * L;
    corner[j][3] = j * plane + uint(r1 * res + c1) * L;
  }

  const uint means_base = styles * L * S;
  const uint out_base = c * P.dof_count;
  for (uint d = 0; d < P.dof_count; ++d) {
    const DofSlot slot = dof_map[d];
    if (slot.learned == 0) {
      dofs[out_base + d] = slot.fill;
      continue;
    }
    const uint i = slot.index;
    float x = 0.0;
    for (uint s = 0; s < styles; ++s) x += b[s] * style_data[means_base + s * L + i];
    for (uint j = 0; j < S; ++j) {
      float w = 0.0;
      for (uint s = 0; s < styles; ++s) w += b[s] * style_data[(s * L + i) * S + j];
      const float t00 = lut[corner[j][0] + i], t01 = lut[corner[j][1] + i];
      const float t10 = lut[corner[j][2] + i], t11 = lut[corner[j][3] + i];
      const float top = t00 + fa[j] * (t01 - t00);
      const float bottom = t10 + fa[j] * (t11 - t10);
      x += w * (top + fb[j] * (bottom - top));
    }
    dofs[out_base + d] = x;
  }
}
