#include "anim/foot_ground_stats.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crowdsynth {
namespace {

// A swing "clears the ground" when its lowest sole vertex rises at least this high: 5 mm, the
// sole's own rounding (humanoid_mesh.cpp keys the heel and toe 2-12 mm above the flat sole), so
// a foot that only rolls over its heel and toe does not count.
constexpr double kSwingClears = 0.005;
// The sole touches the ground while its lowest vertex is at most 1 cm high: the shoe's heel and
// toe rounding (humanoid_mesh.cpp) lifts a flat-standing sole's lowest vertex by < 1 cm as the foot
// rolls.
constexpr double kSoleTouches = 0.01;
// Pelvis ripple windows count when the walker's mean speed is at least this (m/s): standing and
// starting walkers have no gait speed to ripple about (slow walks in the data are >= 0.5 m/s).
constexpr double kMovingSpeed = 0.2;
// A ripple window is steady when the commanded pace's (max - min) within it is at most this share
// of its mean (a walker keeping its pace: navigation changes it in steps of a few percent).
constexpr double kSteadyPace = 0.1;
// Histogram ranges: heights -0.5..+0.5 m in 0.5 mm bins; slides 0..2 m in 1 mm bins; jerk as
// log10 in 0.01 decades (2.3 %) from 1e-2 to 1e7 rad/s^3. Values outside are clamped into the
// end bins (the minimum and maximum are kept exactly beside them).
constexpr double kHeightLo = -0.5, kHeightBin = 0.0005;
constexpr int kHeightBins = 2000;
constexpr double kSlideBin = 0.001;
constexpr int kSlideBins = 2000;
constexpr double kJerkLogLo = -2.0, kJerkLogBin = 0.01;
constexpr int kJerkBins = 900;
// Foot pitch -90..+90 degrees in 0.1 degree bins.
constexpr double kPitchLo = -90.0, kPitchBin = 0.1;
constexpr int kPitchBins = 1800;

}  // namespace

void FootGroundStats::Histogram::add(double v) {
  const double k = std::floor((v - lo) / bin);
  const size_t i = size_t(std::clamp(k, 0.0, double(count.size() - 1)));
  ++count[i];
  ++total;
}

double FootGroundStats::Histogram::quantile(double q) const {
  if (total == 0) return 0.0;
  const int64_t want = std::max<int64_t>(1, int64_t(std::ceil(q * double(total))));
  int64_t run = 0;
  for (size_t i = 0; i < count.size(); ++i) {
    run += count[i];
    if (run >= want) return lo + (double(i) + 0.5) * bin;
  }
  return lo + double(count.size()) * bin;
}

FootGroundStats::FootGroundStats(std::vector<std::string> styles, size_t tracks, double dt,
                                 std::vector<std::string> bodies)
    : styles_(std::move(styles)), bodies_(std::move(bodies)), acc_(styles_.size()), tracks_(tracks), dt_(dt) {
  if (!(dt > 0.0)) throw std::invalid_argument("foot ground stats: dt must be > 0");
  if (!bodies_.empty() && bodies_.size() != styles_.size())
    throw std::invalid_argument("foot ground stats: one body name per style group, or none");
  window_steps_ = std::max(1, int(std::lround(1.0 / dt)));
  auto make = [](double lo, double bin, int bins) {
    Histogram h;
    h.lo = lo;
    h.bin = bin;
    h.count.assign(size_t(bins), 0);
    return h;
  };
  for (StyleAcc& a : acc_) {
    a.stance = a.swing_peak = make(kHeightLo, kHeightBin, kHeightBins);
    a.slide = make(0.0, kSlideBin, kSlideBins);
    a.jerk = a.jerk_straight = a.jerk_turning = make(kJerkLogLo, kJerkLogBin, kJerkBins);
    a.flat_pitch = make(kPitchLo, kPitchBin, kPitchBins);
  }
}

