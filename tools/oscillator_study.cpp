// Measurements of the Van der Pol oscillator network (src/anim/oscillator_network.h); prints
// markdown tables to stdout. Not a test: the numbers feed the defaults' comments and the GPU pass.
//   (a) time to converge to the limit cycle from 1,000 random initial states (1 character, 3
//   sources) (b) crowd synchronization below and above the contraction bound (ring and random
//   geometric graph) (c) the period and amplitude when w0 changes by +-30 % (also as a jump while
//   running) (d) CPU cost per character-step (one RK4 substep), single thread
// Usage: oscillator_study [--quick]   (--quick: fewer trials and shorter runs, for a smoke test)
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "anim/oscillator_network.h"

using namespace crowdsynth;

namespace {

constexpr double kPi = std::numbers::pi;

double wrap(double a) {
  return std::remainder(a, 2.0 * kPi);
}

double percentile(std::vector<double> v, double p) {
  std::sort(v.begin(), v.end());
  const double pos = p * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

// Random state in the box |y| <= 2A, |y'/w0| <= 2A (A = 2 sqrt(k), the cycle amplitude).
void randomize(OscillatorState<double>& s, const OscillatorParams& p, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-4.0 * std::sqrt(p.k), 4.0 * std::sqrt(p.k));
  for (int c = 0; c < s.characters; ++c)
    for (int j = 0; j < s.sources; ++j) {
      s.y[c * s.sources + j] = u(rng);
      s.ydot[c * s.sources + j] = u(rng) * s.w0[c];
    }
}

// Amplitude estimate along the limit cycle as a function of phase (720 bins), for the cycle of a
// single oscillator with these parameters (it is also the cycle of locked coupled sources).
std::vector<double> limit_cycle_amplitude(const OscillatorParams& p) {
  OscillatorState<double> s(1, 1, p.w0);
  OscillatorWorkspace<double> ws(1, 1);
  s.y[0] = 2.0 * std::sqrt(p.k);
  OscillatorParams fine = p;
  fine.dt = p.dt / 4;
  for (int i = 0; i < static_cast<int>(60.0 / fine.dt); ++i) oscillator_step(s, fine, nullptr, ws);
  std::vector<double> sum(720, 0.0), count(720, 0.0);
  for (int i = 0; i < static_cast<int>(10.0 / fine.dt); ++i) {
    oscillator_step(s, fine, nullptr, ws);
    const double th = oscillator_phase(s.y[0], s.ydot[0], p.w0);
    const int b = std::clamp(static_cast<int>((th + kPi) / (2 * kPi) * 720), 0, 719);
    sum[b] += oscillator_amplitude(s.y[0], s.ydot[0], p.w0);
    count[b] += 1;
  }
  for (int b = 0; b < 720; ++b) sum[b] = count[b] > 0 ? sum[b] / count[b] : 2.0 * std::sqrt(p.k);
  return sum;
}

double cycle_amplitude_at(const std::vector<double>& table, double theta) {
  const double x = (theta + kPi) / (2 * kPi) * 720 - 0.5;
  const int i0 = static_cast<int>(std::floor(x));
  const double f = x - i0;
  return table[(i0 + 720) % 720] * (1 - f) + table[(i0 + 721) % 720] * f;
}

void study_convergence(const OscillatorParams& p, int trials) {
  const int S = 3;
  const std::vector<double> table = limit_cycle_amplitude(p);
  std::mt19937_64 rng(2024);
  const double t_max = 30.0;
  const int steps = static_cast<int>(t_max / p.dt);
  std::vector<double> t_all, t_amp, t_lock;
  int not_converged = 0;
  for (int trial = 0; trial < trials; ++trial) {
    OscillatorState<double> s(1, S, p.w0);
    OscillatorWorkspace<double> ws(1, S);
    randomize(s, p, rng);
    double last_amp_bad = 0.0, last_lock_bad = 0.0;
    for (int i = 1; i <= steps; ++i) {
      oscillator_step(s, p, nullptr, ws);
      const double t = i * p.dt;
      double th[S];
      bool amp_ok = true;
      for (int j = 0; j < S; ++j) {
        th[j] = oscillator_phase(s.y[j], s.ydot[j], p.w0);
        const double ref = cycle_amplitude_at(table, th[j]);
        amp_ok &= std::abs(oscillator_amplitude(s.y[j], s.ydot[j], p.w0) - ref) < 0.01 * ref;
      }
      bool lock_ok = true;
      for (int j = 0; j < S; ++j)
        for (int l = j + 1; l < S; ++l) lock_ok &= std::abs(wrap(th[j] - th[l])) < kPi / 180;
      if (!amp_ok) last_amp_bad = t;
      if (!lock_ok) last_lock_bad = t;
    }
    if (std::max(last_amp_bad, last_lock_bad) > t_max - 2.0) ++not_converged;
    t_amp.push_back(last_amp_bad + p.dt);
    t_lock.push_back(last_lock_bad + p.dt);
    t_all.push_back(std::max(last_amp_bad, last_lock_bad) + p.dt);
  }
  std::printf("## (a) Convergence to the limit cycle from random initial states\n\n");
  std::printf(
      "1 character, S = %d, lambda = %g, k = %g, w0 = %.4f rad/s (T = %.3f s), alpha = %g, "
      "dt = 1/%g s, double. %d initial states uniform in |y| <= 4 sqrt(k), |y'/w0| <= 4 "
      "sqrt(k) (independent per source). Converged = every source's amplitude estimate "
      "within 1 %% of the limit cycle's at the same phase and every pair of sources within "
      "1 degree, from that time on (runs of %g s; %d did not converge).\n\n",
      S, p.lambda, p.k, p.w0, 2 * kPi / p.w0, p.alpha, 1.0 / p.dt, trials, t_max, not_converged);
  std::printf("| criterion | min (s) | median (s) | 95th (s) | max (s) | median (cycles) |\n");
  std::printf("|---|---|---|---|---|---|\n");
  const double T = 2 * kPi / p.w0;
  auto row = [&](const char* name, const std::vector<double>& v) {
    std::printf("| %s | %.2f | %.2f | %.2f | %.2f | %.1f |\n", name, percentile(v, 0),
                percentile(v, 0.5), percentile(v, 0.95), percentile(v, 1), percentile(v, 0.5) / T);
  };
  row("amplitude within 1 %", t_amp);
  row("phase locked within 1 deg", t_lock);
  row("both (converged)", t_all);
  std::printf("\n");
}

CouplingGraph ring_graph(int n) {
  std::vector<std::pair<int, int>> e;
  for (int i = 0; i < n; ++i) e.emplace_back(i, (i + 1) % n);
  return coupling_graph_from_edges(n, e);
}

// n points uniform in the unit square, edges within `radius`; the first seed whose graph is
// connected.
CouplingGraph geometric_graph(int n, double radius, uint64_t seed) {
  for (;; ++seed) {
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> u(0, 1);
    std::vector<double> x(n), y(n);
    for (int i = 0; i < n; ++i) x[i] = u(rng), y[i] = u(rng);
    std::vector<std::pair<int, int>> e;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j)
        if (std::hypot(x[i] - x[j], y[i] - y[j]) < radius) e.emplace_back(i, j);
    CouplingGraph g = coupling_graph_from_edges(n, e);
    if (algebraic_connectivity(g).lambda2 > 1e-9) return g;
  }
}

