#pragma once
// The starting state of a scene's characters: where each stands (the group's placement
// pattern), where it faces, its style blend, gait phase, cadence, whom it follows and its
// clothing tints. Deterministic: one seeded generator per group, drawn in character order.
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "anim/crowd_animation.h"
#include "anim/synergy_model.h"
#include "crowd/scene.h"

namespace crowdsynth {

struct CrowdSetup {
  std::vector<CharacterControl> controls;  // start position, heading, cadence
  std::vector<float> blends;               // count x styles
  std::vector<float> phase;                // gait phase, cycles
  std::vector<int> group_of;
  std::vector<int> index_in_group;
  std::vector<float> cadence_factor;       // per character jitter factor on the style cadence
  std::vector<int> leader;                 // -1: none
  std::vector<glm::vec2> formation;        // follow_leader: offset from the leader, leader's heading frame
  std::vector<glm::vec4> tint_upper, tint_lower;
  // Style jitter (SceneGroup::style_jitter): the character's own blend is (1 - amount) x the
  // group's + amount x style `jitter_style` (-1 and 0: none).
  std::vector<int> jitter_style;
  std::vector<float> jitter_amount;
  int count() const { return int(controls.size()); }
};

// Throws InputError (naming the scene file and group) for a placement that cannot hold its
// characters (e.g. a random rectangle too small for the count at 2 body radii).
CrowdSetup make_crowd_setup(const Scene& scene, const SynergyModel& model);

// Metres across the starting formation: the larger side of the box around the characters'
// starting positions, at least 2 (the framing of crowd_overview_camera and the scene cameras).
float formation_extent(const CrowdSetup& setup);

// Cadence (Hz) of a style blend: 1 / the blend-weighted cycle duration.
float blend_cadence(const SynergyModel& model, std::span<const float> blend);
// Metres per gait cycle of a style blend (weights as given): sum of weight x style speed x cycle
// duration; times the cadence and the stride amplitude, a walker's planned speed.
float blend_stride(const SynergyModel& model, std::span<const float> blend);

// The group's base style blend at time t: its `blend`, changed by its emotion keys (linear over
// each key's `over` seconds). out has one entry per style.
void emotion_blend(const SceneGroup& group, double t, std::span<float> out);

}  // namespace crowdsynth
