#include "crowd/navigation.h"

#include <chrono>
#include <limits>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "crowd/float_lanes.h"

namespace crowdsynth {

float wrap_angle(float a) {
  constexpr float kPi = std::numbers::pi_v<float>, kTwoPi = 2.0f * std::numbers::pi_v<float>;
  a = std::fmod(a, kTwoPi);
  if (a <= -kPi) a += kTwoPi;
  if (a > kPi) a -= kTwoPi;
  return a;
}

float fast_atan2(float y, float x) {
  // atan on [0, 1] by the odd minimax polynomial of Abramowitz & Stegun 4.4.49-style fits
  // (max error ~1e-5 rad), extended by octant symmetry.
  const float ax = std::fabs(x), ay = std::fabs(y);
  const float mx = std::max(ax, ay), mn = std::min(ax, ay);
  if (mx == 0.0f) return 0.0f;
  const float a = mn / mx, s = a * a;
  float r = ((((-0.01172120f * s + 0.05265332f) * s - 0.11643287f) * s + 0.19354346f) * s - 0.33262347f) * s +
            0.99997726f;
  r *= a;
  if (ay > ax) r = std::numbers::pi_v<float> * 0.5f - r;
  if (x < 0.0f) r = std::numbers::pi_v<float> - r;
  return y < 0.0f ? -r : r;
}

NavigationSystem::NavigationSystem(const NavigationParams& p, int threads)
    : params_(p), grid_(p.cell_size), pool_(std::make_unique<WorkerPool>(threads)) {
  auto positive = [](float v, const char* name) {
    if (!(v > 0.0f) || !std::isfinite(v)) throw std::invalid_argument(std::string("navigation: ") + name + " must be > 0");
  };
  positive(p.sigma_phi, "sigma_phi");
  positive(p.sigma_d, "sigma_d");
  positive(p.predict_sigma_phi, "predict_sigma_phi");
  positive(p.predict_sigma_d, "predict_sigma_d");
  positive(p.obstacle_sigma_d, "obstacle_sigma_d");
  positive(p.predict_radius, "predict_radius");
  positive(p.horizon, "horizon");
  positive(p.max_turn_rate, "max_turn_rate");
  positive(p.cell_size, "cell_size");
  if (!(p.tie_angle >= 0.0f)) throw std::invalid_argument("navigation: tie_angle must be >= 0");
  if (p.predict_every < 1) throw std::invalid_argument("navigation: predict_every must be >= 1");
}

void NavigationSystem::set_obstacles(std::vector<CircleObstacle> circles, std::vector<SegmentObstacle> segments) {
  circles_ = std::move(circles);
  segments_ = std::move(segments);
}

void NavigationSystem::sort_inputs(const NavigationInput& in) {
  grid_.build(in.position);
  const std::span<const int32_t> order = grid_.order();
  const size_t n = order.size();
  // Padded by a lane width: the pair kernel loads four candidates at a time (and masks the rest).
  for (std::vector<float>* v : {&sx_, &sz_, &svx_, &svz_}) v->assign(n + lanes::kWidth, 0.0f);
  sid_.resize(n);
  for (size_t k = 0; k < n; ++k) {
    const int32_t i = order[k];
    sx_[k] = in.position[size_t(i)].x;
    sz_[k] = in.position[size_t(i)].y;
    svx_[k] = in.velocity[size_t(i)].x;
    svz_[k] = in.velocity[size_t(i)].y;
    sid_[k] = i;
  }
}

namespace {

// One repulsion term: sin(D) exp(-D^2 / (2 s_phi^2) - d^2 / (2 s_d^2)) with the tie rule, from
// sin D and cos D (computed from vectors, so no trigonometric call but the atan2). Obstacles.
inline float repulsion(float sin_d, float cos_d, float d2, float inv2_sphi2, float inv2_sd2, float tie,
                       float cut_angle) {
  float delta = fast_atan2(sin_d, cos_d);
  if (std::fabs(delta) > cut_angle) return 0.0f;
  if (std::fabs(delta) < tie) {
    delta = tie;
    sin_d = std::sin(tie);
  }
  return sin_d * std::exp(-delta * delta * inv2_sphi2 - d2 * inv2_sd2);
}

using lanes::F4;
using lanes::splat;

// The same term on four pairs at once (zero where the angular cutoff drops it); exp by
// lanes::exp_neg, so a term differs from the scalar one by float rounding only (~2e-7 relative).
inline F4 repulsion(F4 sin_d, F4 cos_d, F4 d2, F4 inv2_sphi2, F4 inv2_sd2, F4 tie, F4 sin_tie, F4 cut_angle) {
  F4 delta = lanes::atan2(sin_d, cos_d);
  const F4 ad = lanes::abs(delta);
  const F4 tied = ad < tie;
  delta = lanes::select(tied, tie, delta);
  sin_d = lanes::select(tied, sin_tie, sin_d);
  return lanes::and_not(ad > cut_angle, sin_d * lanes::exp_neg(-delta * delta * inv2_sphi2 - d2 * inv2_sd2));
}

// The pair terms of one character i, in two stages, both branch-free over lanes. Stage 1
// (candidates()) runs the cheap cutoff tests of navigation.h (distance, approaching within the
// horizon, closest approach) on four grid candidates at a time, straight from the sorted arrays,
// and appends the survivors to stack buffers; stage 2 (flush_avoid(), flush_predict()) evaluates
// the angular terms (atan2, exp) on the survivors only: in a 0.25 / m^2 crowd ~6 and ~8 of the
// ~27 characters within the query radius. A step allocates nothing.
constexpr int kSurvivors = 64;  // buffer entries; flushed when fewer than a lane width are left
struct PairConstants {
  F4 r_avoid2, r_pred2, min_vv, horizon, pc_cut2, tiny, slow_cos, min_speed, inv_min_speed, inv_ramp;
  bool ramp;
  F4 i_sphi, i_sd, i_psphi, i_psd, cut_phi, cut_pphi, tie, sin_tie;
  bool avoid;
};

class PairTerms {
 public:
  // predict: evaluate the predictive term for this character (false: a step that reuses its last).
  PairTerms(const PairConstants& k, bool predict, float fx, float fz, glm::vec2 pi, glm::vec2 vi)
      : k_(k), predict_on_(predict), fx_(splat(fx)), fz_(splat(fz)), xi_(splat(pi.x)), zi_(splat(pi.y)),
        vx_(splat(vi.x)), vz_(splat(vi.y)) {}

