#pragma once
// The contract between the crowd simulation (src/crowd, which steers) and the animation of the
// characters (which walks), and the CPU reference implementation of the animation.
//
// Per step the simulation writes, for every character, a CharacterControl (where the root is,
// where it faces, at what cadence it walks) and a row of style blend weights; the animation
// advances the character's oscillators by the step, mixes the learned sources into joint angles,
// runs forward kinematics in the character's heading frame, places the result at the control's
// root transform and skins it. It reports back, per character, the feet in the heading frame and
// which of them are in stance (CharacterFeedback): the simulation moves the root so that a stance
// foot stays put (foot-contact locomotion). The GPU implementation (src/gpu) reports the feedback
// of a step one step late; the CPU one right away.
//
// Heading frame: origin on the ground under the root (the control's position), +Z = the
// heading, +Y up, metres. A character's world transform is translate(position.x, 0, position.y)
// * rotateY(heading) applied to the heading frame.
#include <cmath>
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "anim/crowd_bodies.h"
#include "anim/leg_ik.h"
#include "anim/oscillator_drive.h"
#include "anim/synergy_crowd.h"
#include "anim/synergy_model.h"
#include "shared/render_layout.h"

namespace crowdsynth {

// A planted foot held in place (foot-contact locomotion, crowd/foot_locomotion.h): the leg's hip
// and knee turn so that the ankle's ground point moves to lerp(posed ankle, target, weight), its
// height and the foot's world orientation kept (anim/leg_ik.h: plant_foot). Weight 0: the pose as
// the model makes it. An unplanted foot may instead carry a swing clearance: with `clear` > 0 the
// foot is turned toe up about its ankle so that its toe stays above the ground (anim/leg_ik.h:
// clear_foot; the model's CMU styles bring a landing foot down toe first while it still swings
// forwards). A foot is planted or cleared, never both.
struct FootPlant {
  glm::vec2 target{0.0f};  // world (x, z), metres
  float weight = 0.0f;     // in [0, 1]
  float clear = 0.0f;      // in [0, 1]; 0 while weight is 1 (above 0 while a plant is let go)
};

struct CharacterControl {
  glm::vec2 position{0.0f};  // ground point (x, z) under the root, metres
  float heading = 0.0f;      // radians, 0 = +Z, counter-clockwise seen from above
  float cadence_hz = 1.0f;   // gait cycles per second (> 0): sets the oscillators' w0
  // Stride amplitude in [0, 1]: the sources' share of the joint angles, x = means + gait x
  // (sum w f); 1 = the style's walk, 0 = standing in the style's mean pose (a walker that stops).
  float gait = 1.0f;
  FootPlant plant[2];  // left, right
};

// The contract of a control written into CrowdAnimation::controls(): cadence_hz > 0, gait in
// [0, 1], plant weights and clearances in [0, 1] (not both above 0) and plant targets finite. Its writers keep it (the simulation computes valid values, a recording's reader refuses
// others with an InputError naming the file), so the per-frame steps only assert it.
inline bool valid_plant(const FootPlant& p) {
  return p.weight >= 0.0f && p.weight <= 1.0f && p.clear >= 0.0f && p.clear <= 1.0f &&
         (p.weight == 0.0f || p.clear == 0.0f) && std::isfinite(p.target.x) && std::isfinite(p.target.y);
}
inline bool valid_control(const CharacterControl& c) {
  return c.cadence_hz > 0.0f && c.gait >= 0.0f && c.gait <= 1.0f && valid_plant(c.plant[0]) && valid_plant(c.plant[1]);
}

enum : uint32_t {
  kLeftStance = 1u,   // CharacterFeedback::contacts: the left foot is planted
  kRightStance = 2u,  // the right foot is planted
};

struct CharacterFeedback {
  // The ankles as the model poses them, before the foot plants (CharacterControl::plant): what
  // the locomotion reads the gait from.
  glm::vec3 left_foot{0.0f};   // left ankle (canonical joint "lfoot") in the heading frame
  glm::vec3 right_foot{0.0f};  // right ankle ("rfoot")
  // The ankles' ground points (x, z) as drawn (the plants applied), heading frame: what the slip
  // metrics measure. A plant keeps the ankle's height.
  glm::vec2 left_drawn{0.0f};
  glm::vec2 right_drawn{0.0f};
  float phase = 0.0f;          // gait phase, cycles in [0, 1) (0 = left heel strike)
  uint32_t contacts = 0;       // kLeftStance | kRightStance
};

// Foot contact rule shared by the CPU and GPU animations: a foot is in stance while its ankle is
// lower than `stance_height` above the ground. contact_rule() measures the ankle heights of the
// model's first style over one phase-driven cycle and sets stance_height so that each foot is in
// stance for about the share of the cycle the style's contact windows give.
// ankle_height: the median ankle height of the stance samples (a planted foot's ankle above the
// ground, what retarget_character lines characters' ankles up with).
struct ContactRule {
  float stance_height = 0.12f;  // metres
  float ankle_height = 0.08f;   // metres
};
ContactRule contact_rule(const SynergyModel& model);

// Per style: how far (metres, canonical root-height units) the root must rise so that the most
// sunken ankle or toe joint of the style's mean pose (stride amplitude 0, CharacterControl::gait)
// is at its planted height when walking (ankle: rule.ankle_height; toe: that plus its rest offset
// from the ankle, a planted foot lying flat along its rest direction). The mean of a gait cycle bends the
// knees more than a stance leg: its ankles sit 5.5 to 8.8 cm up where a planted ankle is at
// 8.3 cm (default model), so a walker that stopped stood up to 2.8 cm in the floor. A character
// at gait g gets (1 - g) x the blend of these added to its root height (CPU and GPU alike). Zero
// for a model without a root-height DOF.
std::vector<float> standing_root_offsets(const SynergyModel& model, const ContactRule& rule);

// The starting inputs of a crowd animation: controls (cadence from each walker's blended style),
// blend rows, phases and clothing tints, from a list of walkers (e.g. synergy_grid).
struct CrowdStart {
  std::vector<CharacterControl> controls;
  std::vector<float> blends;  // controls.size() x model styles
  std::vector<float> phase;
  std::vector<gpu::InstanceData> tints;
};
CrowdStart crowd_start(const SynergyModel& model, std::span<const SynergyWalker> walkers);

// `strength` if it is a finite number in [0, 1], else std::invalid_argument naming it.
float checked_coupling_strength(float strength);

class CrowdAnimation {
 public:
  virtual ~CrowdAnimation() = default;
  virtual int count() const = 0;
  virtual int style_count() const = 0;
  // Inputs of the next step, written by the simulation before step(); each must be a
  // valid_control (asserted: step() neither checks nor throws).
  virtual std::span<CharacterControl> controls() = 0;
  // count() x style_count() blend weights, row per character (>= 0; normalized by the animation,
  // all zero = style 0).
  virtual std::span<float> blends() = 0;
  // Between-character coupling of the oscillators (null = none). The graph must outlive its use
  // and have count() nodes; call again after changing it.
  virtual void set_coupling(const CouplingGraph* graph) = 0;
  // Multiplies every coupling weight (1 where the graph has none) by `strength`, a finite
  // number in [0, 1] (std::invalid_argument otherwise), from the next step on; 1 until set. For
  // a coupling that fades in: cheap, no graph upload, no wait for the GPU.
  virtual void set_coupling_strength(float strength) = 0;
  // Advances the oscillators by dt seconds (whole substeps of the model's dt, see
  // oscillator_advance) and poses every character at its control. Allocates nothing and throws
  // nothing (tests/anim/per_frame_allocation_test.cpp).
  virtual void step(double dt) = 0;
  virtual std::span<const CharacterFeedback> feedback() const = 0;
};

// CPU reference: OscillatorDrive + blend_styles + pose_from_dofs + forward_kinematics + skinning.
class CpuCrowdAnimation final : public CrowdAnimation {
 public:
  // `phase[c]`: starting gait phase of character c (cycles); its cadence starts at the cadence of
  // its control. Throws std::invalid_argument when the model has no LUT, the mesh is not bound to
  // the model's skeleton (inverse_bind size) or the sizes differ.
  CpuCrowdAnimation(const SynergyModel& model, std::span<const glm::mat4> inverse_bind,
                    std::span<const CharacterControl> controls, std::span<const float> blends,
                    std::span<const float> phase);
  // The same with several body types and per-character sizes (crowd_bodies.h); `bodies` must
  // validate against the model's skeleton (std::invalid_argument otherwise).
  CpuCrowdAnimation(const SynergyModel& model, const CrowdBodies& bodies, std::span<const CharacterControl> controls,
                    std::span<const float> blends, std::span<const float> phase);