void FootGroundStats::observe(size_t track, int style, const SoleSample& s, uint32_t contacts, glm::vec2 pelvis,
                              float pace) {
  if (track >= tracks_.size() || style < 0 || size_t(style) >= acc_.size()) return;
  StyleAcc& a = acc_[size_t(style)];
  Track& t = tracks_[track];
  ++a.observed;
  const bool moving = t.seen && double(glm::length(pelvis - t.prev_pelvis)) >= kMovingSpeed * dt_;
  for (int f = 0; f < 2; ++f) observe_foot(a, t, f, s, (contacts >> f) & 1u, moving);
  observe_pelvis(a, t, pelvis, pace);
  t.prev_pelvis = pelvis;
  t.seen = true;
}

void FootGroundStats::observe_foot(StyleAcc& a, Track& t, int f, const SoleSample& s, bool stance, bool moving) {
  const float y = s.lowest[f];
  a.lowest = std::min(a.lowest, double(y));
  const glm::vec2 toe(s.toe[f].x, s.toe[f].z);
  // Slide: the toe's horizontal path over the frames of this contact in which the sole
  // touches the ground (a contact bit alone is set while the landing foot still swings in).
  const bool touching = stance && y <= kSoleTouches;
  if (touching && t.touching[f] && std::isfinite(t.touch[f].x)) t.slide[f] += glm::length(toe - t.prev_toe[f]);
  t.touching[f] = touching;
  t.prev_toe[f] = toe;
  // The flat foot of walking: a standing walker's feet (a stopped crowd stands for most of its
  // frames) need not lie as a walking one's do, and heel strikes are walking's.
  if (touching && moving) a.flat_pitch.add(s.pitch_deg[f]);
  if (stance) {
    a.stance.add(y);
    a.stance_min = std::min(a.stance_min, double(y));
    a.sole_sum[f] += y;
    a.toe_sum[f] += s.toe[f].y;
    ++a.foot_n[f];
  } else if (t.swing_open[f]) {
    t.peak[f] = std::max(t.peak[f], y);
  }
  if (t.seen && stance != t.stance[f]) {
    if (stance) {  // touch-down: a swing ends, a stance starts
      if (t.swing_open[f]) {
        a.swing_peak.add(t.peak[f]);
        a.swing_min = std::min(a.swing_min, double(t.peak[f]));
        a.clearing += t.peak[f] >= kSwingClears;
      }
      t.touch[f] = toe;
      t.slide[f] = 0.0;
      t.swing_open[f] = false;
      t.strike_pending[f] = true;
      t.strike_max[f] = -INFINITY;
    } else {  // lift-off: a stance ends (counted when its touch-down was seen), a swing starts
      if (std::isfinite(t.touch[f].x)) {
        a.slide.add(t.slide[f]);
        a.slide_sum += t.slide[f];
      }
      t.swing_open[f] = true;
      t.strike_pending[f] = false;
      t.peak[f] = y;
    }
  }
  // Heel strike: the foot's largest toe-up pitch from the contact bit's rise (a landing foot is
  // still in the air then) to the frame its sole first touches the ground: the landing's pitch,
  // whichever frame of a coarse frame rate the touch falls on.
  if (t.strike_pending[f]) {
    t.strike_max[f] = std::max(t.strike_max[f], s.pitch_deg[f]);
    if (touching) {
      a.strike_sum += t.strike_max[f];
      ++a.strikes;
      t.strike_pending[f] = false;
    }
  }
  if (!t.seen) t.touch[f] = glm::vec2(INFINITY);  // the first stance's touch-down is unseen
  t.stance[f] = stance;
}