  // Candidates [b, e) of the sorted arrays (readable up to e + 3: the arrays are padded).
  void candidates(const float* sx, const float* sz, const float* svx, const float* svz, int32_t b, int32_t e) {
    const F4 zero = splat(0.0f);
    for (int32_t l = b; l < e; l += lanes::kWidth) {
      const F4 valid = lanes::iota() < splat(float(e - l));
      const F4 dx = lanes::loadu(sx + l) - xi_, dz = lanes::loadu(sz + l) - zi_;
      const F4 d2 = dx * dx + dz * dz;
      // d2 = 0: itself (or someone on the very same spot): no term is defined.
      const int near = lanes::bits(valid & (d2 > zero) & (d2 < k_.r_avoid2));
      alignas(16) float xs[lanes::kWidth], zs[lanes::kWidth], d2s[lanes::kWidth];
      if (near != 0) {
        lanes::store(xs, dx);
        lanes::store(zs, dz);
        lanes::store(d2s, d2);
        for (int q = 0; q < lanes::kWidth; ++q) {  // append (store always, count the survivors)
          ax_[na_] = xs[q];
          az_[na_] = zs[q];
          ad2_[na_] = d2s[q];
          na_ += (near >> q) & 1;
        }
        if (na_ > kSurvivors - lanes::kWidth) flush_avoid();
      }
      if (!predict_on_) continue;
      const F4 vx = lanes::loadu(svx + l) - vx_, vz = lanes::loadu(svz + l) - vz_;
      const F4 vv = vx * vx + vz * vz;
      F4 ok = lanes::and_not(vv < k_.min_vv, valid & (d2 < k_.r_pred2));
      // Only approaching pairs (t* > 0) within the horizon.
      const F4 t = -(dx * vx + dz * vz) / vv;
      ok = lanes::and_not(t > k_.horizon, ok & (t > zero));
      F4 rx = dx + vx * t, rz = dz + vz * t;
      const F4 dpc2 = rx * rx + rz * rz;
      ok = lanes::and_not(dpc2 > k_.pc_cut2, ok);
      const F4 exact = dpc2 < k_.tiny;  // an exact collision: the direction is the current one
      rx = lanes::select(exact, dx, rx);
      rz = lanes::select(exact, dz, rz);
      const int keep = lanes::bits(lanes::and_not(rx * rx + rz * rz == zero, ok));
      if (keep == 0) continue;
      alignas(16) float ws[lanes::kWidth];
      const F4 one = splat(1.0f);
      lanes::store(ws, k_.ramp ? lanes::min(one, t * k_.inv_ramp) *
                                     lanes::min(one, (lanes::sqrt(vv) - k_.min_speed) * k_.inv_min_speed)
                               : one);
      lanes::store(xs, rx);
      lanes::store(zs, rz);
      lanes::store(d2s, dpc2);
      for (int q = 0; q < lanes::kWidth; ++q) {
        px_[np_] = xs[q];
        pz_[np_] = zs[q];
        pd2_[np_] = d2s[q];
        pw_[np_] = ws[q];
        np_ += (keep >> q) & 1;
      }
      if (np_ > kSurvivors - lanes::kWidth) flush_predict();
    }
  }

