#include "anim/lut_sampling.h"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace crowdsynth {

float lut_texel_coordinate(float u, float extent, uint32_t resolution) {
  return (u + extent) / (2.0f * extent) * static_cast<float>(resolution) - 0.5f;
}

float lut_texel_centre(uint32_t k, float extent, uint32_t resolution) {
  return (static_cast<float>(k) + 0.5f) * (2.0f * extent / static_cast<float>(resolution)) - extent;
}

float sample_lut(const SynergyLut& lut, uint32_t layer, float u, float v) {
  const int res = static_cast<int>(lut.resolution);
  assert(res > 0);
  assert((size_t(layer) + 1) * size_t(res) * size_t(res) <= lut.data.size());
  const float* t = lut.data.data() + size_t(layer) * size_t(res) * size_t(res);
  // Limit the coordinate first so huge inputs do not overflow the int conversion; [-1, res] keeps
  // the edge behaviour (both neighbours clamp to the same texel there). fmin/fmax send NaN to the
  // far edge instead of into the conversion.
  const float x = std::fmax(-1.0f, std::fmin(lut_texel_coordinate(u, lut.extent, lut.resolution), float(res)));
  const float y = std::fmax(-1.0f, std::fmin(lut_texel_coordinate(v, lut.extent, lut.resolution), float(res)));
  const float fx = std::floor(x), fy = std::floor(y);
  const float a = x - fx, b = y - fy;
  const int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  const int c0 = std::clamp(x0, 0, res - 1), c1 = std::clamp(x0 + 1, 0, res - 1);
  const int r0 = std::clamp(y0, 0, res - 1), r1 = std::clamp(y0 + 1, 0, res - 1);
  const float t00 = t[r0 * res + c0], t01 = t[r0 * res + c1];
  const float t10 = t[r1 * res + c0], t11 = t[r1 * res + c1];
  const float top = t00 + a * (t01 - t00);
  const float bottom = t10 + a * (t11 - t10);
  return top + b * (bottom - top);
}

}  // namespace crowdsynth
