#pragma once
// One period of an uncoupled Van der Pol oscillator on its limit cycle (docs/algorithms.md section 3,
// "Mapping"): the states the source maps f_ij are trained on, in the normalized coordinates the
// runtime feeds them, (u, v) = (y / A, y' / (A w0)).
#include <vector>

#include "anim/oscillator_network.h"

namespace crowdsynth::learn {

struct LimitCycle {
  double amplitude = 0.0;  // A = max |y| on the cycle (~2 sqrt(k) for small lambda)
  double period = 0.0;     // seconds (~2 pi / w0 for small lambda)
  double w0 = 0.0;         // rad/s, the eigenfrequency the cycle was simulated with
  // `samples` states at uniform times phi * period, phi = i / samples in [0, 1).
  std::vector<double> u, v, phi;
};

// Simulates y'' + lambda (y^2 - k) y' + w0^2 y = 0 (the network of oscillator_network.h without
// coupling) with RK4, from y = 2 sqrt(k), y' = 0, until the amplitude has settled (30 relaxation
// times 1 / (lambda k), at least 20 periods, at most 5000), then records one period.
// Origin phi = 0: the maximum of y (y' crosses zero from + to -, y > 0), where
// oscillator_phase(y, y', w0) = atan2(-y'/w0, y) = 0; phi then grows like theta / (2 pi) (exactly
// for a sinusoid, within O(lambda k / w0) along a Van der Pol cycle). The step is
// min(params.dt, period / 2048) and crossings are refined to ~1e-12 s, so the period and samples
// are accurate to far better than the runtime's own RK4 at params.dt.
// Throws std::invalid_argument for lambda < 0, k <= 0, w0 <= 0 or samples < 8.
LimitCycle simulate_limit_cycle(const OscillatorParams& params, int samples = 512);

// Normalized state (u, v) at cycle fraction phi (any real phi, periodic), by linear interpolation
// between the recorded samples (relative error ~(2 pi / samples)^2 / 8, 1.9e-5 at 512).
void limit_cycle_state(const LimitCycle& cycle, double phi, double& u, double& v);

}  // namespace crowdsynth::learn
