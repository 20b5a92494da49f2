// Limit cycle, SVR source maps, LUT bake and the runtime's bilinear LUT lookup
// (learning/limit_cycle.h, svr_maps.h, lut_bake.h, src/anim/lut_sampling.h).
#include "primitives/svr_maps.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <numbers>

#include "anim/lut_sampling.h"
#include "anim/synergy_mixing.h"
#include "primitives/limit_cycle.h"
#include "primitives/lut_bake.h"

namespace crowdsynth::learn {
namespace {

constexpr double kPi = std::numbers::pi;
// Measured on the synthetic model below (the tests print them); bounds ~2.5x the measurement.
// Worst |f_ij - s_j(phi T - tau_ij)| on the cycle and at radius 1.2: 0.0057 source units (the
// sources span ~+-0.6, i.e. ~0.5 %).
constexpr double kSvrCycleBound = 0.015;
// LUT 64 vs direct SVR, degrees of joint angle: band max 0.033 (RMS 0.005), cycle max 0.015.
constexpr double kLutBound = 0.08;

// 2 sources of a few harmonics (T = 64 samples, radians), 4 learned rotation DOFs, one style.
SynergyModel synthetic_model() {
  SynergyModel m;
  m.sources = 2;
  m.samples = 64;
  m.source_samples.resize(2 * 64);
  for (int t = 0; t < 64; ++t) {
    const double p = 2.0 * kPi * t / 64.0;
    m.source_samples[t] = float(0.5 * std::sin(p) + 0.2 * std::cos(2 * p) + 0.05 * std::sin(3 * p + 0.3));
    m.source_samples[64 + t] = float(0.4 * std::cos(p + 0.7) - 0.15 * std::sin(2 * p) + 0.1);
  }
  for (int i = 0; i < 4; ++i) {
    DofChannel ch;
    ch.kind = DofKind::JointRotation;
    ch.joint = i + 1;
    m.dofs.push_back(ch);
  }
  m.delays = {0.0f, 3.5f, 10.25f, -7.0f, 31.0f, 0.0f, -20.5f, 12.0f};
  SynergyStyle s;
  s.name = "walk";
  s.means = {0.0f, 0.1f, -0.2f, 0.3f};
  s.weights = {0.5f, 0.2f, -0.3f, 0.4f, 0.1f, -0.6f, 0.25f, 0.25f};
  m.styles.push_back(s);
  return m;
}

// Trained once for the whole file (takes ~1 s).
const SvrMapSet& trained() {
  static const SynergyModel model = synthetic_model();
  static const SvrMapSet set = train_svr_maps(model);
  return set;
}

TEST(LimitCycle, AmplitudeAndPeriodForSmallLambda) {
  for (double k : {1.0, 4.0}) {
    OscillatorParams p;
    p.lambda = 0.05;
    p.k = k;
    const LimitCycle c = simulate_limit_cycle(p);
    // eps = lambda k / w0 <= 0.033: amplitude 2 sqrt(k) (1 + O(eps^2)), period +eps^2/16.
    EXPECT_NEAR(c.amplitude, 2.0 * std::sqrt(k), 2e-3 * std::sqrt(k));
    EXPECT_NEAR(c.period, 2.0 * kPi / p.w0, 1e-3 * 2.0 * kPi / p.w0);
  }
}

TEST(LimitCycle, OriginIsTheMaximumAndPhiFollowsOscillatorPhase) {
  OscillatorParams p;
  p.lambda = 0.05;
  const LimitCycle c = simulate_limit_cycle(p, 256);
  ASSERT_EQ(c.u.size(), 256u);
  EXPECT_NEAR(c.u[0], 1.0, 1e-9);
  EXPECT_NEAR(c.v[0], 0.0, 1e-9);
  for (size_t i = 0; i < c.u.size(); i += 16) {
    const double theta = oscillator_phase(c.u[i] * c.amplitude, c.v[i] * c.amplitude * c.w0, c.w0);
    EXPECT_NEAR(std::remainder(theta - 2.0 * kPi * c.phi[i], 2.0 * kPi), 0.0, 0.03) << i;
  }
  // Default lambda = 2: the same origin; max |u| = 1.
  const LimitCycle d = simulate_limit_cycle(OscillatorParams{});
  double umax = 0.0;
  for (double u : d.u) umax = std::max(umax, std::abs(u));
  EXPECT_NEAR(umax, 1.0, 1e-6);
  EXPECT_GT(d.period, 2.0 * kPi / d.w0);
}

TEST(SvrMaps, ReproduceTheSourceOnTheCycle) {
  const SynergyModel model = synthetic_model();
  const SvrMapSet& set = trained();
  ASSERT_EQ(set.maps.size(), 8u);
  double worst = 0.0;
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 2; ++j) {
      for (int k = 0; k < 200; ++k) {
        const double phi = (k + 0.37) / 200.0;
        double u, v;
        limit_cycle_state(set.cycle, phi, u, v);
        const double target = svr_map_target(model, i, j, phi);
        worst = std::max(worst, std::abs(evaluate_svr_map(set, i, j, u, v) - target));
        // Scaled states on the same ray map to (nearly) the same value.
        worst = std::max(worst, std::abs(evaluate_svr_map(set, i, j, 1.2 * u, 1.2 * v) - target));
      }
    }
  }
  std::printf("SVR on/near the cycle: worst %.4f source units; chosen C %g gamma %g eps %g / C %g "
              "gamma %g eps %g\n", worst, set.chosen[0].C, set.chosen[0].gamma, set.chosen[0].epsilon,
              set.chosen[1].C, set.chosen[1].gamma, set.chosen[1].epsilon);
  EXPECT_LT(worst, kSvrCycleBound);
}

