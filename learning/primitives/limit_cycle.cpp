#include "primitives/limit_cycle.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace crowdsynth::learn {
namespace {

struct State {
  double y = 0.0, v = 0.0;
};

struct Rk4 {
  double lambda, k, w2;
  State slope(const State& s) const {
    return {s.v, -lambda * (s.y * s.y - k) * s.v - w2 * s.y};
  }
  State step(const State& s, double h) const {
    const State k1 = slope(s);
    const State k2 = slope({s.y + 0.5 * h * k1.y, s.v + 0.5 * h * k1.v});
    const State k3 = slope({s.y + 0.5 * h * k2.y, s.v + 0.5 * h * k2.v});
    const State k4 = slope({s.y + h * k3.y, s.v + h * k3.v});
    return {s.y + h / 6.0 * (k1.y + 2.0 * k2.y + 2.0 * k3.y + k4.y),
            s.v + h / 6.0 * (k1.v + 2.0 * k2.v + 2.0 * k3.v + k4.v)};
  }
};

// Steps of h from s until y' crosses from + to - with y > 0; returns the state at the crossing
// (refined by secant iterations on the sub-step size) and adds the time taken to `elapsed`.
State advance_to_maximum(const Rk4& rk, State s, double h, double& elapsed) {
  for (int guard = 0; guard < 100000000; ++guard) {
    const State next = rk.step(s, h);
    if (s.v > 0.0 && next.v <= 0.0 && next.y > 0.0) {
      // Secant on g(a) = v(step(s, a)), a in (0, h].
      double a0 = 0.0, g0 = s.v, a1 = h, g1 = next.v;
      for (int it = 0; it < 60 && std::abs(a1 - a0) > 1e-13; ++it) {
        if (g1 == g0) break;
        const double a2 = std::clamp(a1 - g1 * (a1 - a0) / (g1 - g0), 0.0, h);
        a0 = a1;
        g0 = g1;
        a1 = a2;
        g1 = rk.step(s, a1).v;
      }
      elapsed += a1;
      return rk.step(s, a1);
    }
    s = next;
    elapsed += h;
  }
  throw std::runtime_error("simulate_limit_cycle: no maximum of y found");
}

}  // namespace

LimitCycle simulate_limit_cycle(const OscillatorParams& params, int samples) {
  if (!(params.lambda >= 0.0)) throw std::invalid_argument("simulate_limit_cycle: lambda < 0");
  if (!(params.k > 0.0)) throw std::invalid_argument("simulate_limit_cycle: k <= 0");
  if (!(params.w0 > 0.0)) throw std::invalid_argument("simulate_limit_cycle: w0 <= 0");
  if (samples < 8) throw std::invalid_argument("simulate_limit_cycle: samples < 8");
  const Rk4 rk{params.lambda, params.k, params.w0 * params.w0};
  const double nominal_period = 2.0 * std::numbers::pi / params.w0;
  const double h = std::min(params.dt > 0.0 ? params.dt : nominal_period, nominal_period / 2048.0);

  // Settle: 30 relaxation times (amplitude error ~exp(-30)), at least 20 and at most 5000 periods.
  const double relax = params.lambda > 0.0 ? 30.0 / (params.lambda * params.k) : 0.0;
  const double settle = std::clamp(relax, 20.0 * nominal_period, 5000.0 * nominal_period);
  State s{2.0 * std::sqrt(params.k), 0.0};
  const long settle_steps = static_cast<long>(settle / h);
  for (long i = 0; i < settle_steps; ++i) s = rk.step(s, h);

  double t = 0.0;
  s = advance_to_maximum(rk, s, h, t);  // on a maximum: the origin phi = 0
  const State origin = s;
  t = 0.0;
  State moved = rk.step(origin, h);  // leave the crossing before searching for the next one
  t = h;
  advance_to_maximum(rk, moved, h, t);
  const double period = t;

  LimitCycle cycle;
  cycle.period = period;
  cycle.w0 = params.w0;
  cycle.amplitude = origin.y;  // the Van der Pol cycle is symmetric: max |y| = the maximum of y
  // Record with sub-steps of at most h: each sample interval period / samples is cut evenly.
  const int sub = std::max(1, static_cast<int>(std::ceil(period / samples / h)));
  const double hs = period / samples / sub;
  cycle.u.resize(samples);
  cycle.v.resize(samples);
  cycle.phi.resize(samples);
  s = origin;
  for (int i = 0; i < samples; ++i) {
    cycle.u[i] = s.y / cycle.amplitude;
    cycle.v[i] = s.v / (cycle.amplitude * params.w0);
    cycle.phi[i] = static_cast<double>(i) / samples;
    for (int q = 0; q < sub; ++q) s = rk.step(s, hs);
  }
  return cycle;
}

void limit_cycle_state(const LimitCycle& cycle, double phi, double& u, double& v) {
  const int n = static_cast<int>(cycle.u.size());
  const double x = (phi - std::floor(phi)) * n;
  int i0 = static_cast<int>(x);
  const double a = x - i0;
  i0 %= n;
  const int i1 = (i0 + 1) % n;
  u = cycle.u[i0] + a * (cycle.u[i1] - cycle.u[i0]);
  v = cycle.v[i0] + a * (cycle.v[i1] - cycle.v[i0]);
}

}  // namespace crowdsynth::learn