struct CrowdRun {
  double final_r = 0;       // min over sources of r at the end
  double time_r99 = -1;     // time from which r > 0.99 for every source (-1: never)
  double final_spread = 0;  // max |phase difference| to character 0, same source (degrees)
  double mean_r_last = 0;   // r averaged over the last 10 s (source 0)
};

CrowdRun run_crowd(const OscillatorParams& p, const CouplingGraph& g, double detune, double t_end,
                   uint64_t seed) {
  const int N = g.nodes(), S = 3;
  OscillatorState<double> s(N, S, p.w0);
  OscillatorWorkspace<double> ws(N, S);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int c = 0; c < N; ++c) s.w0[c] = p.w0 * (1 + detune * u(rng));
  randomize(s, p, rng);
  validate_oscillator_network(s, p, &g, ws);
  CrowdRun out;
  const int64_t steps = static_cast<int64_t>(t_end / p.dt);
  const int64_t sample = std::max<int64_t>(1, static_cast<int64_t>(0.05 / p.dt));
  double last_bad = 0.0, sum_last = 0.0;
  int n_last = 0;
  for (int64_t i = 1; i <= steps; ++i) {
    oscillator_step(s, p, &g, ws);
    if (i % sample != 0 && i != steps) continue;
    const double t = i * p.dt;
    double rmin = 1;
    for (int j = 0; j < S; ++j) rmin = std::min(rmin, order_parameter(s, j));
    if (rmin <= 0.99) last_bad = t;
    if (t > t_end - 10) sum_last += order_parameter(s, 0), ++n_last;
    out.final_r = rmin;
  }
  out.time_r99 = last_bad < t_end - 1 ? last_bad : -1;
  out.mean_r_last = sum_last / std::max(n_last, 1);
  for (int c = 1; c < N; ++c)
    for (int j = 0; j < S; ++j) {
      const double d = wrap(oscillator_phase(s.y[c * S + j], s.ydot[c * S + j], s.w0[c]) -
                            oscillator_phase(s.y[j], s.ydot[j], s.w0[0]));
      out.final_spread = std::max(out.final_spread, std::abs(d) * 180 / kPi);
    }
  return out;
}

