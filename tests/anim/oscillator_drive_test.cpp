// The dynamic-primitive drive against the kinematic one: walkers of the committed default model
// driven by Van der Pol oscillators and the baked maps must pose like the ideal phase-driven
// mixing at the oscillators' phase, keep the style's cadence, and give the same frames however
// the time is cut into frames.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "anim/oscillator_drive.h"
#include "anim/synergy_mixing.h"
#include "io/model_file.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

SynergyModel default_model() { return load_model(test::source_dir() / "assets" / "default_model.csm"); }

// Joint-angle difference between the drives, in degrees (RMS and max over rotation DOFs), after
// the oscillators have settled on their limit cycle.
TEST(OscillatorDrive, PosesLikeThePhaseDriveAtTheOscillatorPhase) {
  const SynergyModel m = default_model();
  ASSERT_GT(m.lut.resolution, 0u) << "the default model must carry its baked maps";
  const size_t learned = m.learned_count();
  const int styles = static_cast<int>(m.styles.size());
  std::vector<float> cadence, phase;
  for (int s = 0; s < styles; ++s) {
    cadence.push_back(1.0f / m.styles[s].cycle_duration);
    phase.push_back(0.13f * s);
  }
  OscillatorDrive drive(m, cadence, phase);
  // The maps were trained against the cycle fraction phi (time since the y maximum / period),
  // which is not theta / 2 pi along a Van der Pol cycle; measure phi the same way: the time of
  // each character's last theta = 0 crossing (interpolated between 1/240 s steps).
  const double dt = 1.0 / 240.0;
  std::vector<double> last_theta(styles), crossing(styles, -1.0);
  double t = 0.0;
  for (int s = 0; s < styles; ++s) last_theta[s] = drive.phase(s);
  std::vector<float> w(learned * m.sources), mean(learned), a(m.dofs.size()), b(m.dofs.size());
  std::vector<double> times(m.sources);
  double sum2 = 0.0, worst = 0.0;
  int n = 0;
  for (int step = 0; step < 8 * 240; ++step) {
    drive.advance(dt);
    t += dt;
    for (int s = 0; s < styles; ++s) {
      const double p = drive.phase(s);
      if (p < last_theta[s] - 0.5) crossing[s] = t - dt * p / (p + 1.0 - last_theta[s]);
      last_theta[s] = p;
    }
    if (t < 4.0 || step % 8) continue;  // settle (oscillator_study: 95th percentile 4.3 s), then sample
    for (int s = 0; s < styles; ++s) {
      if (crossing[s] < 3.0) continue;
      std::vector<float> blend(styles, 0.0f);
      blend[s] = 1.0f;
      blend_styles(m, blend, w, mean);
      drive.mix(s, w, mean, a);
      const double phi = std::fmod((t - crossing[s]) * cadence[s], 1.0);
      for (double& st : times) st = phi * m.samples;
      mix_sources(m, w, mean, times, b);
      for (size_t d = 0; d < m.dofs.size(); ++d) {
        if (m.dofs[d].kind == DofKind::RootHeight) continue;
        const double e = std::abs(a[d] - b[d]) * 180.0 / 3.14159265358979;
        sum2 += e * e;
        worst = std::max(worst, e);
        ++n;
      }
    }
  }
  ASSERT_GT(n, 1000);
  const double rms = std::sqrt(sum2 / n);
  // Measured on the default model (LUT 32x32): RMS 0.29 deg, max 5.9 deg over 4 s of every
  // style. The max comes from the SVR fit (tools/lut_study: held-out max 2-3.8 deg per map) on
  // the DOFs with the largest weights; the bounds leave a 2x margin.
  std::printf("oscillator vs phase drive: RMS %.3f deg, max %.3f deg\n", rms, worst);
  EXPECT_LT(rms, 0.6) << "max " << worst;
  EXPECT_LT(worst, 12.0);
}

TEST(OscillatorDrive, KeepsTheStyleCadence) {
  const SynergyModel m = default_model();
  const float cadence[1] = {1.0f / m.styles[0].cycle_duration};
  const float phase[1] = {0.0f};
  OscillatorDrive drive(m, cadence, phase);
  drive.advance(5.0);
  // Count phase wraps over 20 s.
  double last = drive.phase(0);
  int wraps = 0;
  for (int i = 0; i < 20 * 240; ++i) {
    drive.advance(1.0 / 240.0);
    const double p = drive.phase(0);
    if (p < last - 0.5) ++wraps;
    last = p;
  }
  EXPECT_NEAR(wraps, 20.0 * cadence[0], 1.0) << "cycles in 20 s at " << cadence[0] << " Hz";
}

TEST(OscillatorDrive, FrameCutDoesNotChangeTheState) {
  const SynergyModel m = default_model();
  const float cadence[2] = {0.9f, 1.1f};
  const float phase[2] = {0.2f, 0.7f};
  OscillatorDrive a(m, cadence, phase), b(m, cadence, phase);
  for (int i = 0; i < 30; ++i) a.advance(1.0 / 30.0);
  for (int i = 0; i < 60; ++i) b.advance(1.0 / 60.0);
  EXPECT_EQ(a.state().y, b.state().y);
  EXPECT_EQ(a.state().ydot, b.state().ydot);
}

TEST(OscillatorDrive, ModelWithoutLutIsRejected) {
  SynergyModel m = default_model();
  m.lut = SynergyLut{};
  const float cadence[1] = {1.0f}, phase[1] = {0.0f};
  EXPECT_THROW(OscillatorDrive(m, cadence, phase), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth
