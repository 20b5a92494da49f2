#pragma once
// The learned synergy model as the runtime sees it (read from the model file, src/io/model_file.h):
//     x^s_i(t) = m^s_i + sum_j w^s_ij s_j(t - tau_ij)
// for every learned DOF i and style s, with sources s_j and delays tau_ij shared by all styles.
// A DOF is one component of a joint's rotation vector relative to the canonical rest pose, the
// root height, or the heading-relative root rotation (see DofKind). Dropped (near-constant) DOFs
// keep a fixed value.
#include <cstdint>
#include <string>
#include <vector>

#include "anim/oscillator_network.h"
#include "anim/skeleton.h"

namespace crowdsynth {

enum class DofKind : uint8_t {
  RootHeight = 0,    // metres above the floor
  RootRotation = 1,  // rotation vector of the pelvis in the heading frame, component `axis`
  JointRotation = 2, // rotation vector of joint `joint`'s local rotation, component `axis`
};

struct DofChannel {
  DofKind kind = DofKind::JointRotation;
  int32_t joint = 0;     // skeleton index (the pelvis for RootRotation/RootHeight)
  uint8_t axis = 0;      // 0, 1, 2 = x, y, z of the rotation vector
  bool learned = true;   // false: constant `fill`
  float fill = 0.0f;     // value of a dropped DOF (its mean over the data)
};

struct SynergyStyle {
  std::string name;
  float cycle_duration = 1.0f;   // seconds per gait cycle (left heel strike to left heel strike)
  float speed = 1.2f;            // metres per second at that cadence
  float curvature = 0.0f;        // heading change per cycle, degrees (+ = left)
  // Foot contact windows as phases of the cycle in [0, 1) (start may exceed end: wraps).
  float left_contact_begin = 0.0f, left_contact_end = 0.6f;
  float right_contact_begin = 0.5f, right_contact_end = 0.1f;
  std::vector<float> means;      // learned DOFs
  std::vector<float> weights;    // learned DOFs x sources, row-major
};

// Baked maps f_ij(y / A, y' / (A w0)) -> s_j(t - tau_ij): one resolution x resolution layer per
// (learned DOF i, source j), layer index i * sources + j, row-major, over [-extent, extent]^2.
struct SynergyLut {
  uint32_t resolution = 0;   // 0: no LUT in the file
  float extent = 1.5f;
  float amplitude = 2.0f;    // A: max |y| on the oscillator's limit cycle (normalizes u = y / A)
  float period_factor = 1.0f;  // limit-cycle period x w0 / (2 pi): the cadence is w0 / (2 pi factor)
  std::vector<float> data;
};

// The oscillator substep a model may hold, seconds: [kMinOscillatorDt, kMaxOscillatorDt) (reasons
// in synergy_model.cpp's validate).
inline constexpr double kMinOscillatorDt = 1e-4, kMaxOscillatorDt = 0.1;

struct SynergyModel {
  Skeleton skeleton;                 // canonical skeleton, metres
  std::vector<DofChannel> dofs;      // every DOF, learned or fixed
  uint32_t sources = 0;              // n
  uint32_t samples = 0;              // T, samples per cycle of each source
  std::vector<float> source_samples; // n x T, row-major
  std::vector<float> delays;         // learned DOFs x n, in samples (tau > 0 delays the source)
  std::vector<SynergyStyle> styles;
  OscillatorParams oscillator;       // Van der Pol parameters (w0 = the default eigenfrequency)
  SynergyLut lut;
  std::string provenance_json;       // clips, learner version, VAF, ...

  size_t learned_count() const;
  // Index of the style named `name`, or -1.
  int find_style(const std::string& name) const;
  // Throws InputError naming the field when sizes disagree, values are not finite, or indices are
  // out of range (used by the loader and before writing). `source` names the file in messages.
  void validate(const std::string& source) const;
};

}  // namespace crowdsynth
