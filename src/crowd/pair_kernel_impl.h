#pragma once
// The pair kernel of pair_kernel.h as a template over a lane back end (Lanes4 below, or Lanes8
// in pair_kernel_lanes8.cpp). Included only by the two kernel units, after float_lanes.h; every
// name is in the inline namespace of that unit's CROWDSYNTH_LANES_ABI, so the AVX2 copy never
// stands in for the other.
//
// Two stages, both branch-free over lanes. Stage 1 (candidates()) runs the cheap cutoff tests of
// navigation.h (distance, approaching within the horizon, closest approach) for one character of
// the block at a time, on a lane group of grid candidates at a time, straight from the sorted
// arrays, and appends the survivors (with the character's forward) to the block's buffers; stage 2
// (flush_avoid(), flush_predict()) evaluates the angular terms (atan2, exp) on the survivors of
// the whole block: in a 0.25 / m^2 crowd ~6 and ~8 of the ~27 characters within the query radius,
// ~190 and ~260 for a block of 32, so full lane groups of independent work. The predictive
// survivors keep their offset and relative velocity; t* (a division) and the closest approach are
// computed in stage 2, for them only. Each character's terms are then summed in survivor order,
// four lanes at a time. A buffer that fills mid-block is flushed up to a multiple of four of the
// current character's survivors and the rest moved to its front, so survivor g of a character
// always lands in lane g mod 4 of its four-lane sums whatever the back end's width (pair_kernel.h:
// bit-identical back ends).
#include <math.h>

#include <limits>

#include "crowd/float_lanes.h"
#include "crowd/pair_kernel.h"