// Decay rate of a transverse mode e'' + d e' + w0^2 e = 0 (Laplacian eigenvalue mu, d = beta mu;
// the Van der Pol term left out): d / 2 when underdamped, the slow root when overdamped.
double mode_rate(double d, double w0) {
  return d < 2 * w0 ? d / 2 : (d - std::sqrt(d * d - 4 * w0 * w0)) / 2;
}

void study_crowds(const OscillatorParams& base, double t_end) {
  std::printf("## (b) Crowd synchronization below and above the contraction bound\n\n");
  std::printf(
      "100 characters, S = 3, lambda = %g, k = %g, alpha = %g, w0 = %.4f rad/s, random "
      "initial states as in (a), %g s simulated, double. beta* = lambda k / lambda_2 is "
      "the bound; dt = min(1/120 s, stable_substep_bound / 2). r = Kuramoto order over "
      "characters (min over the 3 sources); t(r>0.99) = time from which r stays above "
      "0.99 ('never' = not within the run); spread = max phase difference to character 0 "
      "at the end. Detuned: w0_c = w0 (1 + u), u uniform in [-0.05, 0.05]. tau_slow = 1 / the "
      "slowest decay rate of the linear transverse modes e'' + beta mu e' + w0^2 e = 0 over "
      "mu in [lambda_2, lambda_max] (Van der Pol term left out): strong coupling "
      "overdamps the high modes, whose rate falls as w0^2 / (beta mu).\n\n",
      base.lambda, base.k, base.alpha, base.w0, t_end);
  struct Graph {
    const char* name;
    CouplingGraph g;
  };
  const Graph graphs[] = {{"ring", ring_graph(100)},
                          {"geometric r=0.2", geometric_graph(100, 0.2, 7)}};
  std::printf(
      "| graph | lambda_2 | lambda_max | beta / beta* | beta | margin | dt (ms) | "
      "tau_slow (s) | w0 | final r | mean r last 10 s | t(r>0.99) (s) | spread (deg) |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Graph& gr : graphs) {
    const AlgebraicConnectivity ac = algebraic_connectivity(gr.g);
    const double l2 = ac.lambda2;
    const double beta_star = base.lambda * base.k / l2;
    for (double f : {0.0, 0.01, 0.1, 0.5, 1.0, 2.0}) {
      OscillatorParams p = base;
      p.beta = f * beta_star;
      p.dt = std::min(1.0 / 120.0, 0.5 * stable_substep_bound(p, 3, &gr.g));
      for (double detune : {0.0, 0.05}) {
        const CrowdRun r = run_crowd(p, gr.g, detune, t_end, 99);
        char t99[32];
        if (r.time_r99 < 0)
          std::snprintf(t99, sizeof t99, "never");
        else
          std::snprintf(t99, sizeof t99, "%.1f", r.time_r99);
        const double tau =
            1.0 / std::min(mode_rate(p.beta * l2, p.w0), mode_rate(p.beta * ac.lambda_max, p.w0));
        std::printf(
            "| %s | %.5f | %.3f | %g | %.3g | %+.3g | %.3f | %.3g | %s | %.4f | %.3f | %s | "
            "%.2g |\n",
            gr.name, l2, ac.lambda_max, f, p.beta, between_character_margin(p, l2), p.dt * 1e3, tau,
            detune > 0 ? "+-5 %" : "equal", r.final_r, r.mean_r_last, t99, r.final_spread);
      }
    }
  }
  std::printf("\n");
}

