// Van der Pol oscillator network (CPU reference): the limit cycle against theory, RK4 order,
// frame-rate and character-order independence, synchronization above the contraction bound and
// its absence for detuned, weakly coupled crowds, and lambda_2 of graphs with closed forms.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <limits>
#include <numeric>
#include <random>
#include <stdexcept>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "anim/oscillator_network.h"

namespace crowdsynth {
namespace {

constexpr double kPi = std::numbers::pi;

double wrap(double a) {
  return std::remainder(a, 2.0 * kPi);
}

CouplingGraph ring(int n) {
  std::vector<std::pair<int, int>> e;
  for (int i = 0; i < n; ++i) e.emplace_back(i, (i + 1) % n);
  return coupling_graph_from_edges(n, e);
}
CouplingGraph path(int n) {
  std::vector<std::pair<int, int>> e;
  for (int i = 0; i + 1 < n; ++i) e.emplace_back(i, i + 1);
  return coupling_graph_from_edges(n, e);
}
CouplingGraph complete(int n, float w = 1.0f) {
  std::vector<std::pair<int, int>> e;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) e.emplace_back(i, j);
  const std::vector<float> weights(e.size(), w);
  return coupling_graph_from_edges(n, e, weights);
}
CouplingGraph star(int n) {
  std::vector<std::pair<int, int>> e;
  for (int i = 1; i < n; ++i) e.emplace_back(0, i);
  return coupling_graph_from_edges(n, e);
}

// Uniform random state in |y| <= 4 sqrt(k), |y'/w0| <= 4 sqrt(k) (twice the cycle amplitude).
template <typename T>
void randomize(OscillatorState<T>& s, const OscillatorParams& p, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-4.0 * std::sqrt(p.k), 4.0 * std::sqrt(p.k));
  for (int c = 0; c < s.characters; ++c)
    for (int j = 0; j < s.sources; ++j) {
      s.y[c * s.sources + j] = static_cast<T>(u(rng));
      s.ydot[c * s.sources + j] = static_cast<T>(u(rng) * s.w0[c]);
    }
}

template <typename T>
void run(OscillatorState<T>& s, const OscillatorParams& p, const CouplingGraph* g, double seconds) {
  OscillatorWorkspace<T> ws(s.characters, s.sources);
  validate_oscillator_network(s, p, g, ws);
  const int steps = static_cast<int>(std::lround(seconds / p.dt));
  for (int i = 0; i < steps; ++i) oscillator_step(s, p, g, ws);
}

double max_phase_difference(const OscillatorState<double>& s, bool across_characters) {
  double worst = 0.0;
  const int S = s.sources;
  for (int c = 0; c < s.characters; ++c)
    for (int j = 0; j < S; ++j) {
      const int ref = across_characters ? j : c * S;  // character 0's source j, or source 0 of c
      const int ref_c = across_characters ? 0 : c;
      const double d = oscillator_phase(s.y[c * S + j], s.ydot[c * S + j], s.w0[c]) -
                       oscillator_phase(s.y[ref], s.ydot[ref], s.w0[ref_c]);
      worst = std::max(worst, std::abs(wrap(d)));
    }
  return worst;
}

struct Cycle {
  double period = 0, peak = 0;
};
// Period from upward zero crossings of y_0 (linear interpolation) and peak |y_0| over `cycles`.
Cycle measure_cycle(OscillatorState<double>& s, const OscillatorParams& p, int cycles) {
  OscillatorWorkspace<double> ws(s.characters, s.sources);
  Cycle m;
  double first = -1, last = -1, prev = s.y[0], t = 0;
  int crossings = 0;
  while (crossings <= cycles) {
    oscillator_step(s, p, nullptr, ws);
    t += p.dt;
    m.peak = std::max(m.peak, std::abs(s.y[0]));
    if (prev < 0 && s.y[0] >= 0) {
      const double tc = t - p.dt * s.y[0] / (s.y[0] - prev);
      if (first < 0) first = tc;
      last = tc;
      ++crossings;
    }
    prev = s.y[0];
  }
  m.period = (last - first) / cycles;
  return m;
}

