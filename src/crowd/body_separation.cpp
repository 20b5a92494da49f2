#include "crowd/body_separation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace crowdsynth {
namespace {

bool finite(glm::vec2 p) { return std::isfinite(p.x) && std::isfinite(p.y); }

// Closest point of segment ab to p.
glm::vec2 closest_on_segment(glm::vec2 p, glm::vec2 a, glm::vec2 b) {
  const glm::vec2 ab = b - a;
  const float len2 = glm::dot(ab, ab);
  const float t = len2 > 0.0f ? std::clamp(glm::dot(p - a, ab) / len2, 0.0f, 1.0f) : 0.0f;
  return a + t * ab;
}

// Unit vector from `from` to `to`; for coincident points a fixed direction chosen by the pair's
// indices (lower index pushed to -x), so the result is deterministic.
glm::vec2 direction(glm::vec2 from, glm::vec2 to, float dist) {
  if (dist > 1e-7f) return (to - from) / dist;
  return glm::vec2(1.0f, 0.0f);
}

// Relaxation of the averaged Jacobi step: a character with one contact moves by exactly its share
// (so a lone overlapping pair lands at touching plus the tolerance: pushing it farther apart would
// be foot slip, the anchor moves with the root); one with several by kRelax x their mean. The mean
// alone is stable but slow in a pile (its pushes from opposite sides cancel); Macklin et al. 2014
// over-relax the averaged step by 1 to 2. Measured on random piles of mixed sizes
// (tests/crowd/body_separation_test.cpp): with 1.0 a pile covering 45 % of the ground still
// overlapped after 100 iterations; with 1.8 piles covering 30, 45 and 55 % separate in 50, 90 and
// 125 iterations. A walking crowd's step needs a few.
constexpr float kRelax = 1.8f;

// Over-relaxation of the Gauss-Seidel sweeps (SeparationParams::jacobi_iterations). A compressed
// 40 x 40 lattice of 0.295 m bodies, spacing 0.57 / 0.55 / 0.50 m, on a fixed candidate list:
// 602 / 1150 / 1001 sweeps at 1.0, 323 / 803 / 482 at 1.3, 199 / 313 / 20 at 1.6. The averaged
// Jacobi step still overlaps by 0.5 / 1.2 / 58 cm after 2,000 iterations. Through this class
// (after 50 Jacobi steps, candidate rounds included) spacings 0.56 / 0.55 / 0.54 m take 300 /
// 770 / 1442 iterations (tests/crowd/body_separation_test.cpp).
constexpr float kSweepRelax = 1.6f;

}  // namespace

BodySeparation::BodySeparation(SeparationParams params) : params_(params), grid_(1.0f) {
  if (!(params.tolerance > 0.0f) || !std::isfinite(params.tolerance))
    throw std::invalid_argument("separation: tolerance must be > 0");
  if (!(params.margin > 0.0f) || !std::isfinite(params.margin)) throw std::invalid_argument("separation: margin must be > 0");
  if (params.max_iterations < 1) throw std::invalid_argument("separation: max_iterations must be >= 1");
  if (params.jacobi_iterations < 1) throw std::invalid_argument("separation: jacobi_iterations must be >= 1");
}

void BodySeparation::set_obstacles(std::vector<CircleObstacle> circles, std::vector<SegmentObstacle> segments) {
  circles_ = std::move(circles);
  segments_ = std::move(segments);
  built_ = false;
}

bool BodySeparation::stale(std::span<const glm::vec2> position, std::span<const float> radius) const {
  if (!built_ || built_at_.size() != position.size() || !std::equal(radius.begin(), radius.end(), built_radius_.begin()))
    return true;
  const float limit2 = 0.25f * params_.margin * params_.margin;
  for (size_t c = 0; c < position.size(); ++c) {
    const bool now = finite(position[c]), then = finite(built_at_[c]);
    if (now != then) return true;
    if (!now) continue;
    const glm::vec2 d = position[c] - built_at_[c];
    if (glm::dot(d, d) > limit2) return true;
  }
  return false;
}