  // Stage 2 on the buffered survivors. After the last candidates, flush both, then read the sums.
  void flush_avoid() {
    const F4 one = splat(1.0f), none = splat(std::numeric_limits<float>::max());
    for (int l = 0; l < na_; l += lanes::kWidth) {
      const F4 valid = lanes::iota() < splat(float(na_ - l));
      const F4 dx = lanes::load(ax_ + l), dz = lanes::load(az_ + l), d2 = lanes::load(ad2_ + l);
      const F4 inv_d = one / lanes::sqrt(d2);
      const F4 ux = dx * inv_d, uz = dz * inv_d;
      const F4 sin_d = fx_ * uz - fz_ * ux, cos_d = fz_ * uz + fx_ * ux;
      front2_ = lanes::min(front2_, lanes::select(valid & (cos_d > k_.slow_cos), d2, none));
      if (k_.avoid)
        avoid_ = avoid_ + (valid & repulsion(sin_d, cos_d, d2, k_.i_sphi, k_.i_sd, k_.tie, k_.sin_tie, k_.cut_phi));
    }
    na_ = 0;
  }
  void flush_predict() {
    for (int l = 0; l < np_; l += lanes::kWidth) {
      const F4 valid = lanes::iota() < splat(float(np_ - l));
      const F4 rx = lanes::load(px_ + l), rz = lanes::load(pz_ + l), dpc2 = lanes::load(pd2_ + l);
      const F4 rl = lanes::sqrt(rx * rx + rz * rz);
      const F4 ux = rx / rl, uz = rz / rl;
      predict_ = predict_ + (valid & (lanes::load(pw_ + l) * repulsion(fx_ * uz - fz_ * ux, fz_ * uz + fx_ * ux, dpc2,
                                                                       k_.i_psphi, k_.i_psd, k_.tie, k_.sin_tie,
                                                                       k_.cut_pphi)));
    }
    np_ = 0;
  }
  float avoid() const { return lanes::sum(avoid_); }
  float predict() const { return lanes::sum(predict_); }
  float front2() const { return lanes::min_of(front2_); }  // nearest squared distance ahead