void FootGroundStats::observe_pelvis(StyleAcc& a, Track& t, glm::vec2 pelvis, float pace) {
  if (t.seen) {
    const double v = double(glm::length(pelvis - t.prev_pelvis)) / dt_;
    const double p = std::max(0.0, double(pace));
    if (t.window_n == 0) {
      t.window_min = t.window_max = v;
      t.pace_min = t.pace_max = p;
    }
    t.window_min = std::min(t.window_min, v);
    t.window_max = std::max(t.window_max, v);
    t.window_sum += v;
    t.pace_min = std::min(t.pace_min, p);
    t.pace_max = std::max(t.pace_max, p);
    t.pace_sum += p;
    if (++t.window_n == window_steps_) {
      const double mean = t.window_sum / t.window_n;
      if (mean >= kMovingSpeed) {
        const double ripple = (t.window_max - t.window_min) / mean;
        a.ripple_sum_all += ripple;
        ++a.windows_all;
        const double pace_mean = t.pace_sum / t.window_n;
        if (pace < 0.0f || t.pace_max - t.pace_min <= kSteadyPace * pace_mean) {
          a.ripple_sum += ripple;
          ++a.windows;
        }
      }
      t.window_n = 0;
      t.window_sum = 0.0;
      t.pace_sum = 0.0;
    }
  }
}

void FootGroundStats::observe_jerk(int style, bool turning, double jerk) {
  if (style < 0 || size_t(style) >= acc_.size()) return;
  StyleAcc& a = acc_[size_t(style)];
  const double l = std::log10(std::max(jerk, 1e-12));
  a.jerk.add(l);
  (turning ? a.jerk_turning : a.jerk_straight).add(l);
  a.jerk_max = std::max(a.jerk_max, jerk);
}

std::vector<StyleGroundReport> FootGroundStats::report() const {
  std::vector<StyleGroundReport> out;
  for (size_t s = 0; s < acc_.size(); ++s) {
    const StyleAcc& a = acc_[s];
    if (a.observed == 0 && a.jerk.total == 0) continue;
    StyleGroundReport r;
    r.style = styles_[s];
    if (!bodies_.empty()) r.body = bodies_[s];
    r.stance_samples = a.stance.total;
    r.swings = a.swing_peak.total;
    r.stances = a.slide.total;
    r.strikes = a.strikes;
    r.windows = a.windows;
    r.windows_all = a.windows_all;
    r.stance_sole_p5 = a.stance.quantile(0.05);
    r.stance_sole_min = std::isfinite(a.stance_min) ? a.stance_min : 0.0;
    r.lowest_sole = std::isfinite(a.lowest) ? a.lowest : 0.0;
    r.swing_clearance_p50 = a.swing_peak.quantile(0.5);
    r.swing_clearance_min = std::isfinite(a.swing_min) ? a.swing_min : 0.0;
    r.swings_clearing = r.swings ? double(a.clearing) / double(r.swings) : 0.0;
    r.slide_mean = r.stances ? a.slide_sum / double(r.stances) : 0.0;
    r.slide_p95 = a.slide.quantile(0.95);
    r.pelvis_ripple = a.windows ? a.ripple_sum / double(a.windows) : 0.0;
    r.pelvis_ripple_all = a.windows_all ? a.ripple_sum_all / double(a.windows_all) : 0.0;
    r.flat_pitch_deg = a.flat_pitch.quantile(0.5);
    r.heel_strike_deg = a.strikes ? a.strike_sum / double(a.strikes) - r.flat_pitch_deg : 0.0;
    if (a.foot_n[0] && a.foot_n[1]) {
      r.sole_asymmetry = std::fabs(a.sole_sum[0] / double(a.foot_n[0]) - a.sole_sum[1] / double(a.foot_n[1]));
      r.toe_asymmetry = std::fabs(a.toe_sum[0] / double(a.foot_n[0]) - a.toe_sum[1] / double(a.foot_n[1]));
    }
    auto jerk_at = [](const Histogram& h, double q) { return h.total ? std::pow(10.0, h.quantile(q)) : 0.0; };
    r.jerk_samples = a.jerk.total;
    r.jerk_turning_samples = a.jerk_turning.total;
    r.jerk_p95 = jerk_at(a.jerk, 0.95);
    r.jerk_p99 = jerk_at(a.jerk, 0.99);
    r.jerk_max = a.jerk_max;
    r.jerk_p99_straight = jerk_at(a.jerk_straight, 0.99);
    r.jerk_p99_turning = jerk_at(a.jerk_turning, 0.99);
    out.push_back(r);
  }
  return out;
}

}  // namespace crowdsynth
