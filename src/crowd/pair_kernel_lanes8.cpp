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

extern const PairLanes kPairLanes8 = {&pair_terms<Lanes8>, &disc_rows<Lanes8>, &sin_cos_of<Lanes8>};

}  // namespace crowdsynth::nav
#endif