  int count() const override { return static_cast<int>(controls_.size()); }
  int style_count() const override { return static_cast<int>(model_.styles.size()); }
  std::span<CharacterControl> controls() override { return controls_; }
  std::span<float> blends() override { return blends_; }
  // The controls and blend rows of the last step, read-only (metrics).
  std::span<const CharacterControl> controls() const { return controls_; }
  std::span<const float> blends() const { return blends_; }
  void set_coupling(const CouplingGraph* graph) override;
  void set_coupling_strength(float strength) override;
  void step(double dt) override;
  std::span<const CharacterFeedback> feedback() const override { return feedback_; }

  const SynergyModel& model() const { return model_; }
  // The body types and per-character types and sizes it poses with (crowd_bodies.h).
  const CrowdBodies& bodies() const { return bodies_; }
  const OscillatorDrive& drive() const { return drive_; }
  OscillatorDrive& drive() { return drive_; }
  // Results of the last step: count() x joints skin matrices (world * inverse bind), the full
  // DOF vectors (count() x model.dofs.size()) and world joint matrices (count() x joints,
  // including the body's size transform).
  std::span<const gpu::SkinMatrix> skin_matrices() const { return skins_; }
  std::span<const float> dofs() const { return dofs_; }
  std::span<const glm::mat4> world_joints() const { return world_; }
  const ContactRule& rule() const { return rule_; }

