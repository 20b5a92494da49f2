#pragma once
// Runtime lookup of the baked source maps (SynergyLut, synergy_model.h): the CPU twin of the GPU
// sampler (a 2D texture array, VK_FILTER_LINEAR, VK_SAMPLER_ADDRESS_MODE_CLAMP_TO_EDGE,
// normalized coordinates as below).
//
// Layout: layer L = i * sources + j holds f_ij; texel (col, row) of a layer is
// data[(L * resolution + row) * resolution + col]; col follows u = y / A, row follows
// v = y' / (A w0). Texel centres lie at u = -extent + (col + 0.5) * 2 extent / resolution (same for
// v and row), so texel 0 and texel resolution-1 are half a texel inside [-extent, extent].
//
// Exact mapping (what the GPU must match): the normalized texture coordinate is
//     s = (u + extent) / (2 extent)                   (GLSL: texture(lut, vec3(s, t, layer)))
// and the texel coordinate x = s * resolution - 0.5; with x0 = floor(x), a = x - x0 the result is
//     lerp(lerp(T[r0][c0], T[r0][c1], a), lerp(T[r1][c0], T[r1][c1], a), b)
// with c0 = clamp(x0, 0, res - 1), c1 = clamp(x0 + 1, 0, res - 1) (CLAMP_TO_EDGE), likewise rows.
// Outside the centre-to-centre square the value is therefore the edge value (constant outward).
// GPUs quantize a and b to 8 fractional bits (Vulkan minimum subTexelPrecisionBits = 4), so the
// GPU result differs from this twin by up to 2^-8 (2^-4) of the difference between neighbours.
#include <cstdint>

#include "anim/synergy_model.h"

namespace crowdsynth {

// Texel coordinate x of normalized state u (see above): (u + extent) / (2 extent) * resolution -
// 0.5, computed in that order in float. Texel centres u_k = (k + 0.5) * (2 extent / resolution) -
// extent map back to exactly k when 2 extent / resolution is a power-of-two multiple of a small
// integer (e.g. extent 1.5, resolution a power of two).
float lut_texel_coordinate(float u, float extent, uint32_t resolution);

// Normalized state of texel centre k (inverse of lut_texel_coordinate at integers).
float lut_texel_centre(uint32_t k, float extent, uint32_t resolution);

// Bilinear, clamp-to-edge sample of layer `layer` (= dof * sources + source) at (u, v).
// Preconditions (asserted): lut.resolution > 0, layer < lut.data.size() / resolution^2.
// A NaN or infinite u or v samples the edge texels (NaN: the + edge). Allocates nothing.
float sample_lut(const SynergyLut& lut, uint32_t layer, float u, float v);

}  // namespace crowdsynth