SeparationStats BodySeparation::separate(std::span<glm::vec2> position, std::span<const float> radius) {
  SeparationStats st;
  const size_t n = position.size();
  if (radius.size() != n) throw std::invalid_argument("separation: one radius per character");
  if (n == 0) return st;
  float r_max = 0.0f;
  for (float r : radius) r_max = std::max(r_max, r);
  delta_.assign(n, glm::vec2(0.0f));
  contacts_.assign(n, 0);
  moved_.assign(n, glm::vec2(0.0f));
  // Rounds: iterations on the candidates until none overlaps. A pair that is no candidate was
  // more than `margin` beyond touching when the list was built, so while nobody has moved more
  // than margin / 2 since it cannot touch: done. Otherwise the candidates are found again.
  // A round that goes on has moved someone, so it spent at least one iteration: the rounds end
  // within the iteration budget. When the budget runs out with the list stale, the list is found
  // once more and the overlaps measured (no iteration), so `residual` is true of every pair.
  int budget = params_.max_iterations;
  bool rebuild = stale(position, radius);
  for (int round = 0;; ++round) {
    if (rebuild) {
      find_candidates(position, radius, r_max);
      built_at_.assign(position.begin(), position.end());
      built_radius_.assign(radius.begin(), radius.end());
      built_ = true;
      ++st.rebuilds;
    }
    if (round == 0) st.pairs = int64_t(pair_a_.size());
    if (pair_a_.empty() && near_c_.empty()) break;
    iterate(position, radius, st, budget);
    rebuild = stale(position, radius);
    if (!rebuild && (st.residual <= 0.0f || budget == 0)) break;
  }
  for (size_t c = 0; c < n; ++c) st.moved += moved_[c].x != 0.0f || moved_[c].y != 0.0f;
  return st;
}

void BodySeparation::find_candidates(std::span<const glm::vec2> position, std::span<const float> radius, float r_max) {
  // Cells of the largest contact distance plus the margin: a pair's partner is in the 3 x 3 cells
  // around it.
  const float reach = 2.0f * r_max + params_.margin;
  if (grid_.cell_size() != reach) grid_ = SpatialGrid(reach);
  grid_.build(position);
  const std::span<const int32_t> order = grid_.order();
  // Candidate pairs, in grid order of their first character.
  pair_a_.clear();
  pair_b_.clear();
  for (const int32_t ia : order) {
    const size_t i = size_t(ia);
    const glm::vec2 p = position[i];
    grid_.for_each_row(p, reach, [&](int32_t b, int32_t e) {
      for (int32_t k = b; k < e; ++k) {
        const int32_t j = order[size_t(k)];
        if (j <= ia) continue;
        const glm::vec2 d = position[size_t(j)] - p;
        const float cut = radius[i] + radius[size_t(j)] + params_.margin;
        if (glm::dot(d, d) < cut * cut) {
          pair_a_.push_back(ia);
          pair_b_.push_back(j);
        }
      }
    });
  }
  // Candidate (character, obstacle) pairs: characters in the box around each obstacle.
  near_c_.clear();
  near_o_.clear();
  const auto near_box = [&](glm::vec2 center, float half, int32_t o, auto&& close) {
    grid_.for_each_row(center, half, [&](int32_t b, int32_t e) {
      for (int32_t k = b; k < e; ++k) {
        const int32_t c = order[size_t(k)];
        if (close(position[size_t(c)], radius[size_t(c)])) {
          near_c_.push_back(c);
          near_o_.push_back(o);
        }
      }
    });
  };
  for (size_t o = 0; o < circles_.size(); ++o) {
    const CircleObstacle& ob = circles_[o];
    near_box(ob.center, ob.radius + r_max + params_.margin, int32_t(o), [&](glm::vec2 p, float r) {
      const glm::vec2 d = p - ob.center;
      const float cut = ob.radius + r + params_.margin;
      return glm::dot(d, d) < cut * cut;
    });
  }
  for (size_t s = 0; s < segments_.size(); ++s) {
    const SegmentObstacle& sg = segments_[s];
    const glm::vec2 mid = 0.5f * (sg.a + sg.b);
    near_box(mid, 0.5f * glm::length(sg.b - sg.a) + r_max + params_.margin, int32_t(circles_.size() + s),
             [&](glm::vec2 p, float r) {
               const glm::vec2 d = p - closest_on_segment(p, sg.a, sg.b);
               const float cut = r + params_.margin;
               return glm::dot(d, d) < cut * cut;
             });
  }
}

BodySeparation::PairContact BodySeparation::pair_contact(std::span<const glm::vec2> position,
                                                        std::span<const float> radius, size_t k) const {
  PairContact pc;
  pc.a = size_t(pair_a_[k]);
  pc.b = size_t(pair_b_[k]);
  if (!finite(position[pc.a]) || !finite(position[pc.b])) return pc;
  const glm::vec2 d = position[pc.b] - position[pc.a];
  const float want = radius[pc.a] + radius[pc.b] + params_.tolerance;
  const float d2 = glm::dot(d, d);
  if (d2 >= want * want) return pc;
  const float dist = std::sqrt(d2);
  pc.touching = true;
  pc.overlap = want - dist;
  pc.u = direction(position[pc.a], position[pc.b], dist);
  return pc;
}

