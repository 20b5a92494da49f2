#pragma once
// The bodies a scene's characters wear (SceneGroup::character, height_scale, height_jitter,
// width_jitter): body type 0 is the procedural humanoid, then one type per distinct character
// file the groups name (loaded and retargeted onto the model's skeleton, io/character_file.h),
// and per character its type and seeded size. Deterministic: one generator per group, seeded
// from the scene seed and the group index (separate from make_crowd_setup's, so adding sizes
// does not move anyone).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "anim/crowd_bodies.h"
#include "anim/skinned_mesh.h"
#include "anim/synergy_model.h"
#include "anim/texture_image.h"
#include "crowd/scene.h"
#include "io/crowd_state.h"

namespace crowdsynth {

struct SceneBodies {
  CrowdBodies bodies;
  std::vector<std::string> names;            // per type: "humanoid", then the characters' names
  std::vector<SkinnedMesh> meshes;           // per type, bound to the model's skeleton
  std::vector<TextureImage> textures;        // per type (empty: vertex colours)
  std::vector<std::filesystem::path> files;  // per type: the character file (absolute), or empty
};

// `humanoid`: the procedural mesh of the model's skeleton (make_humanoid_mesh). Throws
// InputError naming the scene and group ("crossing.json: groups[1].character: ...") when a
// character cannot be found, loaded or retargeted.
SceneBodies make_scene_bodies(const Scene& scene, const SynergyModel& model,
                              const SkinnedMesh& humanoid);

// Per character (scene order): its seeded height and width scale (type 0), as make_scene_bodies
// draws them; no character file is read.
std::vector<CharacterBody> scene_body_sizes(const Scene& scene);
// Per character: its body radius on the ground, scene.body_radius x height scale x width scale
// (what the separation and the collision metrics use).
std::vector<float> scene_body_radii(const Scene& scene);

// FNV-1a 64 of everything type t's body is drawn and posed with: the bone lengths, the inverse
// bind matrices, the root height mapping, every mesh array and the texture (pixels and factor).
// Equal for equal bodies built by the same code, whatever the files' other bytes.
uint64_t body_type_fingerprint(const SceneBodies& bodies, size_t t);

// What a state file records of `bodies` (io/crowd_state.h): per type after 0 its character file
// and body fingerprint, per character its type and sizes.
CrowdStateBodies record_bodies(const SceneBodies& bodies);

// The bodies of a recording: type 0 `humanoid`, then each recorded character file loaded as
// make_scene_bodies loads it, and the recorded bodies. Throws InputError "<source>: character
// files: body type t (<path>): ..." when a file is missing or cannot be loaded, or when the body
// it builds differs from the recorded one (its fingerprint: the file or what it names changed).
SceneBodies make_recorded_bodies(const CrowdStateBodies& recorded, const SynergyModel& model,
                                 const SkinnedMesh& humanoid, const std::string& source);

}  // namespace crowdsynth