namespace crowdsynth::nav {
inline namespace CROWDSYNTH_LANES_ABI {

using lanes::F4;

// Four lanes: survivors appended lane by lane (SSE2 has no lane permutation by a mask).
struct Lanes4 {
  using V = F4;
  static constexpr int kWidth = 4;
  static constexpr bool kBranchFree = false;  // appends cost a loop: skip groups with no survivor
  static constexpr int kGather = 0;           // rows are processed where they lie
  static V loadu(const float* p) { return lanes::loadu(p); }
  static void storeu(float* p, V v) { lanes::storeu(p, v); }
  static V iota() { return lanes::iota(); }
  // Appends lane q of every src[k] to dst[k][n] for each set bit q of mask; n += the count.
  template <int K>
  static void append(int mask, int& n, float* const (&dst)[K], const V (&src)[K]) {
    alignas(16) float tmp[K][kWidth];
    for (int k = 0; k < K; ++k) lanes::store(tmp[k], src[k]);
    for (int q = 0; q < kWidth; ++q) {  // store always, count the survivors
      for (int k = 0; k < K; ++k) dst[k][n] = tmp[k][q];
      n += (mask >> q) & 1;
    }
  }
};

// floor(x) as an int, x clamped to +-1e9 first (NaN to -1e9): SpatialGrid::floor_index, and
// the same lane by lane as an integral float. A copy, not a call: SpatialGrid's inline function
// compiled in the AVX2 unit could be shared with the other units by the linker (float_lanes.h).
inline int floor_index(float x) {
  x = x > -1e9f ? x : -1e9f;
  x = x < 1e9f ? x : 1e9f;
  const int i = static_cast<int>(x);
  return i - (static_cast<float>(i) > x);
}
template <typename V>
V floor_index(V x) {
  return lanes::floor(lanes::min(lanes::max(x, lanes::broadcast<V>(-1e9f)), lanes::broadcast<V>(1e9f)));
}

// sin and cos of x[0, n) (pair_kernel.h, SinCos): lanes::sin_cos, and sinf / cosf for the
// entries outside its range (|x| > 8192, NaN). The C functions, not std::sin: an inline std
// overload compiled in the AVX2 unit could be shared with the other unit by the linker.
template <typename L>
void sin_cos_of(const float* x, float* sin_x, float* cos_x, int n) {
  using V = typename L::V;
  constexpr int kW = L::kWidth;
  alignas(32) float xs[kMaxLanes], ss[kMaxLanes], cs[kMaxLanes];
  for (int l = 0; l < n; l += kW) {
    const int m = n - l < kW ? n - l : kW;
    for (int q = 0; q < kW; ++q) xs[q] = q < m ? x[l + q] : 0.0f;
    const V xv = L::loadu(xs);
    V sv, cv;
    lanes::sin_cos(xv, sv, cv);
    L::storeu(ss, sv);
    L::storeu(cs, cv);
    const int in_range = lanes::bits(lanes::abs(xv) < lanes::broadcast<V>(8192.0f));
    for (int q = 0; q < m; ++q) {
      const bool lane = (in_range >> q) & 1;
      sin_x[l + q] = lane ? ss[q] : ::sinf(xs[q]);
      cos_x[l + q] = lane ? cs[q] : ::cosf(xs[q]);
    }
  }
}

// The rows of the disc of `radius` metres around (x, z), a lane group of rows at a time, with
// the operations of SpatialGrid::for_each_row_in_disc (so the same rows: pair_kernel_test checks
// it): the disc widened by 1/1000 of a cell, each row's cells trimmed to those it overlaps. Cell
// indices are computed in floats, exact below 2^24 (the grid has at most 2^22 cells). At most
// kMaxQueryRows rows are written (the caller keeps the radius within 30 cells).
template <typename L>
int disc_rows(const GridLayout& g, float x, float z, float radius, RowRange* out) {
  using V = typename L::V;
  constexpr int kW = L::kWidth;
  auto c = [](float f) { return lanes::broadcast<V>(f); };
  const float qx = (x - g.origin_x) * g.inv_cell, qz = (z - g.origin_z) * g.inv_cell;
  const float rc = radius * g.inv_cell + 1e-3f;
  const int z_lo = floor_index(qz - rc), z_hi = floor_index(qz + rc);
  if (z_hi < 0 || z_lo >= g.rows) return 0;
  const int z0 = z_lo < 0 ? 0 : z_lo, z1 = z_hi >= g.rows ? g.rows - 1 : z_hi;
  const V vqx = c(qx), vqz = c(qz), vrc = c(rc), zero = c(0.0f), one = c(1.0f);
  const V columns = c(float(g.columns)), last_column = c(float(g.columns - 1)),
          rows_end = c(float(z1 + 1));
  alignas(32) int32_t first[kMaxLanes], last[kMaxLanes];
  int n = 0;
  for (int zr = z0; zr <= z1; zr += kW) {
    const V zf = c(float(zr)) + L::iota(), zf1 = zf + one;
    // Distance from qz to the row's cells [zf, zf + 1), in cells; the row's half-chord.
    const V dz = lanes::select(vqz < zf, zf - vqz, lanes::select(vqz > zf1, vqz - zf1, zero));
    const V half = lanes::sqrt(lanes::max(vrc * vrc - dz * dz, zero));
    const V fx0 = floor_index(vqx - half), fx1 = floor_index(vqx + half);
    V ok = zf < rows_end;
    ok = lanes::and_not(dz > vrc, ok);
    ok = lanes::and_not(fx1 < zero, ok);
    ok = lanes::and_not(fx0 > columns - one, ok);
    const V row = zf * columns;
    lanes::store_int(first, row + lanes::min(lanes::max(fx0, zero), last_column));
    lanes::store_int(last, row + lanes::min(lanes::max(fx1, zero), last_column));
    const int mask = lanes::bits(ok);
    for (int l = 0; l < kW; ++l) {
      if (!((mask >> l) & 1)) continue;
      const int32_t b = g.cell_start[first[l]], e = g.cell_start[last[l] + 1];
      if (b < e && n < kMaxQueryRows) out[n++] = {b, e};
    }
  }
  return n;
}

template <typename L>
class PairBlock {
  using V = typename L::V;
  static constexpr int kW = L::kWidth;
  static V c(float x) { return lanes::broadcast<V>(x); }

 public:
  explicit PairBlock(const PairScalars& s)
      : s_(s),
        r_avoid2_(c(s.r_avoid2)),
        r_pred2_(c(s.r_pred2)),
        min_vv_(c(s.min_vv)),
        horizon_(c(s.horizon)),
        pc_cut2_(c(s.pc_cut2)) {}

  void run(const GridLayout& grid, const SortedCrowd& crowd, std::span<const PairCharacter> chars,
           std::span<PairSums> out) {
    // Every character's rows first: the searches are independent, so the core overlaps them
    // (measured at 100,000 characters, 2 threads: 7.7-8.1 ms against 8.1-8.5 ms with each
    // character's search just before its candidates).
    int count[kPairBlock];
    for (size_t q = 0; q < chars.size(); ++q) {
      const PairCharacter& ch = chars[q];
      count[q] = ch.pairs ? disc_rows<L>(grid, ch.x, ch.z, ch.predict ? s_.r_query : s_.r_avoid, rows_[q]) : 0;
    }
    for (size_t q = 0; q < chars.size(); ++q) {
      begin_character(int(q), chars[q]);
      const RowRange* rows = rows_[q];
      if constexpr (L::kGather > 0)
        gathered_candidates(crowd, rows, rows + count[q]);
      else
        for (int r = 0; r < count[q]; ++r) candidates(crowd, rows[r].begin, rows[r].end);
    }
    flush_avoid(true);
    flush_predict(true);
    for (size_t q = 0; q < chars.size(); ++q)
      out[q] = {lanes::sum(avoid_[q]), lanes::sum(predict_[q]), lanes::min_of(front_[q])};
  }

 private:
  void begin_character(int q, const PairCharacter& ch) {
    cur_ = q;
    predict_on_ = ch.predict;
    fx_ = c(ch.fx);
    fz_ = c(ch.fz);
    xi_ = c(ch.x);
    zi_ = c(ch.z);
    vx_ = c(ch.vx);
    vz_ = c(ch.vz);
    a_begin_[q] = na_;
    p_begin_[q] = np_;
    avoid_[q] = predict_[q] = lanes::splat(0.0f);
    front_[q] = lanes::splat(std::numeric_limits<float>::max());
  }

  // Wide lanes: a row holds ~5 candidates, so row by row most lanes of a group would be masked;
  // the rows are first copied into one contiguous run (in the same order).
  void gathered_candidates(const SortedCrowd& crowd, const RowRange* first, const RowRange* last) {
    int32_t n = 0;
    for (const RowRange* row = first; row != last; ++row) {
      const RowRange& r = *row;
      const int32_t len = r.end - r.begin;
      if (n + len > L::kGather) {  // a dense crowd: evaluate the run, then go on
        candidates({gx_, gz_, gvx_, gvz_}, 0, n);
        n = 0;
        if (len > L::kGather) {
          candidates(crowd, r.begin, r.end);
          continue;
        }
      }
      for (int32_t l = 0; l < len; l += kW) {
        L::copy(gx_ + n + l, crowd.x + r.begin + l);
        L::copy(gz_ + n + l, crowd.z + r.begin + l);
        L::copy(gvx_ + n + l, crowd.vx + r.begin + l);
        L::copy(gvz_ + n + l, crowd.vz + r.begin + l);
      }
      n += len;
    }
    candidates({gx_, gz_, gvx_, gvz_}, 0, n);
  }

  // Stage 1 for the current character on candidates [b, e) of the sorted arrays (readable up to
  // e + kMaxLanes - 1: they are padded).
  void candidates(const SortedCrowd& crowd, int32_t b, int32_t e) {
    // Locals, not the members: the survivor stores may alias anything (the intrinsics' vector
    // types do), so the members would be reloaded after every store, the counts through a
    // store-to-load chain.
    const V zero = c(0.0f), xi = xi_, zi = zi_, vxi = vx_, vzi = vz_, fx = fx_, fz = fz_;
    const V r_avoid2 = r_avoid2_, r_pred2 = r_pred2_, min_vv = min_vv_, horizon = horizon_,
            pc_cut2 = pc_cut2_;
    const bool predict_on = predict_on_;
    int na = na_, np = np_;
    for (int32_t l = b; l < e; l += kW) {
      const V valid = L::iota() < c(float(e - l));
      const V dx = L::loadu(crowd.x + l) - xi, dz = L::loadu(crowd.z + l) - zi;
      const V d2 = dx * dx + dz * dz;
      const V vx = L::loadu(crowd.vx + l) - vxi, vz = L::loadu(crowd.vz + l) - vzi;
      const V dv = dx * vx + dz * vz;  // < 0: approaching
      // d2 = 0: itself (or someone on the very same spot): no term is defined.
      const int near = lanes::bits(valid & (d2 > zero) & (d2 < r_avoid2));
      if (L::kBranchFree || near != 0) {
        L::storeu(afx_ + na, fx);
        L::storeu(afz_ + na, fz);
        L::template append<4>(near, na, {ax_, az_, ad2_, adv_}, {dx, dz, d2, dv});
        if (na > kSurvivors - kW) {
          na_ = na;
          flush_avoid(false);
          na = na_;
        }
      }
      if (!predict_on) continue;
      const V vv = vx * vx + vz * vz;
      // Approaching (t* = -d.v / |v|^2 > 0) within the horizon, the closest approach inside the
      // cutoff (|d|^2 - (d.v)^2 / |v|^2 <= 9 s_d^2): tested times |v|^2, without a division;
      // stage 2 computes t* and the closest approach of the survivors.
      V ok = lanes::and_not(vv < min_vv, valid & (d2 < r_pred2) & (dv < zero));
      ok = lanes::and_not(-dv > horizon * vv, ok);
      ok = lanes::and_not(d2 * vv - dv * dv > pc_cut2 * vv, ok);
      const int keep = lanes::bits(ok);
      if (!L::kBranchFree && keep == 0) continue;
      L::storeu(pfx_ + np, fx);
      L::storeu(pfz_ + np, fz);
      L::template append<4>(keep, np, {px_, pz_, pvx_, pvz_}, {dx, dz, vx, vz});
      if (np > kSurvivors - kW) {
        np_ = np;
        flush_predict(false);
        np = np_;
      }
    }
    na_ = na;
    np_ = np;
  }

  // Stage 2 on the buffered survivors of the block, in full lane groups, then each character's
  // terms summed in survivor order. Before the block's last candidates (`last` false: a buffer
  // is full), the current character's survivors past the largest multiple of four are kept, moved
  // to the front, so its survivor g still lands in lane g mod 4 of its sums.
  void flush_avoid(bool last) {
    const int n = na_, keep = last ? 0 : (n - a_begin_[cur_]) & 3, m = n - keep;
    pad_after(n, ax_, az_, ad2_, adv_, afx_, afz_);
    const V zero = c(0.0f), one = c(1.0f), none = c(std::numeric_limits<float>::max());
    for (int l = 0; l < m; l += kW) {
      const V dx = L::loadu(ax_ + l), dz = L::loadu(az_ + l), d2 = L::loadu(ad2_ + l);
      const V fx = L::loadu(afx_ + l), fz = L::loadu(afz_ + l);
      const V inv_d = one / lanes::sqrt(d2);
      const V ux = dx * inv_d, uz = dz * inv_d;
      const V sin_d = fx * uz - fz * ux, cos_d = fz * uz + fx * ux;
      // The slow-down factor of this neighbour (navigation.h): (d - stop) / (d0 + T closing).
      const V closing = lanes::max(zero, -L::loadu(adv_ + l) * inv_d);
      const V factor = (d2 * inv_d - c(s_.slow_stop)) / (c(s_.slow_d0) + c(s_.slow_time) * closing);
      L::storeu(front_term_ + l, lanes::select(cos_d > c(s_.slow_cos), factor, none));
      if (s_.avoid)
        L::storeu(avoid_term_ + l,
                  repulsion(sin_d, cos_d, d2, c(s_.i_sphi), c(s_.i_sd), c(s_.cut_phi)));
    }
    for (int q = a_first_; q <= cur_; ++q) {
      const int b = a_begin_[q], e = q < cur_ ? a_begin_[q + 1] : m;
      if (s_.avoid) add_terms(avoid_[q], avoid_term_, b, e);
      min_terms(front_[q], front_term_, b, e);
    }
    move_to_front(m, na_, ax_, az_, ad2_, adv_, afx_, afz_);
    a_first_ = cur_;
    a_begin_[cur_] = 0;
  }
  void flush_predict(bool last) {
    const int n = np_, keep = last ? 0 : (n - p_begin_[cur_]) & 3, m = n - keep;
    pad_after(n, px_, pz_, pvx_, pvz_, pfx_, pfz_);
    const V zero = c(0.0f), one = c(1.0f), tiny = c(s_.tiny);
    for (int l = 0; l < m; l += kW) {
      const V dx = L::loadu(px_ + l), dz = L::loadu(pz_ + l), vx = L::loadu(pvx_ + l),
              vz = L::loadu(pvz_ + l), fx = L::loadu(pfx_ + l), fz = L::loadu(pfz_ + l);
      const V vv = vx * vx + vz * vz;
      const V t = -(dx * vx + dz * vz) / vv;
      V rx = dx + vx * t, rz = dz + vz * t;
      const V dpc2 = rx * rx + rz * rz;
      const V exact = dpc2 < tiny;  // an exact collision: the direction is the current one
      rx = lanes::select(exact, dx, rx);
      rz = lanes::select(exact, dz, rz);
      const V rl = lanes::sqrt(rx * rx + rz * rz);
      const V ux = rx / rl, uz = rz / rl;
      const V w =
          s_.ramp ? lanes::min(one, t * c(s_.inv_ramp)) *
                        lanes::min(one, (lanes::sqrt(vv) - c(s_.min_speed)) * c(s_.inv_min_speed))
                  : one;
      const V term = repulsion(fx * uz - fz * ux, fz * uz + fx * ux, dpc2, c(s_.i_psphi),
                               c(s_.i_psd), c(s_.cut_pphi));
      // No direction at all (both on the very same spot): no term.
      L::storeu(predict_term_ + l, lanes::and_not(rl == zero, w * term));
    }
    for (int q = p_first_; q <= cur_; ++q)
      add_terms(predict_[q], predict_term_, p_begin_[q], q < cur_ ? p_begin_[q + 1] : m);
    move_to_front(m, np_, px_, pz_, pvx_, pvz_, pfx_, pfz_);
    p_first_ = cur_;
    p_begin_[cur_] = 0;
  }

  // acc += terms [b, e) four at a time: term b + g into lane g mod 4 (the lanes past e add +0).
  static void add_terms(F4& acc, const float* terms, int b, int e) {
    for (int l = b; l < e; l += 4)
      acc = acc + ((lanes::iota() < lanes::splat(float(e - l))) & lanes::loadu(terms + l));
  }
  // m = min(m, terms [b, e)) lane by lane.
  static void min_terms(F4& m, const float* terms, int b, int e) {
    const F4 none = lanes::splat(std::numeric_limits<float>::max());
    for (int l = b; l < e; l += 4)
      m = lanes::min(m, lanes::select(lanes::iota() < lanes::splat(float(e - l)),
                                      lanes::loadu(terms + l), none));
  }

  // sin(D) exp(-D^2 / (2 s_phi^2) - d^2 / (2 s_d^2)) with the tie rule (zero where the angular
  // cutoff drops it); exp by lanes::exp_neg, so a term differs from the scalar definition by
  // float rounding only (~2e-7 relative).
  V repulsion(V sin_d, V cos_d, V d2, V inv2_sphi2, V inv2_sd2, V cut_angle) const {
    V delta = lanes::atan2(sin_d, cos_d);
    const V ad = lanes::abs(delta);
    const V tied = ad < c(s_.tie);
    delta = lanes::select(tied, c(s_.tie), delta);
    sin_d = lanes::select(tied, c(s_.sin_tie), sin_d);
    return lanes::and_not(ad > cut_angle,
                          sin_d * lanes::exp_neg(-delta * delta * inv2_sphi2 - d2 * inv2_sd2));
  }
  // Sets the lane group after the buffers' n entries to 1: stage 2 reads whole lane groups (and
  // never uses the lanes past the last entry), so those lanes hold finite values, not whatever
  // the stack held before. A plain loop, no std::fill: a std template instantiated in the AVX2
  // unit could be shared with the other unit's copy by the linker (float_lanes.h).
  template <typename... Buffers>
  static void pad_after(int n, Buffers*... buffers) {
    for (int l = n; l < n + kW; ++l) ((buffers[l] = 1.0f), ...);
  }
  // Moves entries [m, n) of the buffers to their front; n becomes n - m.
  template <typename... Buffers>
  static void move_to_front(int m, int& n, Buffers*... buffers) {
    for (int q = m; q < n; ++q) ((buffers[q - m] = buffers[q]), ...);
    n -= m;
  }

  // Buffer entries of a block; flushed when fewer than a lane group are left (in a busy street a
  // block of 32 has ~190 and ~260).
  static constexpr int kSurvivors = 512;
  static constexpr int kRoom = kSurvivors + kMaxLanes;
  const PairScalars& s_;
  V r_avoid2_, r_pred2_, min_vv_, horizon_, pc_cut2_;
  // The current character: forward, position and velocity, whether it has a predictive term.
  int cur_ = 0;
  bool predict_on_ = false;
  V fx_, fz_, xi_, zi_, vx_, vz_;
  // Per character of the block: its sums, and where its survivors begin in the buffers. The
  // buffers hold the survivors of characters a_first_ / p_first_ .. cur_.
  F4 avoid_[kPairBlock], predict_[kPairBlock], front_[kPairBlock];
  int a_begin_[kPairBlock] = {}, p_begin_[kPairBlock] = {};
  int a_first_ = 0, p_first_ = 0;
  int na_ = 0, np_ = 0;
  // Survivors: inside the avoidance radius (offset, squared distance, offset . relative velocity,
  // the character's forward);
  // predictive term not cut off (offset, relative velocity, forward). Room for a lane group past
  // kSurvivors: stage 1 writes whole lane groups.
  alignas(32) float ax_[kRoom], az_[kRoom], ad2_[kRoom], adv_[kRoom], afx_[kRoom], afz_[kRoom];
  alignas(32) float px_[kRoom], pz_[kRoom], pvx_[kRoom], pvz_[kRoom], pfx_[kRoom], pfz_[kRoom];
  // Stage 2's terms, and the slow-down factors of survivors within the slow-down angle.
  alignas(32) float avoid_term_[kRoom], front_term_[kRoom], predict_term_[kRoom];
  RowRange rows_[kPairBlock][kMaxQueryRows];  // each character's grid rows
  // The gathered rows of the current character (wide lanes).
  static constexpr int kGatherRoom = (L::kGather > 0 ? L::kGather : 0) + kMaxLanes;
  alignas(32) float gx_[kGatherRoom], gz_[kGatherRoom], gvx_[kGatherRoom], gvz_[kGatherRoom];
};

// One block of characters' pair sums.
template <typename L>
void pair_terms(const PairScalars& s, const GridLayout& grid, const SortedCrowd& crowd,
                std::span<const PairCharacter> chars, std::span<PairSums> out) {
  PairBlock<L>(s).run(grid, crowd, chars, out);
}

}  // namespace CROWDSYNTH_LANES_ABI
}  // namespace crowdsynth::nav
