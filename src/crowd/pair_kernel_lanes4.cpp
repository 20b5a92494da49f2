// The four-lane pair kernel (SSE2 on x86-64, plain arrays elsewhere) and the back-end choice.
#include <stdexcept>
#include <string>

#include "crowd/pair_kernel_impl.h"

namespace crowdsynth::nav {

extern const PairLanes kPairLanes4 = {&pair_terms<Lanes4>, &disc_rows<Lanes4>, &sin_cos_of<Lanes4>};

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

const PairLanes& pair_lanes(PairBackEnd b) {
  if (!pair_back_end_supported(b))
    throw std::invalid_argument(std::string("navigation: this CPU cannot run the ") +
                                pair_back_end_name(b) + " pair kernel");
#if defined(__x86_64__)
  if (b == PairBackEnd::Lanes8) return kPairLanes8;
#endif
  return kPairLanes4;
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
