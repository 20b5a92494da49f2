#pragma once
// The pair kernel of pair_kernel.h as a template over a lane back end (Lanes4 below, or Lanes8
// in pair_kernel_lanes8.cpp). Included only by the two kernel units, after float_lanes.h; every
// name is in the inline namespace of that unit's CROWDSYNTH_LANES_ABI, so the AVX2 copy never
// stands in for the other.
//
// Two stages, both branch-free over lanes. Stage 1 (candidates()) runs the cheap cutoff tests of
// navigation.h (distance, approaching within the horizon, closest approach) on a lane group of
// grid candidates at a time, straight from the sorted arrays, and appends the survivors to stack
// buffers; stage 2 (flush_avoid(), flush_predict()) evaluates the angular terms (atan2, exp) on
// the survivors only: in a 0.25 / m^2 crowd ~6 and ~8 of the ~27 characters within the query
// radius. The predictive survivors keep their offset and relative velocity; t* (a division) and
// the closest approach are computed in stage 2, for them only. A full buffer is flushed up to a
// multiple of four survivors and the rest moved to its front, so survivor g of a character always
// lands in lane g mod 4 of the four-lane sums whatever the back end's width (pair_kernel.h:
// bit-identical back ends).
#include <cstring>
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
  // acc += t on a four-lane sum; `remaining` (>= 1) lanes of t are valid.
  static void accumulate(F4& acc, V t, int /*remaining*/) { acc = acc + t; }
  static void min_into(F4& m, V t) { m = lanes::min(m, t); }
};

template <typename L>
class PairTerms {
  using V = typename L::V;
  static constexpr int kW = L::kWidth;
  static V c(float x) { return lanes::broadcast<V>(x); }

 public:
  PairTerms(const PairScalars& s, const PairCharacter& ch)
      : s_(s),
        predict_on_(ch.predict),
        fx_(c(ch.fx)),
        fz_(c(ch.fz)),
        xi_(c(ch.x)),
        zi_(c(ch.z)),
        vx_(c(ch.vx)),
        vz_(c(ch.vz)),
        r_avoid2_(c(s.r_avoid2)),
        r_pred2_(c(s.r_pred2)),
        min_vv_(c(s.min_vv)),
        horizon_(c(s.horizon)),
        pc_cut2_(c(s.pc_cut2)),
        tiny_(c(s.tiny)) {}

  // Candidates [b, e) of the sorted arrays (readable up to e + kMaxLanes - 1: they are padded).
  void candidates(const SortedCrowd& crowd, int32_t b, int32_t e) {
    const V zero = c(0.0f);
    for (int32_t l = b; l < e; l += kW) {
      const V valid = L::iota() < c(float(e - l));
      const V dx = L::loadu(crowd.x + l) - xi_, dz = L::loadu(crowd.z + l) - zi_;
      const V d2 = dx * dx + dz * dz;
      // d2 = 0: itself (or someone on the very same spot): no term is defined.
      const int near = lanes::bits(valid & (d2 > zero) & (d2 < r_avoid2_));
      if (L::kBranchFree || near != 0) {
        L::template append<3>(near, na_, {ax_, az_, ad2_}, {dx, dz, d2});
        if (na_ > kSurvivors - kW) flush_avoid(false);
      }
      if (!predict_on_) continue;
      const V vx = L::loadu(crowd.vx + l) - vx_, vz = L::loadu(crowd.vz + l) - vz_;
      const V vv = vx * vx + vz * vz, dv = dx * vx + dz * vz;
      // Approaching (t* = -d.v / |v|^2 > 0) within the horizon, the closest approach inside the
      // cutoff (|d|^2 - (d.v)^2 / |v|^2 <= 9 s_d^2): tested times |v|^2, without a division;
      // stage 2 computes t* and the closest approach of the survivors.
      V ok = lanes::and_not(vv < min_vv_, valid & (d2 < r_pred2_) & (dv < zero));
      ok = lanes::and_not(-dv > horizon_ * vv, ok);
      ok = lanes::and_not(d2 * vv - dv * dv > pc_cut2_ * vv, ok);
      const int keep = lanes::bits(ok);
      if (!L::kBranchFree && keep == 0) continue;
      L::template append<4>(keep, np_, {px_, pz_, pvx_, pvz_}, {dx, dz, vx, vz});
      if (np_ > kSurvivors - kW) flush_predict(false);
    }
  }