// Small lambda (eps = lambda k / w0 = 0.016): amplitude 2 sqrt(k), period 2 pi / w0. The
// corrections are O(eps^2) (Lindstedt: T = (2 pi / w0)(1 + eps^2 / 16), here 1.6e-5, peak
// +O(eps^2)); measured: peak / 2 sqrt(k) = 0.99998 (k = 1) and 1.00000 (k = 0.25), period ratio
// 1.0000158 and 1.0000010, equal to the Lindstedt values to 7 digits.
TEST(OscillatorNetwork, LimitCycleMatchesTheoryForSmallLambda) {
  for (double k : {1.0, 0.25}) {
    OscillatorParams p;
    p.lambda = 0.1;
    p.k = k;
    p.w0 = 2 * kPi;
    p.alpha = 0;
    p.dt = 1.0 / 200.0;
    OscillatorState<double> s(1, 1, p.w0);
    s.y[0] = 2 * std::sqrt(k);
    run(s, p, nullptr, 60.0);  // 6 relaxation times 1 / (lambda k) for k = 1
    const Cycle c = measure_cycle(s, p, 10);
    const double eps = p.lambda * k / p.w0;
    EXPECT_NEAR(c.peak / (2 * std::sqrt(k)), 1.0, 1e-3) << "k = " << k;
    EXPECT_NEAR(c.period / (2 * kPi / p.w0), 1.0, 5e-3) << "k = " << k;  // period ~ 2 pi / w0 within 0.5 %
    EXPECT_NEAR(c.period / (2 * kPi / p.w0), 1 + eps * eps / 16, 1e-6) << "k = " << k;
    // Along the near-sinusoidal cycle the amplitude estimate stays within O(eps) of 2 sqrt(k).
    EXPECT_NEAR(oscillator_amplitude(s.y[0], s.ydot[0], p.w0) / (2 * std::sqrt(k)), 1.0, 0.02);
  }
}

// At the defaults (eps = 0.33) the period follows the second-order Lindstedt correction (+0.70 %;
// measured 1.00696 against 1.00698) and the peak stays ~2 sqrt(k) (measured 2.0011).
TEST(OscillatorNetwork, DefaultCycleFollowsLindstedtCorrection) {
  const OscillatorParams p;
  for (double f : {0.7, 1.0, 1.3}) {
    OscillatorState<double> s(1, 3, p.w0 * f);
    for (int j = 0; j < 3; ++j) s.y[j] = 2 * std::sqrt(p.k);
    run(s, p, nullptr, 20.0);
    const Cycle c = measure_cycle(s, p, 10);
    const double eps = p.lambda * p.k / s.w0[0];
    EXPECT_NEAR(c.period / (2 * kPi / s.w0[0]), 1 + eps * eps / 16, 2e-4) << "f = " << f;
    EXPECT_NEAR(c.peak, 2 * std::sqrt(p.k), 0.01) << "f = " << f;
  }
}

// Classic RK4 is fourth order: halving dt divides the error at t = 2 s by ~16, coupling terms
// included. Measured against dt = 1/7680 s: ratios 17.9, 16.9, 16.4 for dt = 1/60 -> 1/120 ->
// 1/240 -> 1/480 s (21 from 1/30 s, not yet asymptotic); error 3.8e-6 at the default 1/120 s.
TEST(OscillatorNetwork, Rk4IsFourthOrder) {
  OscillatorParams p;
  p.beta = 1.0;
  const CouplingGraph g = ring(3);
  OscillatorState<double> start(3, 3, p.w0);
  start.w0 = {p.w0, 1.1 * p.w0, 0.9 * p.w0};
  randomize(start, p, 11);
  auto solve = [&](double dt) {
    OscillatorParams q = p;
    q.dt = dt;
    OscillatorState<double> s = start;
    run(s, q, &g, 2.0);
    return s;
  };
  const OscillatorState<double> ref = solve(1.0 / 7680.0);
  std::vector<double> errors;
  for (double dt : {1.0 / 60, 1.0 / 120, 1.0 / 240, 1.0 / 480}) {
    const OscillatorState<double> s = solve(dt);
    double e = 0;
    for (int i = 0; i < s.size(); ++i) {
      e = std::max(e, std::abs(s.y[i] - ref.y[i]));
      e = std::max(e, std::abs(s.ydot[i] - ref.ydot[i]) / p.w0);
    }
    errors.push_back(e);
  }
  for (size_t i = 1; i < errors.size(); ++i) {
    const double ratio = errors[i - 1] / errors[i];
    EXPECT_GT(ratio, 15.0) << "dt index " << i;
    EXPECT_LT(ratio, 19.5) << "dt index " << i;
  }
  EXPECT_LT(errors[1], 1e-5);  // the default dt
}