TEST(LutBake, MatchesDirectSvr) {
  const SynergyModel model = synthetic_model();
  const SvrMapSet& set = trained();
  const SynergyLut lut = bake_synergy_lut(set, 64);
  ASSERT_EQ(lut.data.size(), 8u * 64u * 64u);
  const LutError e = measure_lut_error(model, set, lut, 500);
  RecordProperty("band_max_deg", std::to_string(e.band_max_deg));
  std::printf("LUT 64 vs SVR: band max %.4f rms %.4f, cycle max %.4f rms %.4f deg\n", e.band_max_deg,
              e.band_rms_deg, e.cycle_max_deg, e.cycle_rms_deg);
  EXPECT_LT(e.band_max_deg, kLutBound);
  EXPECT_LT(e.cycle_max_deg, kLutBound);
  EXPECT_EQ(e.height_max_mm, 0.0);
  // Finer is better (the bilinear error falls ~4x per doubling).
  const LutError e16 = measure_lut_error(model, set, bake_synergy_lut(set, 16), 500);
  EXPECT_GT(e16.band_rms_deg, e.band_rms_deg);
}

// A LUT whose layer 1 is an arbitrary pattern and layer 0 the plane 2 + 3 u - 0.5 v.
SynergyLut pattern_lut(uint32_t res) {
  SynergyLut lut;
  lut.resolution = res;
  lut.extent = 1.5f;
  lut.data.resize(2 * res * res);
  for (uint32_t r = 0; r < res; ++r) {
    for (uint32_t c = 0; c < res; ++c) {
      const float u = lut_texel_centre(c, lut.extent, res), v = lut_texel_centre(r, lut.extent, res);
      lut.data[r * res + c] = 2.0f + 3.0f * u - 0.5f * v;
      lut.data[res * res + r * res + c] = std::sin(float(r * 7 + c * 13));
    }
  }
  return lut;
}

TEST(LutSampling, TexelCentresReturnTheStoredValuesExactly) {
  for (uint32_t res : {16u, 32u, 64u, 128u}) {
    const SynergyLut lut = pattern_lut(res);
    for (uint32_t r = 0; r < res; ++r) {
      for (uint32_t c = 0; c < res; ++c) {
        const float u = lut_texel_centre(c, lut.extent, res), v = lut_texel_centre(r, lut.extent, res);
        ASSERT_EQ(lut_texel_coordinate(u, lut.extent, res), float(c));
        ASSERT_EQ(sample_lut(lut, 1, u, v), lut.data[res * res + r * res + c]) << res << " " << r << " " << c;
      }
    }
  }
}

TEST(LutSampling, BilinearIsExactForAPlaneAndClampsAtTheEdge) {
  const SynergyLut lut = pattern_lut(32);
  const float lo = lut_texel_centre(0, 1.5f, 32), hi = lut_texel_centre(31, 1.5f, 32);
  for (int k = 0; k < 1000; ++k) {
    const float u = lo + (hi - lo) * float((k * 37) % 1000) / 999.0f;
    const float v = lo + (hi - lo) * float((k * 91) % 1000) / 999.0f;
    EXPECT_NEAR(sample_lut(lut, 0, u, v), 2.0f + 3.0f * u - 0.5f * v, 2e-6f);
  }
  // Beyond the outer texel centres the value stays at the edge (CLAMP_TO_EDGE).
  EXPECT_FLOAT_EQ(sample_lut(lut, 0, 5.0f, 0.3f), sample_lut(lut, 0, hi, 0.3f));
  EXPECT_FLOAT_EQ(sample_lut(lut, 0, -1.49f, -9.0f), sample_lut(lut, 0, lo, lo));
  EXPECT_FLOAT_EQ(sample_lut(lut, 1, 1e30f, -1e30f), lut.data[32 * 32 + 0 * 32 + 31]);
  EXPECT_TRUE(std::isfinite(sample_lut(lut, 1, std::nanf(""), 0.0f)));
}

}  // namespace
}  // namespace crowdsynth::learn