  // Stage 2 on the buffered survivors: all of them when `last`, else the largest multiple of
  // four (the rest moves to the front). After the last candidates flush both, then read the sums.
  void flush_avoid(bool last) {
    const int m = last ? na_ : (na_ & ~3);
    clear_after(na_, ax_, az_, ad2_);
    const V one = c(1.0f), none = c(std::numeric_limits<float>::max());
    for (int l = 0; l < m; l += kW) {
      const V valid = L::iota() < c(float(m - l));
      const V dx = L::loadu(ax_ + l), dz = L::loadu(az_ + l), d2 = L::loadu(ad2_ + l);
      const V inv_d = one / lanes::sqrt(d2);
      const V ux = dx * inv_d, uz = dz * inv_d;
      const V sin_d = fx_ * uz - fz_ * ux, cos_d = fz_ * uz + fx_ * ux;
      L::min_into(front2_, lanes::select(valid & (cos_d > c(s_.slow_cos)), d2, none));
      if (s_.avoid)
        L::accumulate(avoid_,
                      valid & repulsion(sin_d, cos_d, d2, c(s_.i_sphi), c(s_.i_sd), c(s_.cut_phi)),
                      m - l);
    }
    keep_rest(m, na_, ax_, az_, ad2_);
  }
  void flush_predict(bool last) {
    const int m = last ? np_ : (np_ & ~3);
    clear_after(np_, px_, pz_, pvx_, pvz_);
    const V zero = c(0.0f), one = c(1.0f);
    for (int l = 0; l < m; l += kW) {
      const V dx = L::loadu(px_ + l), dz = L::loadu(pz_ + l), vx = L::loadu(pvx_ + l),
              vz = L::loadu(pvz_ + l);
      const V vv = vx * vx + vz * vz;
      const V t = -(dx * vx + dz * vz) / vv;
      V rx = dx + vx * t, rz = dz + vz * t;
      const V dpc2 = rx * rx + rz * rz;
      const V exact = dpc2 < tiny_;  // an exact collision: the direction is the current one
      rx = lanes::select(exact, dx, rx);
      rz = lanes::select(exact, dz, rz);
      const V rl = lanes::sqrt(rx * rx + rz * rz);
      // No direction at all (both on the very same spot): no term.
      const V valid = lanes::and_not(rl == zero, L::iota() < c(float(m - l)));
      const V ux = rx / rl, uz = rz / rl;
      const V w =
          s_.ramp ? lanes::min(one, t * c(s_.inv_ramp)) *
                        lanes::min(one, (lanes::sqrt(vv) - c(s_.min_speed)) * c(s_.inv_min_speed))
                  : one;
      const V term = repulsion(fx_ * uz - fz_ * ux, fz_ * uz + fx_ * ux, dpc2, c(s_.i_psphi),
                               c(s_.i_psd), c(s_.cut_pphi));
      L::accumulate(predict_, valid & (w * term), m - l);
    }
    keep_rest(m, np_, px_, pz_, pvx_, pvz_);
  }

  PairSums sums() const {
    return {lanes::sum(avoid_), lanes::sum(predict_), lanes::min_of(front2_)};
  }

 private:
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
  // Zeroes the lane group after the buffers' n entries: stage 2 reads whole lane groups (and
  // masks the lanes past the last entry), so those lanes hold finite values, not whatever the
  // stack held before.
  template <typename... Buffers>
  static void clear_after(int n, Buffers*... buffers) {
    ((std::memset(buffers + n, 0, sizeof(float) * size_t(kW))), ...);
  }
  // Moves entries [m, n) of the buffers to their front; n becomes n - m.
  template <typename... Buffers>
  static void keep_rest(int m, int& n, Buffers*... buffers) {
    for (int q = m; q < n; ++q) ((buffers[q - m] = buffers[q]), ...);
    n -= m;
  }

  static constexpr int kSurvivors =
      64;  // buffer entries; flushed when fewer than a lane group are left
  const PairScalars& s_;
  bool predict_on_;
  V fx_, fz_, xi_, zi_, vx_, vz_;  // forward, position and velocity of i
  V r_avoid2_, r_pred2_, min_vv_, horizon_, pc_cut2_, tiny_;
  F4 avoid_ = lanes::splat(0.0f), predict_ = lanes::splat(0.0f);
  F4 front2_ = lanes::splat(std::numeric_limits<float>::max());
  int na_ = 0, np_ = 0;
  // Survivors: inside the avoidance radius (offset, squared distance); predictive term not cut
  // off (offset and relative velocity). Room for a lane group past kSurvivors: clear_after()
  // writes one after the last entry.
  static constexpr int kRoom = kSurvivors + kMaxLanes;
  alignas(32) float ax_[kRoom], az_[kRoom], ad2_[kRoom];
  alignas(32) float px_[kRoom], pz_[kRoom], pvx_[kRoom], pvz_[kRoom];
};

// One character's pair sums over its rows.
template <typename L>
PairSums pair_terms(const PairScalars& s, const PairCharacter& ch, const SortedCrowd& crowd,
                    std::span<const RowRange> rows) {
  PairTerms<L> pairs(s, ch);
  if constexpr (L::kGather > 0) {
    // Wide lanes: a row holds ~5 candidates, so row by row most lanes of a group would be
    // masked; the rows are first copied into one contiguous run (in the same order).
    alignas(32) float x[L::kGather + kMaxLanes], z[L::kGather + kMaxLanes],
        vx[L::kGather + kMaxLanes], vz[L::kGather + kMaxLanes];
    int32_t n = 0;
    for (const RowRange& r : rows) {
      const int32_t len = r.end - r.begin;
      if (n + len > L::kGather) {  // a dense crowd: flush the run, then go on
        pairs.candidates({x, z, vx, vz}, 0, n);
        n = 0;
        if (len > L::kGather) {
          pairs.candidates(crowd, r.begin, r.end);
          continue;
        }
      }
      for (int32_t l = 0; l < len; l += L::kWidth) {
        L::copy(x + n + l, crowd.x + r.begin + l);
        L::copy(z + n + l, crowd.z + r.begin + l);
        L::copy(vx + n + l, crowd.vx + r.begin + l);
        L::copy(vz + n + l, crowd.vz + r.begin + l);
      }
      n += len;
    }
    pairs.candidates({x, z, vx, vz}, 0, n);
  } else {
    for (const RowRange& r : rows) pairs.candidates(crowd, r.begin, r.end);
  }
  pairs.flush_avoid(true);
  pairs.flush_predict(true);
  return pairs.sums();
}

}  // namespace CROWDSYNTH_LANES_ABI
}  // namespace crowdsynth::nav