// 1 s as 30, 60 or 7 uneven frames runs the same 120 substeps and gives the same bits.
TEST(OscillatorNetwork, AdvanceIsFrameRateIndependent) {
  OscillatorParams p;
  p.beta = 0.7;
  const CouplingGraph g = ring(5);
  OscillatorState<float> start(5, 3, p.w0);
  for (int c = 0; c < 5; ++c) start.w0[c] = static_cast<float>(p.w0 * (1 + 0.03 * c));
  randomize(start, p, 3);
  auto advance = [&](const std::vector<double>& frames) {
    OscillatorState<float> s = start;
    OscillatorWorkspace<float> ws(5, 3);
    validate_oscillator_network(s, p, &g, ws);
    int substeps = 0;
    for (double f : frames) substeps += oscillator_advance(s, p, &g, ws, f);
    EXPECT_EQ(substeps, 120);
    EXPECT_EQ(s.substeps, 120);
    EXPECT_LT(s.pending_s, 1e-9);
    return s;
  };
  const OscillatorState<float> a = advance(std::vector<double>(30, 1.0 / 30));
  const OscillatorState<float> b = advance(std::vector<double>(60, 1.0 / 60));
  const OscillatorState<float> c = advance({0.1, 0.25, 0.05, 0.2, 0.15, 0.125, 0.125});
  for (const OscillatorState<float>* s : {&b, &c}) {
    EXPECT_EQ(std::memcmp(a.y.data(), s->y.data(), a.y.size() * sizeof(float)), 0);
    EXPECT_EQ(std::memcmp(a.ydot.data(), s->ydot.data(), a.ydot.size() * sizeof(float)), 0);
  }
  // A frame shorter than a substep runs nothing and keeps the time for the next frame.
  OscillatorState<float> s = start;
  OscillatorWorkspace<float> ws(5, 3);
  EXPECT_EQ(oscillator_advance(s, p, &g, ws, 0.003), 0);
  EXPECT_EQ(oscillator_advance(s, p, &g, ws, 0.003), 0);
  EXPECT_EQ(oscillator_advance(s, p, &g, ws, 0.003), 1);
  EXPECT_NEAR(s.pending_s, 0.009 - 1.0 / 120, 1e-12);
}

