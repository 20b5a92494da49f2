#pragma once
// The dynamic-primitive drive of a crowd (the CPU reference of the GPU oscillator and mixing
// passes): one Van der Pol oscillator per source and character (oscillator_network.h), and the
// baked maps f_ij(u, v) of the model's LUT (lut_sampling.h) turning each oscillator's normalized
// state (u, v) = (y / A, y' / (A w0)) into the delayed source value:
//     x_i = m_i + sum_j w_ij f_ij(u_j, v_j)
#include <span>
#include <vector>

#include "anim/oscillator_network.h"
#include "anim/synergy_model.h"

namespace crowdsynth {

// The oscillators' start, shared by the CPU drive and the GPU animation's setup: for character c
// at gait phase phase[c] (cycles) and cadence cadence_hz[c] (> 0), its w0 = 2 pi cadence x the
// LUT's period factor, and every source on the limit cycle's near-sinusoid, y = A cos(2 pi phase),
// y' = -A w0 sin(2 pi phase) (A: the LUT's amplitude; the amplitude settles within ~1 s,
// tools/oscillator_study: median 3 s from arbitrary states). y and ydot hold characters x
// `sources` values (index c * sources + j), w0 one per character; sizes are asserted.
void limit_cycle_start(const SynergyModel& model, std::span<const float> cadence_hz, std::span<const float> phase,
                       int sources, std::span<float> w0, std::span<float> y, std::span<float> ydot);

class OscillatorDrive {
 public:
  // `cadence_hz[c]`: gait cycles per second of character c (its eigenfrequency is
  // 2 pi cadence period_factor, so the limit cycle runs at that cadence); `phase[c]`: starting gait
  // phase in cycles (all sources start on the limit cycle at that phase). graph: between-character
  // coupling (may be null). Throws std::invalid_argument when the model has no LUT or sizes differ.
  OscillatorDrive(const SynergyModel& model, std::span<const float> cadence_hz, std::span<const float> phase,
                  const CouplingGraph* graph = nullptr);

  // Replaces the between-character coupling (null = none); validates the graph
  // (validate_oscillator_network) and keeps the state.
  void set_coupling(const CouplingGraph* graph);
  const CouplingGraph* coupling() const { return graph_; }
  // Advances every oscillator by frame_s seconds in whole substeps of the model's dt.
  void advance(double frame_s);
  // Full DOF vector of character c from blended weights/means (blend_styles). Allocates nothing.
  void mix(int character, std::span<const float> weights, std::span<const float> means,
           std::span<float> dofs) const;
  // Gait phase of character c in cycles [0, 1) (the first source's oscillator phase).
  double phase(int character) const;
  const OscillatorState<float>& state() const { return state_; }
  OscillatorState<float>& state() { return state_; }
  const OscillatorParams& params() const { return params_; }

 private:
  const SynergyModel& model_;
  OscillatorParams params_;
  const CouplingGraph* graph_;
  OscillatorState<float> state_;
  OscillatorWorkspace<float> workspace_;
};

}  // namespace crowdsynth
