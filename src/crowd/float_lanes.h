#pragma once
// Float lanes for the navigation pair kernel (pair_kernel_impl.h): F4, four lanes, SSE2 on x86-64
// (always available there) or plain arrays elsewhere; F8, eight lanes, where the including
// translation unit is compiled for AVX2 (pair_kernel_avx2.cpp). Every back end performs the same
// IEEE operations lane by lane (no fused multiply-add, division and square root correctly
// rounded), so a kernel gives bit-identical results on any of them. Masks are lanes with all bits
// set (true) or clear (false).
//
// The functions live in an inline namespace named by CROWDSYNTH_LANES_ABI (default sse2; the AVX2
// unit defines avx2 before including this header), so the copies compiled for AVX2 have their own
// symbols: the linker can never hand an AVX2-encoded copy of an inline function to code that runs
// on a CPU without AVX2.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__AVX2__)
#include <immintrin.h>
#endif

#ifndef CROWDSYNTH_LANES_ABI
#define CROWDSYNTH_LANES_ABI sse2
#endif

namespace crowdsynth::lanes {
inline namespace CROWDSYNTH_LANES_ABI {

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
inline F4 operator|(F4 a, F4 b) { return {_mm_or_ps(a.v, b.v)}; }
inline F4 and_not(F4 m, F4 a) { return {_mm_andnot_ps(m.v, a.v)}; }  // a where m is false
inline F4 select(F4 m, F4 a, F4 b) { return {_mm_or_ps(_mm_and_ps(m.v, a.v), _mm_andnot_ps(m.v, b.v))}; }
// 2^n for integral-valued n in [-126, 127].
inline F4 exp2_int(F4 n) {
  const __m128i e = _mm_add_epi32(_mm_cvtps_epi32(n.v), _mm_set1_epi32(127));
  return {_mm_castsi128_ps(_mm_slli_epi32(e, 23))};
}
// Round to nearest (ties to even), as an integral float.
inline F4 round(F4 a) { return {_mm_cvtepi32_ps(_mm_cvtps_epi32(a.v))}; }
// Toward zero, as an integral float; and as int32 stored to p. |a| < 2^31.
inline F4 trunc(F4 a) { return {_mm_cvtepi32_ps(_mm_cvttps_epi32(a.v))}; }
inline void store_int(int32_t* p, F4 a) {
  _mm_storeu_si128(reinterpret_cast<__m128i*>(p), _mm_cvttps_epi32(a.v));
}
inline void store(float* p, F4 a) { _mm_store_ps(p, a.v); }   // p 16-byte aligned
inline void storeu(float* p, F4 a) { _mm_storeu_ps(p, a.v); }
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
inline F4 operator|(F4 a, F4 b) {
  return detail::map(a, b, [](float x, float y) { return detail::from_bits(detail::bits(x) | detail::bits(y)); });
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
inline F4 trunc(F4 a) { return detail::map(a, a, [](float x, float) { return float(int32_t(x)); }); }
inline void store_int(int32_t* p, F4 a) {
  for (int l = 0; l < 4; ++l) p[l] = int32_t(a.v[l]);
}
inline void store(float* p, F4 a) { std::memcpy(p, a.v, sizeof(a.v)); }
inline void storeu(float* p, F4 a) { store(p, a); }
inline int bits(F4 m) {
  int b = 0;
  for (int l = 0; l < 4; ++l) b |= int(detail::bits(m.v[l]) >> 31) << l;
  return b;
}
inline F4 iota() { return {{0.0f, 1.0f, 2.0f, 3.0f}}; }
#endif

// splat for a lane type named by the caller: broadcast<F4>(x), broadcast<F8>(x).
template <typename V>
V broadcast(float x);
template <>
inline F4 broadcast<F4>(float x) {
  return splat(x);
}

#if defined(__AVX2__)
// Eight lanes (AVX2), the same operations as F4's SSE2 ones at twice the width.
struct F8 {
  __m256 v;
};
inline constexpr int kWidth8 = 8;
inline F8 loadu8(const float* p) { return {_mm256_loadu_ps(p)}; }
inline F8 operator+(F8 a, F8 b) { return {_mm256_add_ps(a.v, b.v)}; }
inline F8 operator-(F8 a, F8 b) { return {_mm256_sub_ps(a.v, b.v)}; }
inline F8 operator*(F8 a, F8 b) { return {_mm256_mul_ps(a.v, b.v)}; }
inline F8 operator/(F8 a, F8 b) { return {_mm256_div_ps(a.v, b.v)}; }
inline F8 operator-(F8 a) { return {_mm256_xor_ps(a.v, _mm256_set1_ps(-0.0f))}; }
inline F8 sqrt(F8 a) { return {_mm256_sqrt_ps(a.v)}; }
inline F8 abs(F8 a) { return {_mm256_andnot_ps(_mm256_set1_ps(-0.0f), a.v)}; }
inline F8 min(F8 a, F8 b) { return {_mm256_min_ps(a.v, b.v)}; }
inline F8 max(F8 a, F8 b) { return {_mm256_max_ps(a.v, b.v)}; }
inline F8 operator<(F8 a, F8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_LT_OQ)}; }
inline F8 operator>(F8 a, F8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_GT_OQ)}; }
inline F8 operator==(F8 a, F8 b) { return {_mm256_cmp_ps(a.v, b.v, _CMP_EQ_OQ)}; }
inline F8 operator&(F8 a, F8 b) { return {_mm256_and_ps(a.v, b.v)}; }
inline F8 operator|(F8 a, F8 b) { return {_mm256_or_ps(a.v, b.v)}; }
inline F8 and_not(F8 m, F8 a) { return {_mm256_andnot_ps(m.v, a.v)}; }
inline F8 select(F8 m, F8 a, F8 b) { return {_mm256_blendv_ps(b.v, a.v, m.v)}; }
inline F8 exp2_int(F8 n) {
  const __m256i e = _mm256_add_epi32(_mm256_cvtps_epi32(n.v), _mm256_set1_epi32(127));
  return {_mm256_castsi256_ps(_mm256_slli_epi32(e, 23))};
}
inline F8 round(F8 a) { return {_mm256_cvtepi32_ps(_mm256_cvtps_epi32(a.v))}; }
inline F8 trunc(F8 a) { return {_mm256_cvtepi32_ps(_mm256_cvttps_epi32(a.v))}; }
inline void store_int(int32_t* p, F8 a) {
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(p), _mm256_cvttps_epi32(a.v));
}
inline int bits(F8 m) { return _mm256_movemask_ps(m.v); }
inline F8 iota8() { return {_mm256_setr_ps(0.0f, 1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f)}; }
inline F4 low(F8 a) { return {_mm256_castps256_ps128(a.v)}; }
inline F4 high(F8 a) { return {_mm256_extractf128_ps(a.v, 1)}; }

// Writes the lanes of a whose mask bit is set, in lane order, to p[0 .. popcount(mask)) (p must
// have room for 8 floats: the other lanes are written too, after them).
namespace detail8 {
// Per mask, the indices of its set bits, one byte each, lowest first.
constexpr uint64_t compress_indices(int mask) {
  uint64_t packed = 0;
  int k = 0;
  for (int b = 0; b < 8; ++b)
    if ((mask >> b) & 1) packed |= uint64_t(b) << (8 * k++);
  return packed;
}
struct CompressTable {
  uint64_t entry[256];
  constexpr CompressTable() : entry() {
    for (int m = 0; m < 256; ++m) entry[m] = compress_indices(m);
  }
};
inline constexpr CompressTable kCompress{};
}  // namespace detail8
inline __m256i compress_permutation(int mask) {
  return _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(&detail8::kCompress.entry[mask])));
}
inline void compress_store(float* p, F8 a, __m256i permutation) {
  _mm256_storeu_ps(p, _mm256_permutevar8x32_ps(a.v, permutation));
}
inline void storeu(float* p, F8 a) { _mm256_storeu_ps(p, a.v); }
template <>
inline F8 broadcast<F8>(float x) {
  return {_mm256_set1_ps(x)};
}
#endif


// e^x for x in [-87, 0] (inputs below are clamped), max relative error ~2e-7 (Cephes expf:
// x = n ln 2 + r, |r| <= ln 2 / 2, degree-6 polynomial for e^r; measured against std::exp in
// tests/crowd/navigation_test.cpp).
template <typename V>
inline V exp_neg(V x) {
  auto c = [](float f) { return broadcast<V>(f); };
  x = max(x, c(-87.0f));
  const V n = round(x * c(1.44269504088896341f));
  const V r = x - n * c(0.693359375f) - n * c(-2.12194440e-4f);
  V p = c(1.9875691500e-4f);
  p = p * r + c(1.3981999507e-3f);
  p = p * r + c(8.3334519073e-3f);
  p = p * r + c(4.1665795894e-2f);
  p = p * r + c(1.6666665459e-1f);
  p = p * r + c(5.0000001201e-1f);
  p = p * r * r + r + c(1.0f);
  return p * exp2_int(n);
}

// fast_atan2 (navigation.h) lane by lane, with the same operations in the same order.
template <typename V>
inline V atan2(V y, V x) {
  auto c = [](float f) { return broadcast<V>(f); };
  const V ax = abs(x), ay = abs(y);
  const V mx = max(ax, ay), mn = min(ax, ay);
  const V a = mn / mx, s = a * a;
  V r = c(-0.01172120f) * s + c(0.05265332f);
  r = r * s - c(0.11643287f);
  r = r * s + c(0.19354346f);
  r = r * s - c(0.33262347f);
  r = r * s + c(0.99997726f);
  r = r * a;
  r = select(ay > ax, c(1.57079637f) - r, r);
  r = select(x < c(0.0f), c(3.14159274f) - r, r);
  r = select(y < c(0.0f), -r, r);
  return and_not(mx == c(0.0f), r);
}

// floor(x) as an integral float, |x| < 2^31.
template <typename V>
inline V floor(V x) {
  const V t = trunc(x);
  return t - ((t > x) & broadcast<V>(1.0f));
}

// sin x and cos x for |x| <= 8192 (Cephes sinf and cosf: x = n pi/2 + r with |r| <= pi/4 by a
// three-part reduction, exact in float for |n| < 2^13, and their polynomials for sin r and cos r;
// max error ~1e-7 against std::sin and std::cos, measured in tests/crowd/navigation_test.cpp).
// Larger |x| and NaN give meaningless lanes: lanes_sin_cos() redoes those with std::sin/cos.
template <typename V>
inline void sin_cos(V x, V& sin_x, V& cos_x) {
  auto c = [](float f) { return broadcast<V>(f); };
  x = min(max(x, c(-8192.0f)), c(8192.0f));
  const V n = round(x * c(0.636619772367581343f));  // 2 / pi
  const V r = x - n * c(1.5703125f) - n * c(4.837512969970703125e-4f) - n * c(7.54978995489188216e-8f);
  const V z = r * r;
  V ps = c(-1.9515295891e-4f);
  ps = ps * z + c(8.3321608736e-3f);
  ps = ps * z + c(-1.6666654611e-1f);
  ps = ps * z * r + r;
  V pc = c(2.443315711809948e-5f);
  pc = pc * z + c(-1.388731625493765e-3f);
  pc = pc * z + c(4.166664568298827e-2f);
  pc = pc * z * z - c(0.5f) * z + c(1.0f);
  // Quadrant n mod 4: sin x = (sin r, cos r, -sin r, -cos r), cos x = (cos r, -sin r, -cos r, sin r).
  const V q = n - c(4.0f) * floor(n * c(0.25f));
  const V q1 = q == c(1.0f), q2 = q == c(2.0f), q3 = q == c(3.0f);
  const V swap = q1 | q3;
  const V s = select(swap, pc, ps), co = select(swap, ps, pc);
  sin_x = select(q2 | q3, -s, s);
  cos_x = select(q1 | q2, -co, co);
}

inline float sum(F4 a) {
  alignas(16) float v[4];
  store(v, a);
  return ((v[0] + v[1]) + v[2]) + v[3];
}
inline float min_of(F4 a) {
  alignas(16) float v[4];
  store(v, a);
  // No std::min: a std template instantiated here would be shared with the AVX2 unit's copy.
  const float a01 = v[1] < v[0] ? v[1] : v[0], a23 = v[3] < v[2] ? v[3] : v[2];
  return a23 < a01 ? a23 : a01;
}

}  // namespace CROWDSYNTH_LANES_ABI
}  // namespace crowdsynth::lanes