// Permuting the characters (graph rows and neighbour ids, each row's order kept) permutes the
// result bitwise: the step is two-phase.
TEST(OscillatorNetwork, ResultDoesNotDependOnCharacterOrder) {
  const int N = 12, S = 3;
  OscillatorParams p;
  p.beta = 0.9;
  std::mt19937_64 rng(21);
  std::vector<std::pair<int, int>> edges;
  std::vector<float> weights;
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < N; ++i)
    for (int j = i + 1; j < N; ++j)
      if (u(rng) < 0.35)
        edges.emplace_back(i, j), weights.push_back(static_cast<float>(0.5 + u(rng)));
  const CouplingGraph g = coupling_graph_from_edges(N, edges, weights);
  OscillatorState<float> s(N, S, p.w0);
  for (int c = 0; c < N; ++c) s.w0[c] = static_cast<float>(p.w0 * (0.9 + 0.2 * u(rng)));
  randomize(s, p, 5);

  std::vector<int> perm(N);  // new index of old character c
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<int> old_of(N);
  for (int c = 0; c < N; ++c) old_of[perm[c]] = c;
  CouplingGraph pg;
  pg.offsets.assign(N + 1, 0);
  for (int nc = 0; nc < N; ++nc) {
    const int c = old_of[nc];
    for (int32_t e = g.offsets[c]; e < g.offsets[c + 1]; ++e) {
      pg.neighbours.push_back(perm[g.neighbours[e]]);
      pg.weights.push_back(g.weights[e]);
    }
    pg.offsets[nc + 1] = static_cast<int32_t>(pg.neighbours.size());
  }
  OscillatorState<float> ps(N, S, p.w0);
  for (int c = 0; c < N; ++c) {
    ps.w0[perm[c]] = s.w0[c];
    for (int j = 0; j < S; ++j) {
      ps.y[perm[c] * S + j] = s.y[c * S + j];
      ps.ydot[perm[c] * S + j] = s.ydot[c * S + j];
    }
  }
  run(s, p, &g, 1.0);
  run(ps, p, &pg, 1.0);
  for (int c = 0; c < N; ++c)
    for (int j = 0; j < S; ++j) {
      EXPECT_EQ(std::memcmp(&s.y[c * S + j], &ps.y[perm[c] * S + j], sizeof(float)), 0);
      EXPECT_EQ(std::memcmp(&s.ydot[c * S + j], &ps.ydot[perm[c] * S + j], sizeof(float)), 0);
    }
}

// 16 characters on a ring, beta = 2 x the bound (margin +2): from random states every source's
// order parameter exceeds 0.99 from ~5 s on (measured: 0.77 at 4 s, > 0.9994 from 5 s); the
// largest phase difference then decays like exp(-0.25 t) (1e-2 at 13 s, 5e-5 at 30 s, 1.2e-6 at
// 40 s): the slowest transverse mode is overdamped, rate ~ w0^2 / (beta lambda_max) = 0.34/s.
TEST(OscillatorNetwork, IdenticalCrowdSynchronizesAboveTheBound) {
  const int N = 16;
  const CouplingGraph g = ring(N);
  const double l2 = algebraic_connectivity(g).lambda2;
  OscillatorParams p;
  p.beta = 2.0 * p.lambda * p.k / l2;
  ASSERT_GT(between_character_margin(p, l2), 1.9);
  ASSERT_LT(p.dt, 0.5 * stable_substep_bound(p, 3, &g));
  OscillatorState<double> s(N, 3, p.w0);
  randomize(s, p, 17);
  EXPECT_LT(order_parameter(s, 0), 0.5);
  run(s, p, &g, 10.0);
  for (int j = 0; j < 3; ++j) EXPECT_GT(order_parameter(s, j), 0.99) << "source " << j;
  run(s, p, &g, 30.0);
  EXPECT_LT(max_phase_difference(s, true), 1e-5);
  EXPECT_LT(max_phase_difference(s, false), 1e-5);  // alpha is above its bound too
  EXPECT_NEAR(oscillator_amplitude(s.y[0], s.ydot[0], p.w0), 2.0, 0.25);
}

// Below the bound a ring of identical characters has a second attractor: the twisted state
// (phases wind once around the ring, r = 0) persists at 0.1 x the bound (measured r < 1e-3 for
// 60 s); above the bound it is not a solution that survives (contraction: a single attractor):
// from 1e-3 off the twisted state r passes 0.83 at 4 s and 0.99 by 6 s at 2 x the bound.
TEST(OscillatorNetwork, TwistedStateSurvivesOnlyBelowTheBound) {
  const int N = 16;
  const CouplingGraph g = ring(N);
  const double l2 = algebraic_connectivity(g).lambda2;
  for (double factor : {0.1, 2.0}) {
    OscillatorParams p;
    p.beta = factor * p.lambda * p.k / l2;
    OscillatorState<double> s(N, 3, p.w0);
    for (int c = 0; c < N; ++c)
      for (int j = 0; j < 3; ++j) {
        s.y[c * 3 + j] = 2 * std::cos(2 * kPi * c / N);
        s.ydot[c * 3 + j] = -2 * p.w0 * std::sin(2 * kPi * c / N);
      }
    s.y[0] += 1e-3;
    run(s, p, &g, factor < 1 ? 60.0 : 15.0);
    if (factor < 1) {
      EXPECT_LT(order_parameter(s, 0), 0.01);
    } else {
      EXPECT_GT(order_parameter(s, 0), 0.99);
    }
  }
}

