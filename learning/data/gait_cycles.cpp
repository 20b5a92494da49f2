#include "data/gait_cycles.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

// Where the GaitCycleOptions defaults come from (measured on the retargeted data, canonical body):
// - contact_height_m = 0.04: on CMU-16 16_15 (30 fps) the stance ankle stays 0.004-0.03 m and the
//   stance toe 0.003-0.02 m above their floor levels, the swing ankle peaks at 0.18-0.20 m and the
//   swing toe at 0.09-0.11 m; 4 cm sits above stance noise and far below the swing.
// - contact_speed_mps = 0.7: stance ankle/toe speeds are < 0.45 m/s (central differences), swing
//   speeds 1.5-5 m/s; at landing the ankle slows 1.56 -> 0.65 -> 0.43 m/s over two 30 fps frames,
//   so 0.7 m/s (about half the walking speed) marks the first slow frame on the floor.
// - stance_speed_factor = 2: the stance speeds (median speed below the contact height) of the
//   default config's clips' foot points are 0.09-0.50 m/s (most 0.1-0.25), so 2 x that stays
//   below 0.7 m/s except for the three fastest points (0.67-0.99 m/s, still below the 1.5 m/s of
//   a swing); the default data's cycle counts are unchanged (205 accepted, 21 rejected). A stance
//   foot that slides at 0.9 m/s gets a threshold of 1.8 m/s.
// - min_run_s = 0.1: half the shortest real stance or swing phase seen in accepted cycles (~0.2 s,
//   100STYLE rushed: 0.7 s cycles with 35-40 % swing); shorter runs are threshold flicker.
// - duration ratio [0.7, 1.4]: accepted CMU-16 cycles are 0.8-1.33 s around clip medians of
//   0.9-1.2 s; the rejected ones on 100STYLE are standing, turning on the spot or stopping
//   (1.25-6.2 s, i.e. >= 1.41 x median) plus partial end cycles (0.36-0.6 x median, imusim,
//   cgspeed, 100STYLE).
// - min_speed_mps = 0.2: the slowest accepted cycle of the default data is 0.32 m/s (100STYLE
//   angry, inside a 53 deg turn; every other one is >= 0.56 m/s, CMU-16 slow walks 0.84 m/s),
//   while cgspeed 131_01 (stylized start-walk-stop) has a duration-accepted cycle at -0.02 m/s
//   (frames 787-932: stepping in place / backwards) and the standing or turning-on-the-spot cycles
//   are at -0.04..0.01 m/s; 0.2 m/s lies between the two groups.
// - rms_outlier_factor = 2.5: among duration-accepted cycles of CMU-16 + 100STYLE the distance to
//   the clip's mean cycle / the clip median is 1.54 at the 90th, 2.0 at the 95th percentile and
//   2.32 at most, so 2.5 keeps all genuine walking and catches gross mis-segmentations.
// - rms_outlier_floor = 0.005: the clip median distances of the default config's clips with two or
//   more cycles are 0.017-0.051 (CMU-16) and 0.12-0.15 (100STYLE), so the floor (0.3 degrees) never
//   keeps a cycle of real data the factor would reject as more than 2.5 x such a median.
namespace crowdsynth::learn {
namespace {

// Floor level of a foot point: this percentile of the lower of the two feet's heights over the
// clip (the stance foot is the lower one for most of each step; see retarget.cpp, same choice).
constexpr double kFloorPercentile = 0.10;

double percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Removes runs of `value` shorter than min_run frames by flipping them.
void drop_short_runs(std::vector<uint8_t>& c, uint8_t value, int min_run) {
  const int n = static_cast<int>(c.size());
  for (int i = 0; i < n;) {
    int j = i;
    while (j < n && c[j] == c[i]) ++j;
    // Runs touching the clip ends are kept: their true length is unknown.
    if (c[i] == value && j - i < min_run && i > 0 && j < n)
      for (int k = i; k < j; ++k) c[k] = static_cast<uint8_t>(1 - value);
    i = j;
  }
}

std::vector<uint8_t> clean_contact(std::vector<uint8_t> c, int min_run) {
  drop_short_runs(c, 1, min_run);  // flickers of contact during swing
  drop_short_runs(c, 0, min_run);  // flickers of lift-off during stance
  return c;
}

std::vector<int> run_starts(const std::vector<uint8_t>& c) {
  std::vector<int> s;
  for (size_t i = 1; i < c.size(); ++i)
    if (c[i] && !c[i - 1]) s.push_back(static_cast<int>(i));
  return s;
}

std::vector<double> speeds(const std::vector<glm::dvec3>& p, double dt) {
  const int n = static_cast<int>(p.size());
  std::vector<double> v(n, 0.0);
  for (int f = 0; f < n; ++f) {
    const int a = std::max(f - 1, 0), b = std::min(f + 1, n - 1);
    if (b > a) v[f] = glm::length(p[b] - p[a]) / ((b - a) * dt);
  }
  return v;
}

// Contact speed threshold of one foot point (GaitCycleOptions::stance_speed_factor): the larger of
// the absolute threshold and the factor x the median speed over the frames where the point is
// below the contact height (mostly stance; a swing foot passes that band only briefly).
double speed_threshold(const std::vector<double>& height, const std::vector<double>& speed,
                       const GaitCycleOptions& options) {
  std::vector<double> low;
  for (size_t f = 0; f < height.size(); ++f)
    if (height[f] < options.contact_height_m) low.push_back(speed[f]);
  return std::max(options.contact_speed_mps, options.stance_speed_factor * median(std::move(low)));
}

}  // namespace

int ClipCycles::accepted() const {
  int n = 0;
  for (const GaitCycle& c : cycles) n += c.accepted ? 1 : 0;
  return n;
}

FootContacts foot_contacts(const CanonicalMotion& motion, const GaitCycleOptions& options) {
  const int n = motion.frame_count;
  if (n <= 0) throw std::invalid_argument(motion.source + ": empty motion");
  const Skeleton& cs = canonical_skeleton();
  std::vector<glm::dquat> wr(cs.joint_count());
  std::vector<glm::dvec3> wp(cs.joint_count());
  std::vector<glm::dvec3> la(n), lt(n), ra(n), rt(n);
  std::vector<double> ankle_low(n), toe_low(n);
  for (int f = 0; f < n; ++f) {
    canonical_world_pose(motion, f, wr, wp);
    la[f] = wp[canonical_skeleton_index(kLFoot)];
    lt[f] = wp[canonical_skeleton_index(kLToes)];
    ra[f] = wp[canonical_skeleton_index(kRFoot)];
    rt[f] = wp[canonical_skeleton_index(kRToes)];
    ankle_low[f] = std::min(la[f].y, ra[f].y);
    toe_low[f] = std::min(lt[f].y, rt[f].y);
  }
  FootContacts fc;
  fc.ankle_floor = percentile(ankle_low, kFloorPercentile);
  fc.toe_floor = percentile(toe_low, kFloorPercentile);
  const int min_run =
      std::max(1, static_cast<int>(std::lround(options.min_run_s / motion.frame_time)));
  auto track = [&](const std::vector<glm::dvec3>& ankle, const std::vector<glm::dvec3>& toe) {
    FootContactTrack t;
    t.ankle_speed = speeds(ankle, motion.frame_time);
    t.toe_speed = speeds(toe, motion.frame_time);
    t.ankle_height.resize(n);
    t.toe_height.resize(n);
    for (int f = 0; f < n; ++f) {
      t.ankle_height[f] = ankle[f].y - fc.ankle_floor;
      t.toe_height[f] = toe[f].y - fc.toe_floor;
    }
    t.ankle_speed_threshold = speed_threshold(t.ankle_height, t.ankle_speed, options);
    t.toe_speed_threshold = speed_threshold(t.toe_height, t.toe_speed, options);
    std::vector<uint8_t> heel(n), any(n);
    for (int f = 0; f < n; ++f) {
      const bool a = t.ankle_height[f] < options.contact_height_m &&
                     t.ankle_speed[f] < t.ankle_speed_threshold;
      const bool b =
          t.toe_height[f] < options.contact_height_m && t.toe_speed[f] < t.toe_speed_threshold;
      heel[f] = a ? 1 : 0;
      any[f] = (a || b) ? 1 : 0;
    }
    heel = clean_contact(heel, min_run);
    t.contact = clean_contact(any, min_run);
    // A heel strike is the start of an ankle contact run that falls inside a foot contact run
    // which itself starts within min_run frames (the heel lands first or with the toes).
    for (int s : run_starts(heel)) {
      int g = s;
      while (g > 0 && t.contact[g - 1]) --g;
      if (g == 0) continue;  // contact since the clip start: the strike time is unknown
      if (s - g <= min_run && (t.strikes.empty() || g > t.strikes.back())) t.strikes.push_back(g);
    }
    // Contact margin of frame f: < 0 in contact (either point below both thresholds).
    const auto margin = [&](int f) {
      const auto point = [&](double h, double v, double threshold) {
        return std::max(h / options.contact_height_m, v / threshold) - 1.0;
      };
      return std::min(point(t.ankle_height[f], t.ankle_speed[f], t.ankle_speed_threshold),
                      point(t.toe_height[f], t.toe_speed[f], t.toe_speed_threshold));
    };
    for (int g : t.strikes) {
      const double before = margin(g - 1), at = margin(g);
      // Run cleaning can start a run on a frame outside the raw test: then the frame itself.
      const double u = before > 0.0 && at < 0.0 ? before / (before - at) : 1.0;
      t.strike_times.push_back(g - 1 + u);
    }
    return t;
  };
  fc.left = track(la, lt);
  fc.right = track(ra, rt);
  return fc;
}

Eigen::MatrixXd resample_cycle(const Eigen::MatrixXd& track, double start, double end, int samples,
                               bool close) {
  const int n = static_cast<int>(track.cols());
  if (!(start >= 0.0 && start < end && end <= n - 1) || samples < 1)
    throw std::invalid_argument(
        "resample_cycle: need 0 <= start < end <= frames - 1, samples >= 1");
  auto col = [&](int i) { return track.col(std::clamp(i, 0, n - 1)); };
  auto at = [&](double t) -> Eigen::VectorXd {
    const int i = std::min(static_cast<int>(std::floor(t)), n - 1);
    const double u = t - i;
    const Eigen::VectorXd p0 = col(i - 1), p1 = col(i), p2 = col(i + 1), p3 = col(i + 2);
    return 0.5 * (2.0 * p1 + (p2 - p0) * u + (2.0 * p0 - 5.0 * p1 + 4.0 * p2 - p3) * u * u +
                  (3.0 * p1 - p0 - 3.0 * p2 + p3) * u * u * u);
  };
  Eigen::MatrixXd out(track.rows(), samples);
  for (int k = 0; k < samples; ++k) out.col(k) = at(start + (end - start) * k / samples);
  if (close) {
    const Eigen::VectorXd drift = at(end) - out.col(0);
    for (int k = 0; k < samples; ++k) out.col(k) -= drift * (static_cast<double>(k) / samples);
  }
  return out;
}

ClipCycles segment_gait_cycles(const CanonicalMotion& motion, const JointAngleTrack& track,
                               const GaitCycleOptions& options) {
  if (motion.frame_count != track.frame_count || track.dofs.cols() != motion.frame_count)
    throw std::invalid_argument(motion.source + ": motion and joint-angle track differ in length");
  if (options.samples < 4) throw std::invalid_argument("gait cycles: samples must be >= 4");
  if (!(options.min_duration_ratio < options.max_duration_ratio) ||
      !(options.rms_outlier_factor > 0) || !(options.rms_outlier_floor >= 0) ||
      !(options.stance_speed_factor >= 0) || !std::isfinite(options.stance_speed_factor) ||
      std::isnan(options.min_speed_mps))
    throw std::invalid_argument("gait cycles: invalid outlier thresholds");
  ClipCycles out;
  out.source = motion.source;
  out.duration_s = motion.frame_count * motion.frame_time;
  out.contacts = foot_contacts(motion, options);
  const FootContacts& fc = out.contacts;
  const std::vector<int>& ls = fc.left.strikes;
  const std::vector<double>& lt = fc.left.strike_times;
  const double dt = motion.frame_time;
  const double rad2deg = 180.0 / std::numbers::pi;

  for (size_t i = 0; i + 1 < ls.size(); ++i) {
    GaitCycle c;
    c.start_frame = ls[i];
    c.end_frame = ls[i + 1];
    c.start_time = lt[i];
    c.end_time = lt[i + 1];
    const int a = c.start_frame, b = c.end_frame, len = b - a;
    c.duration_s = (c.end_time - c.start_time) * dt;
    c.curvature_deg = (track.heading[b] - track.heading[a]) * rad2deg;
    c.yaw_rate_dps = c.curvature_deg / c.duration_s;
    double speed = 0.0, lst = 0.0, rst = 0.0;
    for (int f = a; f < b; ++f) {
      speed += track.forward_speed[f];
      lst += fc.left.contact[f];
      rst += fc.right.contact[f];
    }
    c.speed_mps = speed / len;
    c.source_speed_mps = c.speed_mps / motion.scale;
    c.left_stance = lst / len;
    c.right_stance = rst / len;
    c.left_swing = 1.0 - c.left_stance;
    c.right_swing = 1.0 - c.right_stance;
    for (int f = a + 1; f < b; ++f) {
      if (c.left_off_phase < 0 && fc.left.contact[f - 1] && !fc.left.contact[f])
        c.left_off_phase = static_cast<double>(f - a) / len;
      if (c.right_off_phase < 0 && fc.right.contact[f - 1] && !fc.right.contact[f])
        c.right_off_phase = static_cast<double>(f - a) / len;
    }
    for (int s : fc.right.strikes)
      if (s > a && s < b) {
        c.right_on_phase = static_cast<double>(s - a) / len;
        break;
      }
    c.closure_rms = std::sqrt((track.dofs.col(b) - track.dofs.col(a)).squaredNorm() /
                              static_cast<double>(track.dofs.rows()));
    c.x = resample_cycle(track.dofs, c.start_time, c.end_time, options.samples, options.close_cycles);
    out.cycles.push_back(std::move(c));
  }
  if (out.cycles.empty()) return out;

  std::vector<double> durations;
  for (const GaitCycle& c : out.cycles) durations.push_back(c.duration_s);
  out.median_duration_s = median(durations);
  for (GaitCycle& c : out.cycles) {
    const double r = c.duration_s / out.median_duration_s;
    if (r < options.min_duration_ratio || r > options.max_duration_ratio) {
      c.accepted = false;
      c.rejection = "duration " + std::to_string(c.duration_s) + " s is " + std::to_string(r) +
                    " x the clip median " + std::to_string(out.median_duration_s) + " s (allowed " +
                    std::to_string(options.min_duration_ratio) + ".." +
                    std::to_string(options.max_duration_ratio) + ")";
    } else if (c.speed_mps < options.min_speed_mps) {
      c.accepted = false;
      char text[160];
      std::snprintf(text, sizeof text,
                    "mean forward speed %.2f m/s is below %.2f m/s (walking in place, backwards or too "
                    "slowly)",
                    c.speed_mps, options.min_speed_mps);
      c.rejection = text;
    }
  }
  Eigen::MatrixXd mean = Eigen::MatrixXd::Zero(kJointAngleDofCount, options.samples);
  int kept = 0;
  for (const GaitCycle& c : out.cycles)
    if (c.accepted) mean += c.x, ++kept;
  if (kept == 0) return out;
  mean /= kept;
  std::vector<double> dist;
  for (GaitCycle& c : out.cycles) {
    c.distance_to_mean = std::sqrt((c.x - mean).squaredNorm() / static_cast<double>(mean.size()));
    if (c.accepted) dist.push_back(c.distance_to_mean);
  }
  out.median_distance = median(dist);
  if (kept >= 3) {
    for (GaitCycle& c : out.cycles)
      if (c.accepted && c.distance_to_mean > options.rms_outlier_factor * out.median_distance &&
          c.distance_to_mean > options.rms_outlier_floor) {
        c.accepted = false;
        c.rejection = "RMS distance to the clip's mean cycle " +
                      std::to_string(c.distance_to_mean) + " is " +
                      std::to_string(c.distance_to_mean / out.median_distance) + " x the median " +
                      std::to_string(out.median_distance) + " (allowed " +
                      std::to_string(options.rms_outlier_factor) + ")";
      }
  }
  return out;
}

}  // namespace crowdsynth::learn
