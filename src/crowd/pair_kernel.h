#pragma once
// The pair terms of the navigation dynamics (navigation.h) for a block of characters against
// their grid candidates: per character the instantaneous avoidance sum, the predictive sum and the
// nearest squared distance ahead (for the slow-down rule). NavigationSystem gathers the grid rows
// of each character's query disc and hands blocks of up to kPairBlock characters to one of two
// back ends:
//   - Lanes4: four lanes (SSE2 on x86-64, plain arrays elsewhere), runs everywhere;
//   - Lanes8: eight lanes (AVX2), chosen at run time when the CPU has AVX2; its survivor lists are
//     compacted by a permutation instead of lane-by-lane appends, so stage 1 has no branches.
// A block is evaluated in two stages (pair_kernel_impl.h): the cutoff tests character by
// character, then the angular terms (atan2, exp) of the whole block's surviving pairs in one run of
// full lane groups. A character has only ~6 and ~8 survivors in a busy street; evaluated alone,
// they filled one or two lane groups whose long dependency chains left the core waiting.
// Both back ends give bit-identical sums: every lane performs the same IEEE operations, survivor
// g of a character always accumulates into lane g mod 4 of its four-lane sum, and the four lanes
// are summed in one fixed order. tests/crowd/pair_kernel_test.cpp checks this on crowds that
// overflow the survivor buffers.
#include <cstdint>
#include <span>

namespace crowdsynth::nav {

// Cutoffs and widths of a step, shared by every character (squared radii in m^2, inverse widths
// as 1 / (2 sigma^2)); see NavigationSystem::heading_rates for how they follow from the params.
struct PairScalars {
  float r_avoid2, r_pred2, min_vv, horizon, pc_cut2, tiny, slow_cos, min_speed, inv_min_speed,
      inv_ramp;
  bool ramp;  // the predictive term's ramp weight is on
  float i_sphi, i_sd, i_psphi, i_psd, cut_phi, cut_pphi, tie, sin_tie;
  bool avoid;  // evaluate the instantaneous avoidance sum
};

// A character whose terms are evaluated: forward (sin phi, cos phi), position, velocity, whether
// this step evaluates its predictive term, and its grid rows: [row_begin, row_end) of the rows
// handed to the kernel with its block.
struct PairCharacter {
  float fx, fz, x, z, vx, vz;
  bool predict;
  int32_t row_begin, row_end;
};

// The most characters in one kernel call.
inline constexpr int kPairBlock = 32;

// The crowd in grid order (structure of arrays), each array readable kMaxLanes floats past its
// last character (the kernels load whole lane groups and mask the rest).
inline constexpr int kMaxLanes = 8;
struct SortedCrowd {
  const float *x, *z, *vx, *vz;
};

// Candidates [begin, end) of the sorted arrays (one grid row of the query disc).
struct RowRange {
  int32_t begin, end;
};

struct PairSums {
  float avoid = 0.0f, predict = 0.0f;
  float front2 = 0.0f;  // nearest squared distance within the slow-down angle; FLT_MAX if none
};

enum class PairBackEnd { Lanes4, Lanes8 };

// out[c] receives the sums of chars[c] (chars.size() <= kPairBlock, out.size() == chars.size()).
using PairKernel = void (*)(const PairScalars&, const SortedCrowd&, std::span<const PairCharacter> chars,
                            std::span<const RowRange> rows, std::span<PairSums> out);

// Lanes8 when this CPU has AVX2 (and the build is for x86-64), otherwise Lanes4.
PairBackEnd best_pair_back_end();
// Whether this CPU can run the back end.
bool pair_back_end_supported(PairBackEnd b);
// The back end's kernel; std::invalid_argument when this CPU cannot run it.
PairKernel pair_kernel(PairBackEnd b);
// "4 lanes (SSE2)", "8 lanes (AVX2)", ... for benchmark tables.
const char* pair_back_end_name(PairBackEnd b);

// The two kernels (pair_kernel_lanes4.cpp, pair_kernel_lanes8.cpp; the second exists on x86-64
// only and must only be called where pair_back_end_supported(Lanes8)).
void pair_terms_lanes4(const PairScalars&, const SortedCrowd&, std::span<const PairCharacter>,
                       std::span<const RowRange>, std::span<PairSums>);
void pair_terms_lanes8(const PairScalars&, const SortedCrowd&, std::span<const PairCharacter>,
                       std::span<const RowRange>, std::span<PairSums>);

}  // namespace crowdsynth::nav