 private:
  const PairConstants& k_;
  bool predict_on_;
  F4 fx_, fz_, xi_, zi_, vx_, vz_;  // forward, position and velocity of i
  F4 avoid_ = splat(0.0f), predict_ = splat(0.0f), front2_ = splat(std::numeric_limits<float>::max());
  int na_ = 0, np_ = 0;
  // Survivors: inside the avoidance radius (offset, squared distance); predictive term not cut
  // off (offset at the closest approach, its squared length).
  alignas(16) float ax_[kSurvivors], az_[kSurvivors], ad2_[kSurvivors];
  alignas(16) float px_[kSurvivors], pz_[kSurvivors], pd2_[kSurvivors], pw_[kSurvivors];  // pw_: ramp weight
};

using Clock = std::chrono::steady_clock;

}  // namespace

void NavigationSystem::heading_rates(const NavigationInput& in, std::span<float> out, NavigationTerms terms,
                                     std::span<float> speed_factor) {
  const size_t n = in.position.size();
  if (in.heading.size() != n || in.velocity.size() != n || in.goal_heading.size() != n || out.size() != n ||
      (!in.goal_gain.empty() && in.goal_gain.size() != n) || (!speed_factor.empty() && speed_factor.size() != n))
    throw std::invalid_argument("navigation: input sizes differ");
  const auto t0 = Clock::now();
  sort_inputs(in);
  const auto t1 = Clock::now();

  const NavigationParams& p = params_;
  const float r_avoid = 3.0f * p.sigma_d;
  const float r_query = std::max(r_avoid, terms.predict ? p.predict_radius : 0.0f);
  const float i_osd = 0.5f / (p.obstacle_sigma_d * p.obstacle_sigma_d);
  const float i_sphi = 0.5f / (p.sigma_phi * p.sigma_phi);
  const float cut_phi = 3.0f * p.sigma_phi;
  const float r_obst = 3.0f * p.obstacle_sigma_d;
  const bool slow = !speed_factor.empty() && p.slow_distance > 0.0f;
  const bool neighbours = terms.avoid || terms.predict || slow;
  PairConstants k;
  k.r_avoid2 = splat(r_avoid * r_avoid);
  k.r_pred2 = splat(p.predict_radius * p.predict_radius);
  k.min_vv = splat(std::max(1e-8f, p.predict_min_speed * p.predict_min_speed));
  k.horizon = splat(p.horizon);
  k.pc_cut2 = splat(9.0f * p.predict_sigma_d * p.predict_sigma_d);
  k.tiny = splat(1e-8f);
  k.ramp = p.predict_ramp > 0.0f;
  k.inv_ramp = splat(k.ramp ? 1.0f / p.predict_ramp : 0.0f);
  k.min_speed = splat(p.predict_min_speed);
  k.inv_min_speed = splat(p.predict_min_speed > 0.0f ? 1.0f / p.predict_min_speed : 1e30f);
  k.slow_cos = splat(std::cos(p.slow_angle));
  k.i_sphi = splat(i_sphi);
  k.i_sd = splat(0.5f / (p.sigma_d * p.sigma_d));
  k.i_psphi = splat(0.5f / (p.predict_sigma_phi * p.predict_sigma_phi));
  k.i_psd = splat(0.5f / (p.predict_sigma_d * p.predict_sigma_d));
  k.cut_phi = splat(cut_phi);
  k.cut_pphi = splat(3.0f * p.predict_sigma_phi);
  k.tie = splat(p.tie_angle);
  k.sin_tie = splat(std::sin(p.tie_angle));
  k.avoid = terms.avoid;
  // Predictive term every `predict_every` steps per character, staggered by index (navigation.h):
  // a character refreshes its sum when (step + i) % every == 0 and reuses it in between. A new
  // crowd size (or the first step) refreshes everybody.
  const int64_t every = std::max(1, p.predict_every);
  const bool refresh_all = predict_held_.size() != n || every == 1;
  if (predict_held_.size() != n) predict_held_.assign(n, 0.0f);
  const int64_t step = predict_step_++;

  // Characters in grid order (sid_): the candidates of neighbouring characters are neighbouring
  // memory. Each writes only its own outputs, so the order does not change any result.
  auto body = [&](int64_t begin, int64_t end) {
    for (int64_t kk = begin; kk < end; ++kk) {
      const size_t i = size_t(sid_[size_t(kk)]);
      const glm::vec2 pi(sx_[size_t(kk)], sz_[size_t(kk)]);
      const float phi = in.heading[i];
      if (!std::isfinite(phi)) {
        out[i] = 0.0f;
        continue;
      }
      const float fx = std::sin(phi), fz = std::cos(phi);
      const glm::vec2 vi = in.velocity[i];
      float rate = 0.0f;
      if (terms.goal && std::isfinite(in.goal_heading[i])) {
        const float g = in.goal_gain.empty() ? p.goal_gain : in.goal_gain[i];
        rate += g * std::sin(in.goal_heading[i] - phi);
      }
      const bool refresh = terms.predict && (refresh_all || (step + int64_t(i)) % every == 0);
      PairTerms pairs(k, refresh, fx, fz, pi, vi);
      if (neighbours) {
        grid_.for_each_row_in_disc(pi, refresh ? r_query : r_avoid, [&](int32_t b, int32_t e) {
          pairs.candidates(sx_.data(), sz_.data(), svx_.data(), svz_.data(), b, e);
        });
        pairs.flush_avoid();
        pairs.flush_predict();
      }
      float predicted = 0.0f;
      if (terms.predict) {
        if (refresh) predict_held_[i] = pairs.predict();  // only this character's entry: two-phase
        predicted = predict_held_[i];
      }
      rate += p.avoid_gain * pairs.avoid() + p.predict_gain * predicted;
      if (terms.obstacles) {
        float obst = 0.0f;
        auto obstacle = [&](glm::vec2 toward, float surface_d) {
          const float l2 = toward.x * toward.x + toward.y * toward.y;
          if (l2 == 0.0f || surface_d > r_obst) return;
          const float inv = 1.0f / std::sqrt(l2);
          const float ux = toward.x * inv, uz = toward.y * inv;
          const float d = std::max(surface_d, 0.0f);
          obst += repulsion(fx * uz - fz * ux, fz * uz + fx * ux, d * d, i_sphi, i_osd, p.tie_angle, cut_phi);
        };
        for (const CircleObstacle& c : circles_) {
          const glm::vec2 r = c.center - pi;
          obstacle(r, std::sqrt(r.x * r.x + r.y * r.y) - c.radius);
        }
        for (const SegmentObstacle& s : segments_) {
          const glm::vec2 ab = s.b - s.a;
          const float l2 = glm::dot(ab, ab);
          const float t = l2 > 0.0f ? std::clamp(glm::dot(pi - s.a, ab) / l2, 0.0f, 1.0f) : 0.0f;
          const glm::vec2 r = s.a + t * ab - pi;
          obstacle(r, std::sqrt(glm::dot(r, r)));
        }
        rate += p.obstacle_gain * obst;
      }
      out[i] = std::clamp(rate, -p.max_turn_rate, p.max_turn_rate);
      if (!speed_factor.empty()) {
        const float front2 = pairs.front2();
        speed_factor[i] = slow ? std::clamp((std::sqrt(front2) - p.slow_stop) / p.slow_distance, p.slow_min, 1.0f) : 1.0f;
      }
    }
  };
  pool_->run(int64_t(sid_.size()), body);
  // Characters off the grid (non-finite position) get no turn.
  for (size_t i = 0; i < n; ++i)
    if (grid_.cell_of(i) < 0) out[i] = 0.0f;
  const auto t2 = Clock::now();
  grid_s_ = std::chrono::duration<double>(t1 - t0).count();
  terms_s_ = std::chrono::duration<double>(t2 - t1).count();
}

int64_t NavigationSystem::count_neighbours(std::span<const glm::vec2> position, float radius) {
  grid_.build(position);
  const std::span<const int32_t> order = grid_.order();
  sx_.resize(order.size());
  sz_.resize(order.size());
  for (size_t k = 0; k < order.size(); ++k) {
    sx_[k] = position[size_t(order[k])].x;
    sz_[k] = position[size_t(order[k])].y;
  }
  const float r2 = radius * radius;
  int64_t total = 0;
  for (size_t i = 0; i < position.size(); ++i) {
    const glm::vec2 pi = position[i];
    if (!std::isfinite(pi.x) || !std::isfinite(pi.y)) continue;
    grid_.for_each_row(pi, radius, [&](int32_t b, int32_t e) {
      for (int32_t k = b; k < e; ++k) {
        const float dx = sx_[size_t(k)] - pi.x, dz = sz_[size_t(k)] - pi.y;
        total += (dx * dx + dz * dz <= r2);
      }
    });
    --total;  // itself
  }
  return total;
}

}  // namespace crowdsynth
