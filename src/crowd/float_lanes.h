#pragma once
// Four float lanes for the navigation pair kernel (navigation.cpp): SSE2 on x86-64 (always
// available there), plain arrays elsewhere. Both back ends perform the same IEEE operations lane
// by lane (no fused multiply-add, division and square root correctly rounded), so a kernel gives
// bit-identical results on either. Masks are lanes with all bits set (true) or clear (false).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace crowdsynth::lanes {

inline constexpr int kWidth = 4;

#if defined(__SSE2__)
struct F4 {
  __m128 v;
};
inline F4 load(const float* p) { return {_mm_load_ps(p)}; }   // p 16-byte aligned
inline F4 loadu(const float* p) { return {_mm_loadu_ps(p)}; }
inline F4 splat(float x) { return {_mm_set1_ps(x)}; }
inline F4 operator+(F4 a, F4 b) { return {_mm_add_ps(a.v, b.v)}; }
inline F4 operator-(F4 a, F4 b) { return {_mm_sub_ps(a.v, b.v)}; }
inline F4 operator*(F4 a, F4 b) { return {_mm_mul_ps(a.v, b.v)}; }
inline F4 operator/(F4 a, F4 b) { return {_mm_div_ps(a.v, b.v)}; }
inline F4 operator-(F4 a) { return {_mm_xor_ps(a.v, _mm_set1_ps(-0.0f))}; }
inline F4 sqrt(F4 a) { return {_mm_sqrt_ps(a.v)}; }
inline F4 abs(F4 a) { return {_mm_andnot_ps(_mm_set1_ps(-0.0f), a.v)}; }
// min/max as std::min(a, b) / std::max(a, b) on non-NaN inputs.
inline F4 min(F4 a, F4 b) { return {_mm_min_ps(a.v, b.v)}; }
inline F4 max(F4 a, F4 b) { return {_mm_max_ps(a.v, b.v)}; }
inline F4 operator<(F4 a, F4 b) { return {_mm_cmplt_ps(a.v, b.v)}; }
inline F4 operator>(F4 a, F4 b) { return {_mm_cmpgt_ps(a.v, b.v)}; }
inline F4 operator==(F4 a, F4 b) { return {_mm_cmpeq_ps(a.v, b.v)}; }
inline F4 operator&(F4 a, F4 b) { return {_mm_and_ps(a.v, b.v)}; }
inline F4 and_not(F4 m, F4 a) { return {_mm_andnot_ps(m.v, a.v)}; }  // a where m is false
inline F4 select(F4 m, F4 a, F4 b) { return {_mm_or_ps(_mm_and_ps(m.v, a.v), _mm_andnot_ps(m.v, b.v))}; }
// 2^n for integral-valued n in [-126, 127].
inline F4 exp2_int(F4 n) {
  const __m128i e = _mm_add_epi32(_mm_cvtps_epi32(n.v), _mm_set1_epi32(127));
  return {_mm_castsi128_ps(_mm_slli_epi32(e, 23))};
}
// Round to nearest (ties to even), as an integral float.
inline F4 round(F4 a) { return {_mm_cvtepi32_ps(_mm_cvtps_epi32(a.v))}; }
inline void store(float* p, F4 a) { _mm_store_ps(p, a.v); }
// Bit l set when lane l of mask m is true.
inline int bits(F4 m) { return _mm_movemask_ps(m.v); }
inline F4 iota() { return {_mm_setr_ps(0.0f, 1.0f, 2.0f, 3.0f)}; }  // lane indices
#else
struct F4 {
  float v[4];
};
namespace detail {
inline uint32_t bits(float f) {
  uint32_t u;
  std::memcpy(&u, &f, 4);
  return u;
}
inline float from_bits(uint32_t u) {
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}
inline float mask(bool b) { return from_bits(b ? 0xffffffffu : 0u); }
template <typename Op>
inline F4 map(F4 a, F4 b, Op op) {
  F4 r;
  for (int l = 0; l < 4; ++l) r.v[l] = op(a.v[l], b.v[l]);
  return r;
}
}  // namespace detail
inline F4 load(const float* p) { return {{p[0], p[1], p[2], p[3]}}; }
inline F4 loadu(const float* p) { return load(p); }
inline F4 splat(float x) { return {{x, x, x, x}}; }
inline F4 operator+(F4 a, F4 b) { return detail::map(a, b, [](float x, float y) { return x + y; }); }
inline F4 operator-(F4 a, F4 b) { return detail::map(a, b, [](float x, float y) { return x - y; }); }
inline F4 operator*(F4 a, F4 b) { return detail::map(a, b, [](float x, float y) { return x * y; }); }
inline F4 operator/(F4 a, F4 b) { return detail::map(a, b, [](float x, float y) { return x / y; }); }
inline F4 operator-(F4 a) { return detail::map(a, a, [](float x, float) { return -x; }); }
inline F4 sqrt(F4 a) { return detail::map(a, a, [](float x, float) { return __builtin_sqrtf(x); }); }
inline F4 abs(F4 a) { return detail::map(a, a, [](float x, float) { return __builtin_fabsf(x); }); }
inline F4 min(F4 a, F4 b) { return detail::map(a, b, [](float x, float y) { return x < y ? x : y; }); }
inline F4 max(F4 a, F4 b) { return detail::map(a, b, [](float x, float y) { return x > y ? x : y; }); }
inline F4 operator<(F4 a, F4 b) { return detail::map(a, b, [](float x, float y) { return detail::mask(x < y); }); }
inline F4 operator>(F4 a, F4 b) { return detail::map(a, b, [](float x, float y) { return detail::mask(x > y); }); }
inline F4 operator==(F4 a, F4 b) { return detail::map(a, b, [](float x, float y) { return detail::mask(x == y); }); }
inline F4 operator&(F4 a, F4 b) {
  return detail::map(a, b, [](float x, float y) { return detail::from_bits(detail::bits(x) & detail::bits(y)); });
}
inline F4 and_not(F4 m, F4 a) {
  return detail::map(m, a, [](float x, float y) { return detail::from_bits(~detail::bits(x) & detail::bits(y)); });
}
inline F4 select(F4 m, F4 a, F4 b) {
  F4 r;
  for (int l = 0; l < 4; ++l) r.v[l] = detail::bits(m.v[l]) ? a.v[l] : b.v[l];
  return r;
}
inline F4 exp2_int(F4 n) {
  return detail::map(n, n, [](float x, float) { return detail::from_bits(uint32_t(int32_t(x) + 127) << 23); });
}
inline F4 round(F4 a) { return detail::map(a, a, [](float x, float) { return std::nearbyint(x); }); }
inline void store(float* p, F4 a) { std::memcpy(p, a.v, sizeof(a.v)); }
inline int bits(F4 m) {
  int b = 0;
  for (int l = 0; l < 4; ++l) b |= int(detail::bits(m.v[l]) >> 31) << l;
  return b;
}
inline F4 iota() { return {{0.0f, 1.0f, 2.0f, 3.0f}}; }
#endif

