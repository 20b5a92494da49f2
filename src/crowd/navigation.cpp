#include "crowd/navigation.h"

#include <array>
#include <chrono>
#include <limits>
#include <cmath>
#include <numbers>
#include <stdexcept>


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

namespace {
// The grid cell of NavigationParams::cell_size: at least a thirtieth of the largest query radius,
// so that a query disc spans at most 2 * (30 + 1e-3) + 2 < 64 rows (nav::kMaxQueryRows).
float grid_cell(const NavigationParams& p) {
  return std::max(p.cell_size, std::max(3.0f * p.sigma_d, p.predict_radius) / 30.0f);
}
}  // namespace

NavigationSystem::NavigationSystem(const NavigationParams& p, int threads)
    : params_(p), grid_(grid_cell(p)), back_end_(nav::best_pair_back_end()), lanes_(&nav::pair_lanes(back_end_)),
      pool_(std::make_unique<WorkerPool>(threads)) {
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
  positive(p.steer_hz, "steer_hz");
}

void NavigationSystem::set_pair_back_end(nav::PairBackEnd b) {
  lanes_ = &nav::pair_lanes(b);
  back_end_ = b;
}

void NavigationSystem::set_obstacles(std::vector<CircleObstacle> circles, std::vector<SegmentObstacle> segments) {
  circles_ = std::move(circles);
  segments_ = std::move(segments);
}

void NavigationSystem::sort_inputs(const NavigationInput& in) {
  grid_.build(in.position);
  const std::span<const int32_t> order = grid_.order();
  const size_t n = order.size();
  // Padded by a lane group: the pair kernels load whole groups of candidates (and mask the rest).
  for (std::vector<float>* v : {&sx_, &sz_, &svx_, &svz_}) {
    v->resize(n + nav::kMaxLanes);
    std::fill(v->begin() + std::ptrdiff_t(n), v->end(), 0.0f);
  }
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
  nav::PairScalars k;
  k.r_avoid = r_avoid;
  k.r_query = r_query;
  k.r_avoid2 = r_avoid * r_avoid;
  k.r_pred2 = p.predict_radius * p.predict_radius;
  k.min_vv = std::max(1e-8f, p.predict_min_speed * p.predict_min_speed);
  k.horizon = p.horizon;
  k.pc_cut2 = 9.0f * p.predict_sigma_d * p.predict_sigma_d;
  k.tiny = 1e-8f;
  k.ramp = p.predict_ramp > 0.0f;
  k.inv_ramp = k.ramp ? 1.0f / p.predict_ramp : 0.0f;
  k.min_speed = p.predict_min_speed;
  k.inv_min_speed = p.predict_min_speed > 0.0f ? 1.0f / p.predict_min_speed : 1e30f;
  k.slow_cos = std::cos(p.slow_angle);
  k.slow_stop = p.slow_stop;
  k.slow_d0 = p.slow_distance;
  k.slow_time = p.slow_time;
  k.i_sphi = i_sphi;
  k.i_sd = 0.5f / (p.sigma_d * p.sigma_d);
  k.i_psphi = 0.5f / (p.predict_sigma_phi * p.predict_sigma_phi);
  k.i_psd = 0.5f / (p.predict_sigma_d * p.predict_sigma_d);
  k.cut_phi = cut_phi;
  k.cut_pphi = 3.0f * p.predict_sigma_phi;
  k.tie = p.tie_angle;
  k.sin_tie = std::sin(p.tie_angle);
  k.avoid = terms.avoid;
  const nav::SortedCrowd crowd{sx_.data(), sz_.data(), svx_.data(), svz_.data()};
  const nav::GridLayout layout{grid_.cell_starts().data(), grid_.columns(), grid_.rows(), grid_.origin().x,
                               grid_.origin().y, grid_.inverse_cell_size()};
  // Predictive term every `predict_every` steps per character, staggered by index (navigation.h):
  // a character refreshes its sum when (step + i) % every == 0 and reuses it in between. A new
  // crowd size (or the first step) refreshes everybody.
  const int64_t every = std::max(1, p.predict_every);
  const bool refresh_all = predict_held_.size() != n || every == 1;
  if (predict_held_.size() != n) predict_held_.assign(n, 0.0f);
  const int64_t step = predict_step_++;

  // Characters in grid order (sid_): the candidates of neighbouring characters are neighbouring
  // memory. Each writes only its own outputs, so the order does not change any result. The pair
  // kernel takes blocks of nav::kPairBlock characters (pair_kernel.h).
  auto body = [&](int64_t begin, int64_t end) {
    std::array<nav::PairCharacter, nav::kPairBlock> chars;
    std::array<nav::PairSums, nav::kPairBlock> sums;
    // Per character of a block: heading, its sine and cosine; goal direction relative to the
    // heading (0 where there is no goal: unused) and its sine.
    alignas(32) std::array<float, nav::kPairBlock> phi, phi_sin, phi_cos, to_goal, goal_sin, goal_cos;
    for (int64_t block = begin; block < end; block += nav::kPairBlock) {
      const int count = int(std::min<int64_t>(nav::kPairBlock, end - block));
      for (int q = 0; q < count; ++q) {
        const size_t i = size_t(sid_[size_t(block + q)]);
        phi[size_t(q)] = in.heading[i];
        const float d = in.goal_heading[i] - in.heading[i];
        to_goal[size_t(q)] = std::isfinite(d) ? d : 0.0f;  // else unused
      }
      lanes_->sin_cos(phi.data(), phi_sin.data(), phi_cos.data(), count);
      if (terms.goal) lanes_->sin_cos(to_goal.data(), goal_sin.data(), goal_cos.data(), count);
      for (int q = 0; q < count; ++q) {
        const size_t kk = size_t(block + q), i = size_t(sid_[kk]);
        const bool finite = std::isfinite(phi[size_t(q)]);  // not: no turn, no pair terms
        chars[size_t(q)] = {phi_sin[size_t(q)], phi_cos[size_t(q)], sx_[kk], sz_[kk], svx_[kk], svz_[kk], finite && neighbours,
                            finite && terms.predict && (refresh_all || (step + int64_t(i)) % every == 0)};
      }
      lanes_->terms(k, layout, crowd, std::span(chars.data(), size_t(count)), std::span(sums.data(), size_t(count)));
      for (int q = 0; q < count; ++q) {
        const size_t i = size_t(sid_[size_t(block + q)]);
        const nav::PairCharacter& ch = chars[size_t(q)];
        if (!std::isfinite(phi[size_t(q)])) {
          out[i] = 0.0f;
          continue;
        }
        const float fx = ch.fx, fz = ch.fz;
        const glm::vec2 pi(ch.x, ch.z);
        const nav::PairSums& pairs = sums[size_t(q)];
        float rate = 0.0f;
        if (terms.goal && std::isfinite(in.goal_heading[i])) {
          const float g = in.goal_gain.empty() ? p.goal_gain : in.goal_gain[i];
          rate += g * goal_sin[size_t(q)];
        }
        float predicted = 0.0f;
        if (terms.predict) {
          if (ch.predict) predict_held_[i] = pairs.predict;  // only this character's entry: two-phase
          predicted = predict_held_[i];
        }
        rate += p.avoid_gain * pairs.avoid + p.predict_gain * predicted;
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
          speed_factor[i] = slow ? std::clamp(pairs.front, 0.0f, 1.0f) : 1.0f;
        }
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