 private:
  void pose_character(int c);
  // Hands the drive the graph, or its copy with scaled weights while the strength is below 1.
  void apply_coupling();

  const SynergyModel& model_;
  CrowdBodies bodies_;
  std::vector<CharacterControl> controls_;
  std::vector<float> blends_;
  OscillatorDrive drive_;
  ContactRule rule_;
  std::vector<float> standing_;  // standing_root_offsets, per style
  int root_height_dof_ = -1;     // index into the DOFs, -1: none
  int left_foot_ = -1, right_foot_ = -1;
  LegJoints legs_[2];           // left, right: the plants' legs
  std::vector<int> below_[2];   // joints_below each ankle
  ToePoints toes_[2];           // the swing clearance's ball and toe tip per foot
  std::vector<CharacterFeedback> feedback_;
  std::vector<gpu::SkinMatrix> skins_;
  std::vector<float> dofs_;
  std::vector<glm::mat4> world_;
  // Scratch (sized once).
  std::vector<float> weights_, means_;
  std::vector<glm::quat> rotations_;
  std::vector<glm::vec3> translations_;
  const CouplingGraph* coupling_ = nullptr;
  CouplingGraph scaled_;  // coupling_ with every weight times coupling_strength_
  bool scaled_stale_ = true;  // scaled_'s offsets and neighbours predate the last set_coupling
  float coupling_strength_ = 1.0f;
};

}  // namespace crowdsynth
