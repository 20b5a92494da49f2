#include "anim/oscillator_drive.h"

#include <cassert>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "anim/lut_sampling.h"

namespace crowdsynth {

OscillatorDrive::OscillatorDrive(const SynergyModel& model, std::span<const float> cadence_hz,
                                 std::span<const float> phase, const CouplingGraph* graph)
    : model_(model),
      params_(model.oscillator),
      graph_(graph),
      state_(static_cast<int>(cadence_hz.size()), static_cast<int>(model.sources), model.oscillator.w0),
      workspace_(static_cast<int>(cadence_hz.size()), static_cast<int>(model.sources)) {
  if (model.lut.resolution == 0) throw std::invalid_argument("the model has no baked lookup table (LUTS section)");
  if (phase.size() != cadence_hz.size()) throw std::invalid_argument("one phase per character is needed");
  for (float cadence : cadence_hz)
    if (!(cadence > 0.0f)) throw std::invalid_argument("cadence must be > 0");
  limit_cycle_start(model, cadence_hz, phase, state_.sources, state_.w0, state_.y, state_.ydot);
  validate_oscillator_network(state_, params_, graph_, workspace_);
}

void limit_cycle_start(const SynergyModel& model, std::span<const float> cadence_hz, std::span<const float> phase,
                       int sources, std::span<float> w0, std::span<float> y, std::span<float> ydot) {
  const size_t characters = cadence_hz.size();
  assert(phase.size() == characters && w0.size() == characters);
  assert(y.size() == characters * size_t(sources) && ydot.size() == y.size());
  const double A = model.lut.amplitude;
  for (size_t c = 0; c < characters; ++c) {
    const double w = 2.0 * std::numbers::pi * cadence_hz[c] * model.lut.period_factor;
    w0[c] = static_cast<float>(w);
    const double theta = 2.0 * std::numbers::pi * phase[c];
    for (size_t j = 0; j < size_t(sources); ++j) {
      y[c * size_t(sources) + j] = static_cast<float>(A * std::cos(theta));
      ydot[c * size_t(sources) + j] = static_cast<float>(-A * w * std::sin(theta));
    }
  }
}

void OscillatorDrive::set_coupling(const CouplingGraph* graph) {
  validate_oscillator_network(state_, params_, graph, workspace_);
  graph_ = graph;
}

void OscillatorDrive::advance(double frame_s) { oscillator_advance(state_, params_, graph_, workspace_, frame_s); }

void OscillatorDrive::mix(int c, std::span<const float> weights, std::span<const float> means,
                          std::span<float> dofs) const {
  const int n = state_.sources;
  const float A = model_.lut.amplitude;
  const float w0 = state_.w0[c];
  float u[64], v[64];
  for (int j = 0; j < n; ++j) {
    u[j] = state_.y[size_t(c) * n + j] / A;
    v[j] = state_.ydot[size_t(c) * n + j] / (A * w0);
  }
  size_t learned = 0;
  for (size_t d = 0; d < model_.dofs.size(); ++d) {
    const DofChannel& ch = model_.dofs[d];
    if (!ch.learned) {
      dofs[d] = ch.fill;
      continue;
    }
    float x = means[learned];
    for (int j = 0; j < n; ++j) {
      const uint32_t layer = static_cast<uint32_t>(learned * n + j);
      x += weights[layer] * sample_lut(model_.lut, layer, u[j], v[j]);
    }
    dofs[d] = x;
    ++learned;
  }
}

double OscillatorDrive::phase(int c) const {
  const size_t k = size_t(c) * state_.sources;
  double theta = oscillator_phase(state_.y[k], state_.ydot[k], state_.w0[c]);
  double p = theta / (2.0 * std::numbers::pi);
  return p - std::floor(p);
}

}  // namespace crowdsynth
