// The eight-lane pair kernel (AVX2). CMakeLists.txt compiles this unit alone with -mavx2 -mpopcnt
// and -ffp-contract=off (no fused multiply-add: the lanes must round like the four-lane kernel's);
// it runs only where pair_back_end_supported(Lanes8) says the CPU has AVX2.
#if defined(__x86_64__)
#if !defined(__AVX2__)
#error "pair_kernel_lanes8.cpp must be compiled with -mavx2"
#endif
#define CROWDSYNTH_LANES_ABI avx2
#include "crowd/pair_kernel_impl.h"

namespace crowdsynth::nav {
inline namespace avx2 {

// Eight lanes: survivors compacted by one lane permutation per mask (no per-lane branch or loop).
struct Lanes8 {
  using V = lanes::F8;
  static constexpr int kWidth = 8;
  static constexpr bool kBranchFree = true;
  static constexpr int kGather = 256;  // candidates copied into one run (pair_terms)
  static void copy(float* dst, const float* src) { _mm256_storeu_ps(dst, _mm256_loadu_ps(src)); }
  static V loadu(const float* p) { return lanes::loadu8(p); }
  static void storeu(float* p, V v) { lanes::storeu(p, v); }
  static V iota() { return lanes::iota8(); }
  template <int K>
  static void append(int mask, int& n, float* const (&dst)[K], const V (&src)[K]) {
    const __m256i permutation = lanes::compress_permutation(mask);
    for (int k = 0; k < K; ++k) lanes::compress_store(dst[k] + n, src[k], permutation);
    n += __builtin_popcount(unsigned(mask));
  }
};

}  // namespace avx2

void pair_terms_lanes8(const PairScalars& s, const GridLayout& grid, const SortedCrowd& crowd,
                       std::span<const PairCharacter> chars, std::span<PairSums> out) {
  pair_terms<Lanes8>(s, grid, crowd, chars, out);
}

int disc_rows_lanes8(const GridLayout& grid, float x, float z, float radius, RowRange* out) {
  return disc_rows<Lanes8>(grid, x, z, radius, out);
}

void sin_cos_lanes8(const float* x, float* sin_x, float* cos_x, int n) {
  sin_cos_of<Lanes8>(x, sin_x, cos_x, n);
}

}  // namespace crowdsynth::nav
#endif