// Winding number of source 0's phase around a ring graph (characters in ring order): 0 for the
// synchronous state, +-q for a "twisted" travelling-wave state.
double ring_winding(const OscillatorState<double>& s) {
  const int N = s.characters, S = s.sources;
  double w = 0;
  for (int c = 0; c < N; ++c) {
    const int n = (c + 1) % N;
    w += wrap(oscillator_phase(s.y[n * S], s.ydot[n * S], s.w0[n]) -
              oscillator_phase(s.y[c * S], s.ydot[c * S], s.w0[c]));
  }
  return w / (2 * kPi);
}

// Identical characters on a ring of 100 have more than one attractor below the bound: the
// synchronous state and twisted states (phase winding once around the ring, r ~ 0). Above the
// bound contraction allows only one.
void study_twisted_states(const OscillatorParams& base, double t_end, int seeds) {
  const int N = 100, S = 3;
  const CouplingGraph g = ring_graph(N);
  const double l2 = algebraic_connectivity(g).lambda2;
  std::printf("### (b2) A second attractor below the bound: twisted states on the ring\n\n");
  std::printf(
      "Ring of 100 identical characters (w0 equal), %g s. 'twisted start': every source on "
      "the cycle with phase 2 pi c / 100 (winding number 1) plus 1e-3 on y of character 0; "
      "'random starts': %d seeds as in (a), counted by the state at the end (synchronous: "
      "r > 0.99 and winding 0; twisted: |winding| >= 1).\n\n",
      t_end, seeds);
  std::printf(
      "| beta / beta* | twisted start: r at end | twisted start: first t(r>0.99) (s) | random "
      "starts: synchronous | random starts: twisted | other |\n|---|---|---|---|---|---|\n");
  for (double f : {0.01, 0.1, 0.5, 1.0, 2.0}) {
    OscillatorParams p = base;
    p.beta = f * p.lambda * p.k / l2;
    p.dt = std::min(1.0 / 120.0, 0.5 * stable_substep_bound(p, S, &g));
    OscillatorState<double> s(N, S, p.w0);
    for (int c = 0; c < N; ++c)
      for (int j = 0; j < S; ++j) {
        const double th = 2 * kPi * c / N;
        s.y[c * S + j] = 2 * std::sqrt(p.k) * std::cos(th);
        s.ydot[c * S + j] = -2 * std::sqrt(p.k) * p.w0 * std::sin(th);
      }
    s.y[0] += 1e-3;
    OscillatorWorkspace<double> ws(N, S);
    const int64_t steps = static_cast<int64_t>(t_end / p.dt);
    const int64_t sample = std::max<int64_t>(1, static_cast<int64_t>(0.05 / p.dt));
    double first_sync = -1;
    for (int64_t i = 1; i <= steps; ++i) {
      oscillator_step(s, p, &g, ws);
      if (first_sync < 0 && i % sample == 0 && order_parameter(s, 0) > 0.99) first_sync = i * p.dt;
    }
    const double r_end = order_parameter(s, 0);
    int sync = 0, twisted = 0, other = 0;
    for (int seed = 0; seed < seeds; ++seed) {
      OscillatorState<double> q(N, S, p.w0);
      OscillatorWorkspace<double> qws(N, S);
      std::mt19937_64 rng(1000 + seed);
      randomize(q, p, rng);
      for (int64_t i = 0; i < steps; ++i) oscillator_step(q, p, &g, qws);
      const double w = ring_winding(q);
      if (order_parameter(q, 0) > 0.99 && std::abs(w) < 0.5)
        ++sync;
      else if (std::abs(w) >= 0.5)
        ++twisted;
      else
        ++other;
    }
    char t99[32];
    if (first_sync < 0)
      std::snprintf(t99, sizeof t99, "never");
    else
      std::snprintf(t99, sizeof t99, "%.1f", first_sync);
    std::printf("| %g | %.4f | %s | %d | %d | %d |\n", f, r_end, t99, sync, twisted, other);
  }
  std::printf("\n");
}

