#pragma once
// A crowd walking on the learned synergy model. Two drives:
// - Phase (kinematic): every source runs at the style's cadence,
//   x_i = m_i + sum_j w_ij s_j(phase * T - tau_ij): the model's ideal map from phase to pose.
// - Oscillators (dynamic primitives, the default when the model has a LUT): one Van der Pol
//   oscillator per source (OscillatorDrive), x_i = m_i + sum_j w_ij f_ij(u_j, v_j) through the
//   baked maps; tested against the phase drive.
// The root moves along the style's speed and curvature (foot-contact locomotion comes with the
// crowd behaviour).
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "anim/oscillator_drive.h"
#include "anim/skinned_mesh.h"
#include "anim/synergy_model.h"
#include "shared/render_layout.h"

namespace crowdsynth {

struct SynergyWalker {
  glm::vec2 start{0.0f};        // metres, ground plane (x, z)
  float heading = 0.0f;         // radians, 0 = +Z, counter-clockwise seen from above
  float phase = 0.0f;           // gait phase at t = 0, cycles
  std::vector<float> blend;     // one weight per model style
  bool follow_curvature = false;  // turn at the style's curvature (else walk straight)
  glm::vec4 tint_upper{1.0f};
  glm::vec4 tint_lower{1.0f};
};

class SynergyCrowd {
 public:
  // Throws std::invalid_argument for an empty crowd, a walker whose blend has the wrong size, or
  // a mesh not bound to the model's skeleton.
  enum class Drive { Phase, Oscillators };
  SynergyCrowd(const SynergyModel& model, const SkinnedMesh& mesh, std::vector<SynergyWalker> walkers,
               Drive drive = Drive::Phase);

  int count() const { return static_cast<int>(walkers_.size()); }
  int joint_count() const { return model_.skeleton.joint_count(); }
  const SynergyModel& model() const { return model_; }
  const OscillatorDrive* drive() const { return drive_.get(); }

  // Skin matrices of every walker at time t (seconds); returns the centroid of the roots. With
  // the oscillator drive, t must not decrease between calls (the oscillators advance to t).
  // Allocates nothing.
  glm::vec3 evaluate(double t, std::span<gpu::SkinMatrix> out);
  // Advances the oscillators to time t (no-op for the phase drive).
  void advance_to(double t);
  // Local rotations and root transform of walker i at time t (for tests and export); with the
  // oscillator drive, at the time of the last advance_to.
  void pose(int walker, double t, std::span<glm::quat> local_rotations, glm::mat4& root_transform,
            glm::vec3& root_translation);
  void write_instances(std::span<gpu::InstanceData> out) const;

 private:
  struct Derived {
    std::vector<float> weights, means;  // blended
    float cycle_duration, speed, yaw_rate;
  };
  const SynergyModel& model_;
  std::unique_ptr<OscillatorDrive> drive_;
  double drive_time_ = 0.0;
  std::vector<glm::mat4> inverse_bind_;
  std::vector<SynergyWalker> walkers_;
  std::vector<Derived> derived_;
  // Scratch (sized once).
  std::vector<float> dofs_;
  std::vector<double> source_time_;
  std::vector<glm::quat> rotations_;
  std::vector<glm::vec3> translations_;
  std::vector<glm::mat4> world_;
};

// A grid of `count` walkers heading +Z, styles assigned round-robin from `styles` (indices into
// the model), seeded phases and clothing tints.
std::vector<SynergyWalker> synergy_grid(const SynergyModel& model, int count, const std::vector<int>& styles,
                                        uint64_t seed, float spacing = 1.6f);

}  // namespace crowdsynth