// Characters with w0 spread by +-10 % and beta = 0.01 x the bound keep drifting (measured over
// 30-60 s: mean r 0.22, max 0.45); the same crowd with beta = 2 x the bound locks (r >= 0.998).
TEST(OscillatorNetwork, DetunedCrowdDoesNotSynchronizeWellBelowTheBound) {
  const int N = 16;
  const CouplingGraph g = ring(N);
  const double l2 = algebraic_connectivity(g).lambda2;
  for (double factor : {0.01, 2.0}) {
    OscillatorParams p;
    p.beta = factor * p.lambda * p.k / l2;
    OscillatorState<double> s(N, 3, p.w0);
    std::mt19937_64 rng(8);
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    for (int c = 0; c < N; ++c) s.w0[c] = p.w0 * (1 + u(rng));
    randomize(s, p, 23);
    run(s, p, &g, 30.0);
    OscillatorWorkspace<double> ws(N, 3);
    double sum = 0, max_r = 0, min_r = 1;
    int n = 0;
    for (int i = 0; i < static_cast<int>(30.0 / p.dt); ++i) {
      oscillator_step(s, p, &g, ws);
      if (i % 12 != 0) continue;
      const double r = order_parameter(s, 0);
      sum += r, ++n, max_r = std::max(max_r, r), min_r = std::min(min_r, r);
    }
    if (factor < 1) {
      EXPECT_LT(sum / n, 0.5) << "mean r";
      EXPECT_LT(max_r, 0.8);
    } else {
      EXPECT_GT(min_r, 0.99);
    }
  }
}

// alpha = 2 x its bound (alpha S = 2 lambda k) locks the 3 sources of one character (phase
// differences < 1e-6 rad after 20 s; measured: within 1 degree from 3.3 s, 2e-16 at 20 s); with
// alpha = 0 the initial phase differences persist (identical uncoupled oscillators are
// phase-neutral).
TEST(OscillatorNetwork, WithinCharacterCouplingLocksSources) {
  for (double factor : {2.0, 0.0}) {
    OscillatorParams p;
    p.alpha = factor * p.lambda * p.k / 3;
    EXPECT_EQ(within_character_margin(p, 3) > 0, factor > 1);
    OscillatorState<double> s(1, 3, p.w0);
    randomize(s, p, 31);
    const double before = max_phase_difference(s, false);
    ASSERT_GT(before, 0.3);
    run(s, p, nullptr, 20.0);
    if (factor > 0) {
      EXPECT_LT(max_phase_difference(s, false), 1e-6);
    } else {
      EXPECT_GT(max_phase_difference(s, false), 0.1);
    }
  }
}