// e^x for x in [-87, 0] (inputs below are clamped), max relative error ~2e-7 (Cephes expf:
// x = n ln 2 + r, |r| <= ln 2 / 2, degree-6 polynomial for e^r; measured against std::exp in
// tests/crowd/navigation_test.cpp).
inline F4 exp_neg(F4 x) {
  x = max(x, splat(-87.0f));
  const F4 n = round(x * splat(1.44269504088896341f));
  const F4 r = x - n * splat(0.693359375f) - n * splat(-2.12194440e-4f);
  F4 p = splat(1.9875691500e-4f);
  p = p * r + splat(1.3981999507e-3f);
  p = p * r + splat(8.3334519073e-3f);
  p = p * r + splat(4.1665795894e-2f);
  p = p * r + splat(1.6666665459e-1f);
  p = p * r + splat(5.0000001201e-1f);
  p = p * r * r + r + splat(1.0f);
  return p * exp2_int(n);
}

// fast_atan2 (navigation.h) lane by lane, with the same operations in the same order.
inline F4 atan2(F4 y, F4 x) {
  const F4 ax = abs(x), ay = abs(y);
  const F4 mx = max(ax, ay), mn = min(ax, ay);
  const F4 a = mn / mx, s = a * a;
  F4 r = splat(-0.01172120f) * s + splat(0.05265332f);
  r = r * s - splat(0.11643287f);
  r = r * s + splat(0.19354346f);
  r = r * s - splat(0.33262347f);
  r = r * s + splat(0.99997726f);
  r = r * a;
  r = select(ay > ax, splat(1.57079637f) - r, r);
  r = select(x < splat(0.0f), splat(3.14159274f) - r, r);
  r = select(y < splat(0.0f), -r, r);
  return and_not(mx == splat(0.0f), r);
}

inline float sum(F4 a) {
  alignas(16) float v[4];
  store(v, a);
  return ((v[0] + v[1]) + v[2]) + v[3];
}
inline float min_of(F4 a) {
  alignas(16) float v[4];
  store(v, a);
  return std::min(std::min(v[0], v[1]), std::min(v[2], v[3]));
}

}  // namespace crowdsynth::lanes