// Period (upward zero crossings of y_0, linear interpolation) and peak |y| over `cycles` cycles.
struct CycleMeasure {
  double period = 0, peak = 0, amp_max = 0;
};

CycleMeasure measure_cycles(OscillatorState<double>& s, const OscillatorParams& p,
                            OscillatorWorkspace<double>& ws, int cycles) {
  CycleMeasure m;
  double first = -1, last = -1, prev = s.y[0];
  int crossings = 0;
  double t = 0;
  while (crossings <= cycles) {
    oscillator_step(s, p, nullptr, ws);
    t += p.dt;
    const double y = s.y[0];
    m.peak = std::max(m.peak, std::abs(y));
    m.amp_max = std::max(m.amp_max, oscillator_amplitude(y, s.ydot[0], s.w0[0]));
    if (prev < 0 && y >= 0) {
      const double tc = t - p.dt * y / (y - prev);
      if (first < 0) first = tc;
      last = tc;
      ++crossings;
    }
    prev = y;
  }
  m.period = (last - first) / cycles;
  return m;
}

void study_frequency(const OscillatorParams& base) {
  std::printf("## (c) Changing w0 by +-30 %%\n\n");
  std::printf(
      "1 character, S = 3, defaults, dt = 1/%g s, double. Steady state: started on the "
      "cycle, 20 s settling, then 20 cycles measured (period from upward zero crossings "
      "of y). Lindstedt: T = (2 pi / w0)(1 + eps^2/16), eps = lambda k / w0.\n\n",
      1.0 / base.dt);
  std::printf(
      "| w0 / w0_default | w0 (rad/s) | 2 pi / w0 (s) | measured T (s) | T / (2 pi / w0) | "
      "Lindstedt T / (2 pi / w0) | peak abs(y) | max amplitude estimate |\n");
  std::printf("|---|---|---|---|---|---|---|---|\n");
  for (double f : {0.7, 0.85, 1.0, 1.15, 1.3}) {
    OscillatorState<double> s(1, 3, base.w0 * f);
    OscillatorWorkspace<double> ws(1, 3);
    for (int j = 0; j < 3; ++j) s.y[j] = 2 * std::sqrt(base.k);
    for (int i = 0; i < static_cast<int>(20.0 / base.dt); ++i)
      oscillator_step(s, base, nullptr, ws);
    const CycleMeasure m = measure_cycles(s, base, ws, 20);
    const double T0 = 2 * kPi / s.w0[0], eps = base.lambda * base.k / s.w0[0];
    std::printf("| %.2f | %.4f | %.4f | %.4f | %.5f | %.5f | %.4f | %.4f |\n", f, s.w0[0], T0,
                m.period, m.period / T0, 1 + eps * eps / 16, m.peak, m.amp_max);
  }
  std::printf(
      "\nJumps while running (following): locked on the cycle at w0_default, w0 set to "
      "f w0_default at once; over the next 10 s: the largest |y| and amplitude estimate, "
      "and the period of the last 5 cycles.\n\n");
  std::printf(
      "| jump to f | peak abs(y) after | max amplitude estimate after | period after / (2 pi / "
      "w0_new) |\n|---|---|---|---|\n");
  for (double f : {0.7, 1.3}) {
    OscillatorState<double> s(1, 3, base.w0);
    OscillatorWorkspace<double> ws(1, 3);
    for (int j = 0; j < 3; ++j) s.y[j] = 2 * std::sqrt(base.k);
    for (int i = 0; i < static_cast<int>(20.0 / base.dt); ++i)
      oscillator_step(s, base, nullptr, ws);
    s.w0[0] = base.w0 * f;
    double peak = 0, amp = 0;
    for (int i = 0; i < static_cast<int>(10.0 / base.dt); ++i) {
      oscillator_step(s, base, nullptr, ws);
      for (int j = 0; j < 3; ++j) {
        peak = std::max(peak, std::abs(s.y[j]));
        amp = std::max(amp, oscillator_amplitude(s.y[j], s.ydot[j], s.w0[0]));
      }
    }
    const CycleMeasure m = measure_cycles(s, base, ws, 5);
    std::printf("| %.1f | %.4f | %.4f | %.5f |\n", f, peak, amp, m.period / (2 * kPi / s.w0[0]));
  }
  std::printf("\n");
}

