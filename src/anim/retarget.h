#pragma once
// Retargeting the model's canonical skeleton onto a character's own skeleton (e.g. a glTF
// character): the character is re-bound to the canonical joints, so the canonical animation
// (DOFs -> FK over the canonical topology, on the CPU or the GPU FK pass) drives it unchanged.
//
// Why re-bind instead of a per-character joint table: the FK pass keeps the canonical skeleton in
// registers with its parents as specialization constants (shaders/anim_fk.comp), and the vertex
// shader skins from one skin matrix per canonical joint. Baking the character's skin weights onto
// the canonical joints keeps both passes as they are; what differs per character type is only
// data: the canonical joints' offsets (the character's bone lengths) and inverse bind matrices
// (which carry the rest-pose alignment), one table per type (CrowdBodies).
//
// The maths, for a canonical joint c driven by character joint k(c) with rest position r(c):
//  - Rest alignment A(c): the rotation taking the character's bone from c to its one mapped child
//    d onto the canonical bone direction (so a T-posed character follows a motion authored on an
//    arms-down rest pose); identity for joints with several mapped children (pelvis, chest);
//    a leaf (hand, toe, head) takes its mapped parent's alignment. The ankles ("lfoot",
//    "rfoot") only turn about the vertical (the horizontal part of the bone onto the canonical
//    one's; identity without a mapped ball): both rest poses stand with their soles flat, so a
//    foot bone pointing down to the ball (the Knight's, 46 degrees) keeps its sole flat instead
//    of being tilted toe up by that angle.
//  - Bone lengths: for each mapped joint d below its nearest mapped canonical ancestor a, the
//    canonical offsets on the path a..d are rotated and scaled so they add up to
//    A(a) (r(d) - r(a)): the posed character's joints land exactly where its own rest bones put
//    them, and |P(d) - P(a)| = |r(d) - r(a)| in every pose. Unmapped joints below a mapped leaf
//    are scaled by their parent's factor.
//  - Skin: a vertex of character joint k moves with the canonical joint of k, of its nearest
//    mapped ancestor (joints not in the map follow their mapped parent rigidly), or the root;
//    inverse_bind[c] = A(c) * translate(-r(c)), so skin = world(c) * A(c) * (v - r(c)).
//  - Root height: the animated pelvis height h becomes s h + o with s = (character root-to-ankle
//    drop) / (canonical drop) and o = a_char - s a_canon, where a_* are the ankle heights above
//    the ground of a planted foot: a standing canonical pose puts the character's ankles at its
//    own rest ankle height, so its feet stay on the ground.
#include <array>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "anim/skeleton.h"
#include "anim/skinned_mesh.h"

namespace crowdsynth {

// Canonical joint name -> character joint name (assets/characters/*.json, docs/characters.md).
struct JointMap {
  std::vector<std::pair<std::string, std::string>> pairs;  // (canonical, character)
};

// A character bound to the canonical skeleton.
struct RetargetedBody {
  Skeleton skeleton;  // canonical names and parents, offsets with the character's lengths
  SkinnedMesh mesh;   // the character's mesh (its rest pose), joints = canonical joints
  float root_height_scale = 1.0f;    // s: animated root height h -> s h + o
  float root_height_offset = 0.0f;   // o, metres
  std::vector<glm::mat3> alignment;  // A(c) per canonical joint
  std::vector<int> driven;           // per canonical joint: the character joint it drives, or -1
  std::array<glm::vec2, 2> heel{};   // BodyType::heel: the back of each sole
  std::array<glm::vec2, 2> toe{};    // BodyType::toe: its front (the toe tip End Site moved there)
};

// Retargets `character` (skeleton + mesh in its rest pose, e.g. from load_gltf_character) onto
// `canonical`. `canonical_ankle_height`: ankle height above the ground of the canonical
// skeleton's planted foot (ContactRule::ankle_height). The character's ground is its mesh's lowest
// vertex. `source` names the joint map in messages. Requirements, each an InputError naming
// `source` when broken: every name exists in its skeleton, no joint is named twice, the
// canonical root and "lfoot"/"rfoot" are mapped, mapped joints keep their ancestry (if canonical
// a is above canonical d, the character joint of a is above that of d), an unmapped canonical
// joint lies on at most one path between mapped joints, and mapped bones have non-zero length.
// The ends of a mesh's soles (per foot, left and right; (height, along) on the foot's midline,
// the canonical foot pointing along +z; zero where a foot has none): the heel in the ankle's rest
// frame (BodyType::heel), the toe in the ball's (BodyType::toe).
struct SoleEnds {
  std::array<glm::vec2, 2> heel{}, toe{};
};

// The soles' ends of a mesh bound to the canonical joints, from its vertices below the ankle
// skinned mostly to a foot and its ball ("ltoes"/"rtoes"): the toe is the one lowest when the
// foot pitches kSoleFitPitch toe down (the front corner of the sole's profile, what a foot
// pushing off puts into the floor), the heel the one lowest when it pitches as far toe up (the
// back corner, what a landing heel puts into it). The ground contact keeps both out of the floor
// (anim/leg_ik.h: clear_foot): the humanoid's shoe front pushed off up to 4 cm into it, and the
// Knight's boot, 21 cm ankle to toe, 6.5 cm. `rest`: per canonical joint its rest position in the
// mesh's frame (not finite: not bound, its foot skipped); `alignment`: per canonical joint the
// turn from the mesh's rest frame to the canonical one (RetargetedBody::alignment; the identity
// for a mesh built on the canonical skeleton).
inline constexpr float kSoleFitPitch = 0.44f;  // radians (25 degrees)
SoleEnds fit_sole_points(const Skeleton& canonical, std::span<const glm::vec3> rest,
                         std::span<const glm::mat3> alignment, const SkinnedMesh& mesh);

RetargetedBody retarget_character(const Skeleton& canonical, float canonical_ankle_height,
                                  const Skeleton& character, const SkinnedMesh& mesh,
                                  const JointMap& map, const std::string& source);

}  // namespace crowdsynth