// Every candidate (character, obstacle) contact at `position`, in candidate order: f(c, push),
// push the move that takes c out of the obstacle; returns the largest overlap beyond the
// tolerance. `position` is read afresh for each contact (the sweep moves it from f).
template <typename F>
float BodySeparation::for_each_obstacle_contact(std::span<const glm::vec2> position, std::span<const float> radius,
                                                F&& f) const {
  float worst = 0.0f;
  for (size_t k = 0; k < near_c_.size(); ++k) {
    const size_t c = size_t(near_c_[k]);
    if (!finite(position[c])) continue;
    const ObstacleContact oc = obstacle_contact(position[c], radius[c], size_t(near_o_[k]));
    if (oc.overlap <= 0.0f) continue;
    worst = std::max(worst, oc.overlap - params_.tolerance);
    f(c, oc.overlap * oc.push);
  }
  return worst;
}

float BodySeparation::gather(std::span<const glm::vec2> position, std::span<const float> radius) {
  const float tol = params_.tolerance;
  float worst = 0.0f;
  for (size_t k = 0; k < pair_a_.size(); ++k) {
    const PairContact pc = pair_contact(position, radius, k);
    if (!pc.touching) continue;
    worst = std::max(worst, pc.overlap - tol);
    delta_[pc.a] -= 0.5f * pc.overlap * pc.u;
    delta_[pc.b] += 0.5f * pc.overlap * pc.u;
    ++contacts_[pc.a];
    ++contacts_[pc.b];
  }
  return std::max(worst, for_each_obstacle_contact(position, radius, [&](size_t c, glm::vec2 push) {
                    delta_[c] += push;
                    ++contacts_[c];
                  }));
}

float BodySeparation::sweep(std::span<glm::vec2> position, std::span<const float> radius) {
  const float tol = params_.tolerance;
  float worst = 0.0f;
  const auto move = [&](size_t c, glm::vec2 step) {
    position[c] += step;
    moved_[c] += step;
  };
  for (size_t k = 0; k < pair_a_.size(); ++k) {
    const PairContact pc = pair_contact(position, radius, k);
    if (!pc.touching) continue;
    worst = std::max(worst, pc.overlap - tol);
    move(pc.a, -0.5f * kSweepRelax * pc.overlap * pc.u);
    move(pc.b, 0.5f * kSweepRelax * pc.overlap * pc.u);
  }
  // Obstacles last and unrelaxed: a character ends the sweep out of every obstacle it touched.
  return std::max(worst, for_each_obstacle_contact(position, radius, move));
}

BodySeparation::ObstacleContact BodySeparation::obstacle_contact(glm::vec2 p, float r, size_t o) const {
  glm::vec2 from;
  float want;
  if (o < circles_.size()) {
    from = circles_[o].center;
    want = circles_[o].radius + r + params_.tolerance;
  } else {
    const SegmentObstacle& sg = segments_[o - circles_.size()];
    from = closest_on_segment(p, sg.a, sg.b);
    want = r + params_.tolerance;
  }
  const glm::vec2 d = p - from;
  const float d2 = glm::dot(d, d);
  if (d2 >= want * want) return {};
  const float dist = std::sqrt(d2);
  return {want - dist, direction(from, p, dist)};
}

void BodySeparation::iterate(std::span<glm::vec2> position, std::span<const float> radius, SeparationStats& st,
                              int& budget) {
  // Every contact is pushed to tolerance beyond touching, and the iterations stop when no pair
  // (and no character and obstacle) overlaps at all. The first jacobi_iterations of the call are
  // averaged Jacobi steps, the rest Gauss-Seidel sweeps (SeparationParams).
  const size_t n = position.size();
  for (;;) {
    float worst;
    if (st.iterations < params_.jacobi_iterations) {
      worst = gather(position, radius);
    } else {
      if (budget == 0) {
        worst = gather(position, radius);  // measure only
      } else {
        worst = sweep(position, radius);
        if (st.iterations == 0) st.max_overlap = std::max(0.0f, worst);
        if (worst <= 0.0f) {  // the sweep found nothing to move
          st.residual = 0.0f;
          break;
        }
        ++st.iterations;
        --budget;
        continue;
      }
    }
    if (st.iterations == 0) st.max_overlap = std::max(0.0f, worst);
    st.residual = std::max(0.0f, worst);
    if (worst <= 0.0f || budget == 0) break;
    ++st.iterations;
    --budget;
    // Each character moves by the mean of its contributions (a character pressed from both sides
    // is not thrown by their sum), over-relaxed where it has several.
    for (size_t c = 0; c < n; ++c) {
      if (contacts_[c] == 0) continue;
      const glm::vec2 step = (contacts_[c] > 1 ? kRelax : 1.0f) * delta_[c] / float(contacts_[c]);
      position[c] += step;
      moved_[c] += step;
      delta_[c] = glm::vec2(0.0f);
      contacts_[c] = 0;
    }
  }
  // Contributions gathered by the last (measuring) pass are not applied.
  std::fill(delta_.begin(), delta_.end(), glm::vec2(0.0f));
  std::fill(contacts_.begin(), contacts_.end(), 0);
}

}  // namespace crowdsynth
