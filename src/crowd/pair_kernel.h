#pragma once
// The pair terms of the navigation dynamics (navigation.h) for a block of characters against
// their grid candidates: per character the instantaneous avoidance sum, the predictive sum and the
// slow-down factor of the neighbours ahead. NavigationSystem hands blocks of up to
// kPairBlock characters in grid order, with the grid, to one of two back ends, which find the grid
// rows of each character's query disc themselves:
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
  float r_avoid, r_query;  // query radii (m): without and with the predictive term
  float r_avoid2, r_pred2, min_vv, horizon, pc_cut2, tiny, slow_cos, min_speed, inv_min_speed,
      inv_ramp;
  float slow_stop, slow_d0, slow_time;  // the slow-down rule (NavigationParams slow_*)
  bool ramp;  // the predictive term's ramp weight is on
  float i_sphi, i_sd, i_psphi, i_psd, cut_phi, cut_pphi, tie, sin_tie;
  bool avoid;  // evaluate the instantaneous avoidance sum
};

// A character whose terms are evaluated: forward (sin phi, cos phi), position, velocity, whether
// it has pair terms at all (false: no candidates, zero sums) and whether this step evaluates its
// predictive term (its query disc is then r_query, else r_avoid).
struct PairCharacter {
  float fx, fz, x, z, vx, vz;
  bool pairs, predict;
};

// The most characters in one kernel call.
inline constexpr int kPairBlock = 32;

// The crowd in grid order (structure of arrays), each array readable kMaxLanes floats past its
// last character (the kernels load whole lane groups and mask the rest).
inline constexpr int kMaxLanes = 8;
struct SortedCrowd {
  const float *x, *z, *vx, *vz;
};

// The uniform grid the sorted arrays are ordered by (SpatialGrid): cell (x, z) is cell
// z * columns + x, its candidates [cell_start[c], cell_start[c + 1]) of the sorted arrays.
struct GridLayout {
  const int32_t* cell_start;
  int columns, rows;
  float origin_x, origin_z, inv_cell;
};

// Candidates [begin, end) of the sorted arrays (one grid row of the query disc).
struct RowRange {
  int32_t begin, end;
};

// The most grid rows of one query disc: the caller keeps radius / cell <= 30 (NavigationSystem
// enlarges its cell), so a disc spans at most 2 * (30 + 1e-3) + 2 rows.
inline constexpr int kMaxQueryRows = 64;

struct PairSums {
  float avoid = 0.0f, predict = 0.0f;
  // The smallest slow-down factor (d - slow_stop) / (slow_distance + slow_time x closing speed)
  // of the neighbours within the slow-down angle (navigation.h); FLT_MAX if none.
  float front = 0.0f;
};

enum class PairBackEnd { Lanes4, Lanes8 };

// out[c] receives the sums of chars[c] (chars.size() <= kPairBlock, out.size() == chars.size()).
// Each character's candidates are the grid rows of its query disc, found by the kernel itself,
// lanes at a time: the same rows as SpatialGrid::for_each_row_in_disc.
using PairKernel = void (*)(const PairScalars&, const GridLayout&, const SortedCrowd&,
                            std::span<const PairCharacter> chars, std::span<PairSums> out);

// The kernels' own search for the rows of the disc of `radius` metres around (x, z): writes them
// to out (room for kMaxQueryRows) and returns their count. Exposed for tests, which compare it
// with SpatialGrid::for_each_row_in_disc.
using DiscRows = int (*)(const GridLayout&, float x, float z, float radius, RowRange* out);

// Lanes8 when this CPU has AVX2 (and the build is for x86-64), otherwise Lanes4.
PairBackEnd best_pair_back_end();
// Whether this CPU can run the back end.
bool pair_back_end_supported(PairBackEnd b);
// sin and cos of x[0, n), lanes at a time with one polynomial (lanes::sin_cos, ~1e-7 from
// std::sin), so every back end and every machine gives the same bits (the C library's sinf may
// differ between its variants). For the headings of a block of characters.
using SinCos = void (*)(const float* x, float* sin_x, float* cos_x, int n);

// A back end's functions.
struct PairLanes {
  PairKernel terms;
  DiscRows rows;
  SinCos sin_cos;
};
// The back end's functions; std::invalid_argument when this CPU cannot run it.
const PairLanes& pair_lanes(PairBackEnd b);
// "4 lanes (SSE2)", "8 lanes (AVX2)", ... for benchmark tables.
const char* pair_back_end_name(PairBackEnd b);

// The two back ends (pair_kernel_lanes4.cpp, pair_kernel_lanes8.cpp; the second exists on x86-64
// only and must only be called where pair_back_end_supported(Lanes8)).
extern const PairLanes kPairLanes4, kPairLanes8;

}  // namespace crowdsynth::nav