TEST(OscillatorNetwork, AlgebraicConnectivityMatchesClosedForms) {
  for (int n : {2, 3, 5, 17, 100, 400}) {
    const double tol = 1e-9 * n;
    const AlgebraicConnectivity pa = algebraic_connectivity(path(n));
    EXPECT_NEAR(pa.lambda2, 2 * (1 - std::cos(kPi / n)), tol) << "path " << n;
    EXPECT_NEAR(pa.lambda_max, 2 * (1 + std::cos(kPi / n)), tol) << "path " << n;
    EXPECT_TRUE(pa.exact);
    EXPECT_LT(pa.residual, 1e-6);
    const AlgebraicConnectivity k = algebraic_connectivity(complete(n));
    EXPECT_NEAR(k.lambda2, n, tol) << "complete " << n;
    EXPECT_NEAR(algebraic_connectivity(complete(n, 0.5f)).lambda2, 0.5 * n, tol);
    if (n >= 3) {
      const AlgebraicConnectivity r = algebraic_connectivity(ring(n));
      EXPECT_NEAR(r.lambda2, 2 * (1 - std::cos(2 * kPi / n)), tol) << "ring " << n;
      const AlgebraicConnectivity st = algebraic_connectivity(star(n));
      EXPECT_NEAR(st.lambda2, 1.0, tol) << "star " << n;
      EXPECT_NEAR(st.lambda_max, n, tol) << "star " << n;
    }
  }
  // Two components: 0. A ring listed in one direction only: the symmetric part has weight 1/2.
  std::vector<std::pair<int, int>> two = {{0, 1}, {1, 2}, {3, 4}};
  EXPECT_NEAR(algebraic_connectivity(coupling_graph_from_edges(5, two)).lambda2, 0.0, 1e-12);
  CouplingGraph directed;
  for (int i = 0; i < 8; ++i)
    directed.neighbours.push_back((i + 1) % 8), directed.offsets.push_back(i + 1);
  EXPECT_NEAR(algebraic_connectivity(directed).lambda2, 1 - std::cos(2 * kPi / 8), 1e-12);
  // A large ring with few iterations is not exact: an upper bound with a residual to say so.
  const AlgebraicConnectivity coarse = algebraic_connectivity(ring(2000), 50);
  EXPECT_FALSE(coarse.exact);
  EXPECT_GE(coarse.lambda2, 2 * (1 - std::cos(2 * kPi / 2000)));
  EXPECT_GT(coarse.residual, 0.0);
  EXPECT_EQ(algebraic_connectivity(CouplingGraph{}).lambda2, 0.0);
}

// The step goes unstable just above stable_substep_bound when the coupling dominates the
// stiffness (ring, beta lambda_max = 4000/s), and stays bounded just below it.
TEST(OscillatorNetwork, StableSubstepBoundIsTightForStiffCoupling) {
  const CouplingGraph g = ring(16);
  for (double factor : {0.95, 1.1}) {
    OscillatorParams p;
    p.beta = 1000.0;
    p.dt = factor * stable_substep_bound(p, 3, &g);
    OscillatorState<double> s(16, 3, p.w0);
    randomize(s, p, 41);
    run(s, p, &g, 1.0);
    double peak = 0;
    for (double y : s.y) peak = std::isfinite(y) ? std::max(peak, std::abs(y)) : 1e300;
    if (factor < 1) {
      EXPECT_LT(peak, 10.0);
    } else {
      EXPECT_GT(peak, 1e6);
    }
  }
}

TEST(OscillatorNetwork, PhaseAmplitudeAndOrderParameter) {
  const double w = 5.0, A = 1.7;
  for (double t : {0.0, 0.1, 0.3, 0.55, 1.0}) {
    const double y = A * std::cos(w * t), yd = -A * w * std::sin(w * t);
    EXPECT_NEAR(wrap(oscillator_phase(y, yd, w) - w * t), 0.0, 1e-12);
    EXPECT_NEAR(oscillator_amplitude(y, yd, w), A, 1e-12);
  }
  OscillatorState<double> s(4, 1, w);
  s.y = {1, 2, 0.5, 3};  // all at phase 0
  EXPECT_NEAR(order_parameter(s, 0), 1.0, 1e-15);
  s.y = {1, -1, 2, -2};  // two pairs in anti-phase
  EXPECT_NEAR(order_parameter(s, 0), 0.0, 1e-15);
  s.y = {1, 0, -1, 0};
  s.ydot = {0, -w, 0, w};  // phases 0, pi/2, pi, -pi/2
  EXPECT_NEAR(order_parameter(s, 0), 0.0, 1e-15);
}