template <typename T>
double ns_per_character_step(int N, const CouplingGraph* g, const OscillatorParams& p) {
  OscillatorState<T> s(N, 3, p.w0);
  OscillatorWorkspace<T> ws(N, 3);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int i = 0; i < s.size(); ++i)
    s.y[i] = static_cast<T>(u(rng)), s.ydot[i] = static_cast<T>(u(rng) * p.w0);
  validate_oscillator_network(s, p, g, ws);
  double best = 1e300;
  for (int rep = 0; rep < 5; ++rep) {
    int steps = 0;
    const auto t0 = std::chrono::steady_clock::now();
    double el = 0;
    do {
      oscillator_step(s, p, g, ws);
      ++steps;
      el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    } while (el < 0.1);
    best = std::min(best, el * 1e9 / (static_cast<double>(steps) * N));
  }
  return best;
}

// Each character coupled to the 3 nearest on each side on a ring (6 neighbours, a crowd-like
// neighbour count).
CouplingGraph ring_lattice(int n, int half) {
  std::vector<std::pair<int, int>> e;
  for (int i = 0; i < n; ++i)
    for (int d = 1; d <= half; ++d) e.emplace_back(i, (i + d) % n);
  return coupling_graph_from_edges(n, e);
}

void study_cost(const OscillatorParams& p, bool quick) {
  std::printf("## (d) CPU cost per character-step\n\n");
  std::printf(
      "One RK4 substep (4 slope evaluations) for S = 3 sources, single thread, best of 5 "
      "runs of >= 0.1 s each; ns per character per substep. 'none' = no between-character "
      "graph (beta term off), '6 neighbours' = ring lattice with 3 neighbours each side. "
      "The machine is shared (2 cores), so the numbers are noisy upper bounds.\n\n");
  std::printf("| characters | graph | float (ns) | double (ns) |\n|---|---|---|---|\n");
  for (int N : {1000, 10000, 100000}) {
    if (quick && N > 10000) break;
    const CouplingGraph g = ring_lattice(N, 3);
    std::printf("| %d | none | %.1f | %.1f |\n", N, ns_per_character_step<float>(N, nullptr, p),
                ns_per_character_step<double>(N, nullptr, p));
    std::printf("| %d | 6 neighbours | %.1f | %.1f |\n", N, ns_per_character_step<float>(N, &g, p),
                ns_per_character_step<double>(N, &g, p));
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  const bool quick = argc > 1 && std::strcmp(argv[1], "--quick") == 0;
  const OscillatorParams p;
  std::printf("# Van der Pol oscillator network study\n\n");
  std::printf(
      "Defaults: lambda = %g, k = %g, w0 = %.4f rad/s, alpha = %g, dt = 1/%g s. "
      "Within-character margin alpha S - lambda k = %g (S = 3).\n\n",
      p.lambda, p.k, p.w0, p.alpha, 1.0 / p.dt, within_character_margin(p, 3));
  study_convergence(p, quick ? 100 : 1000);
  study_crowds(p, quick ? 20.0 : 300.0);
  study_twisted_states(p, quick ? 60.0 : 300.0, quick ? 2 : 6);
  study_frequency(p);
  study_cost(p, quick);
  return 0;
}
