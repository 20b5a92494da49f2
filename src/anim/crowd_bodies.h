#pragma once
// Who wears which body: the character types of a crowd (the canonical skeleton with a type's bone
// lengths and inverse bind matrices, see retarget.h) and, per character, its type and size.
// Shared by CpuCrowdAnimation and GpuCrowdAnimation (shaders/anim_fk.comp), which pose each
// character with its type's table; the renderer draws type t with mesh t.
//
// Size variety: a character of height scale h and width scale w is scaled about its ground point
// in its heading frame by diag(h w, h, h) (lateral, up, forward) after FK. Its feet therefore stay
// on the ground, its stride (and the foot feedback the simulation walks it with) grows with h, and
// its stance threshold is scaled by h too, so contacts match its scaled ankles.
#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "anim/skeleton.h"
#include "anim/skinned_mesh.h"

namespace crowdsynth {

struct CharacterControl;

struct BodyType {
  Skeleton skeleton;  // canonical names/parents; offsets = the type's bone lengths
  std::vector<glm::mat4> inverse_bind;  // one per canonical joint (the type's mesh binding)
  float root_height_scale = 1.0f;       // animated root height h -> scale h + offset
  float root_height_offset = 0.0f;      // metres
  // Per foot (left, right): the back of the sole's heel in the ankle's rest frame, (y, z) on the
  // foot's midline (x = y < 0: below the ankle; z < 0: behind it), metres, which the ground
  // contact keeps out of the floor (anim/leg_ik.h: clear_foot); x = 0: none. And the front of the
  // sole, the same way in the ball's rest frame (x < 0: below the ball).
  std::array<glm::vec2, 2> heel{};
  std::array<glm::vec2, 2> toe{};
};

struct CharacterBody {
  uint32_t type = 0;          // index into CrowdBodies::types (and the renderer's meshes)
  float height_scale = 1.0f;  // uniform size factor (> 0)
  float width_scale = 1.0f;   // extra lateral factor (> 0)
};

struct CrowdBodies {
  std::vector<BodyType> types;
  std::vector<CharacterBody> characters;  // one per character

  // Throws std::invalid_argument when there are no types, a type's skeleton differs from
  // `canonical` in joint count or parents, inverse_bind has the wrong size, a heel or toe is not
  // finite or above its joint, a character's type is out of range, its scales are not positive
  // and finite, or characters.size() != count.
  void validate(const Skeleton& canonical, size_t count) const;
};

// One type (the canonical skeleton with `inverse_bind`, no heels or toes) worn by `count` characters at
// scale 1.
CrowdBodies uniform_bodies(const Skeleton& canonical, std::span<const glm::mat4> inverse_bind,
                           size_t count);
// A mesh bound to `canonical` in its rest pose (the procedural humanoid, anim/humanoid_mesh.h) as
// a body type: its heels and toes fitted to the mesh's soles (anim/retarget.h: fit_sole_points),
// which the ground contact keeps out of the floor. The skeleton stays `canonical` (the model's,
// as the exports write it).
BodyType mesh_body_type(const Skeleton& canonical, const SkinnedMesh& mesh);
// `type` worn by `count` characters at scale 1.
CrowdBodies uniform_bodies(BodyType type, size_t count);

// The world-space size transform of a character standing at `control` (identity at scale 1):
// translate(ground) * rotateY(heading) * diag(h w, h, h) * rotateY(-heading) * translate(-ground).
glm::mat4 body_scale_matrix(const CharacterControl& control, const CharacterBody& body);
// The inverse of body_scale_matrix on the ground: the point (x, z) of the unscaled pose that the
// size moves to `world` (x, z). `world` itself for a body of scale 1.
glm::vec2 body_unscaled_ground(const CharacterControl& control, const CharacterBody& body, glm::vec2 world);

// A type's root height and stance threshold for the animated canonical root height `height`
// and canonical stance height `stance`, for one character (scaled by its height_scale).
inline float body_root_height(const BodyType& t, float height) {
  return t.root_height_scale * height + t.root_height_offset;
}
inline float body_stance_height(const BodyType& t, const CharacterBody& b, float stance) {
  return (t.root_height_scale * stance + t.root_height_offset) * b.height_scale;
}

}  // namespace crowdsynth