TEST(OscillatorNetwork, ContractionMargins) {
  const OscillatorParams p;
  EXPECT_DOUBLE_EQ(within_character_margin(p, 3), 1.5 * 3 - 2.0);
  EXPECT_DOUBLE_EQ(within_character_margin(p, 1), -2.0);
  EXPECT_DOUBLE_EQ(between_character_margin(p, 0.5), 1.0 * 0.5 - 2.0);
  EXPECT_DOUBLE_EQ(contraction_margin(4.0, 1.0, p), 2.0);
}

TEST(OscillatorNetwork, ValidationRejectsBadInputs) {
  const OscillatorParams good;
  OscillatorState<float> s(3, 2, good.w0);
  OscillatorWorkspace<float> ws(3, 2);
  const CouplingGraph g = ring(3);
  EXPECT_NO_THROW(validate_oscillator_network(s, good, &g, ws));
  EXPECT_NO_THROW(validate_oscillator_network(s, good, nullptr, ws));
  auto bad_params = [&](auto mutate) {
    OscillatorParams p = good;
    mutate(p);
    EXPECT_THROW(validate_oscillator_network(s, p, &g, ws), std::invalid_argument);
  };
  bad_params([](OscillatorParams& p) { p.k = 0; });
  bad_params([](OscillatorParams& p) { p.lambda = -1; });
  bad_params([](OscillatorParams& p) { p.dt = 0; });
  bad_params([](OscillatorParams& p) { p.beta = NAN; });
  const CouplingGraph g4 = ring(4);
  EXPECT_THROW(validate_oscillator_network(s, good, &g4, ws), std::invalid_argument);
  OscillatorWorkspace<float> ws_other(3, 3);
  EXPECT_THROW(validate_oscillator_network(s, good, &g, ws_other), std::invalid_argument);
  CouplingGraph broken = g;
  broken.neighbours[0] = 7;
  EXPECT_THROW(validate_oscillator_network(s, good, &broken, ws), std::invalid_argument);
  broken = g;
  broken.weights = {1.0f};
  EXPECT_THROW(validate_oscillator_network(s, good, &broken, ws), std::invalid_argument);
  OscillatorState<float> bad_w0 = s;
  bad_w0.w0[1] = 0;
  EXPECT_THROW(validate_oscillator_network(bad_w0, good, &g, ws), std::invalid_argument);
  EXPECT_THROW(OscillatorState<float>(2, 0, 1.0), std::invalid_argument);
  const std::vector<std::pair<int, int>> loop = {{1, 1}};
  EXPECT_THROW(coupling_graph_from_edges(3, loop), std::invalid_argument);
  const std::vector<std::pair<int, int>> out_of_range = {{0, 3}};
  EXPECT_THROW(coupling_graph_from_edges(3, out_of_range), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth

namespace crowdsynth {
namespace {

// Issue 18, item 7: the substep count of a frame is capped, so a frame time that is huge next to
// dt (1e6 s at 1e-4 s: 1e10 substeps, past an int) neither overflows nor runs for hours; the
// time past the cap is dropped. NaN and infinite frame times take no substeps.
TEST(OscillatorNetwork, SubstepCountIsCappedAndNeverOverflows) {
  double pending = 0.0;
  EXPECT_EQ(take_substeps(pending, 1.0 / 120.0, 1.0 / 60.0), 2);
  EXPECT_NEAR(pending, 0.0, 1e-12);
  EXPECT_EQ(take_substeps(pending, 1e-4, 1e6), kMaxSubstepsPerAdvance);
  EXPECT_EQ(pending, 0.0);
  EXPECT_EQ(take_substeps(pending, 1e-300, 1.0), kMaxSubstepsPerAdvance);
  EXPECT_EQ(pending, 0.0);
  EXPECT_EQ(take_substeps(pending, 1e-4, std::numeric_limits<double>::infinity()), 0);
  EXPECT_EQ(pending, 0.0);
  EXPECT_EQ(take_substeps(pending, 1e-4, std::nan("")), 0);
  EXPECT_EQ(pending, 0.0);
  EXPECT_EQ(take_substeps(pending, 1e-4, -5.0), 0);
}

}  // namespace
}  // namespace crowdsynth
