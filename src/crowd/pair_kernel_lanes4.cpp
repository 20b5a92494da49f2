// The four-lane pair kernel (SSE2 on x86-64, plain arrays elsewhere) and the back-end choice.
#include <stdexcept>
#include <string>

#include "crowd/pair_kernel_impl.h"

namespace crowdsynth::nav {

void pair_terms_lanes4(const PairScalars& s, const GridLayout& grid, const SortedCrowd& crowd,
                       std::span<const PairCharacter> chars, std::span<PairSums> out) {
  pair_terms<Lanes4>(s, grid, crowd, chars, out);
}

int disc_rows_lanes4(const GridLayout& grid, float x, float z, float radius, RowRange* out) {
  return disc_rows<Lanes4>(grid, x, z, radius, out);
}

void sin_cos_lanes4(const float* x, float* sin_x, float* cos_x, int n) {
  sin_cos_of<Lanes4>(x, sin_x, cos_x, n);
}

bool pair_back_end_supported(PairBackEnd b) {
  if (b == PairBackEnd::Lanes4) return true;
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  return __builtin_cpu_supports("avx2");
#else
  return false;
#endif
}

PairBackEnd best_pair_back_end() {
  return pair_back_end_supported(PairBackEnd::Lanes8) ? PairBackEnd::Lanes8 : PairBackEnd::Lanes4;
}

PairKernel pair_kernel(PairBackEnd b) {
  if (!pair_back_end_supported(b))
    throw std::invalid_argument(std::string("navigation: this CPU cannot run the ") +
                                pair_back_end_name(b) + " pair kernel");
#if defined(__x86_64__)
  if (b == PairBackEnd::Lanes8) return &pair_terms_lanes8;
#endif
  return &pair_terms_lanes4;
}

DiscRows disc_rows(PairBackEnd b) {
  pair_kernel(b);  // throws where this CPU cannot run it
#if defined(__x86_64__)
  if (b == PairBackEnd::Lanes8) return &disc_rows_lanes8;
#endif
  return &disc_rows_lanes4;
}

SinCos sin_cos(PairBackEnd b) {
  pair_kernel(b);  // throws where this CPU cannot run it
#if defined(__x86_64__)
  if (b == PairBackEnd::Lanes8) return &sin_cos_lanes8;
#endif
  return &sin_cos_lanes4;
}

const char* pair_back_end_name(PairBackEnd b) {
  if (b == PairBackEnd::Lanes8) return "8 lanes (AVX2)";
#if defined(__SSE2__)
  return "4 lanes (SSE2)";
#else
  return "4 lanes (scalar)";
#endif
}

}  // namespace crowdsynth::nav
