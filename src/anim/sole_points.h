#pragma once
// The soles of a skinned character: per foot the few mesh vertices that move with the foot and
// toe joints, skinned on their own so that metrics can measure where the mesh touches the
// ground (not the ankle joint) for a whole crowd every step.
//
// Which vertices: those whose weights on the foot joint ("lfoot"/"rfoot") and its toe joint
// ("ltoes"/"rtoes") sum to at least kSoleWeightShare and that lie below the ankle in the bind
// pose (the shoe of the procedural humanoid, the boot of a glTF character). The toe point is the
// mean of the subset's vertices in front of the toe joint (its bind position), or of the front
// quarter of the subset when no vertex lies there.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "anim/skeleton.h"
#include "anim/skinned_mesh.h"
#include "shared/render_layout.h"

namespace crowdsynth {

struct SolePoints {
  // Per foot (0 left, 1 right), structure of arrays over the chosen vertices.
  std::array<std::vector<glm::vec3>, 2> position;  // bind pose, metres
  std::array<std::vector<glm::u16vec4>, 2> joints;
  std::array<std::vector<glm::vec4>, 2> weights;
  std::array<std::vector<uint8_t>, 2> is_toe;      // 1: enters the toe point
  std::array<glm::vec3, 2> bind_foot_direction{};  // bind toe joint - bind ankle (unit)
  std::array<int, 2> foot_joint{-1, -1};
};

// One character's soles in one pose (world metres, Y up).
struct SoleSample {
  std::array<float, 2> lowest{};      // y of the lowest sole vertex
  std::array<glm::vec3, 2> toe{};     // toe point
  std::array<float, 2> pitch_deg{};   // foot pitch from its bind direction, toe up > 0
};

// Picks the sole vertices of `mesh` (bound to `skeleton`, which must have lfoot/rfoot; the toe
// joints are optional). Throws std::invalid_argument when a foot joint is missing or a foot has
// no vertex that qualifies.
SolePoints make_sole_points(const SkinnedMesh& mesh, const Skeleton& skeleton);

// Skins the sole points with `skin` (one matrix per joint: world * inverse bind, as
// CpuCrowdAnimation::skin_matrices). Allocates nothing.
void skin_sole_points(const SolePoints& soles, std::span<const gpu::SkinMatrix> skin, SoleSample& out);

}  // namespace crowdsynth
