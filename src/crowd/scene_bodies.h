#pragma once
// The bodies a scene's characters wear (SceneGroup::character, height_scale, height_jitter,
// width_jitter): body type 0 is the procedural humanoid, then one type per distinct character
// file the groups name (loaded and retargeted onto the model's skeleton, io/character_file.h),
// and per character its type and seeded size. Deterministic: one generator per group, seeded
// from the scene seed and the group index (separate from make_crowd_setup's, so adding sizes
// does not move anyone).
#include <string>
#include <vector>

#include "anim/crowd_bodies.h"
#include "anim/skinned_mesh.h"
#include "anim/synergy_model.h"
#include "anim/texture_image.h"
#include "crowd/scene.h"

namespace crowdsynth {

struct SceneBodies {
  CrowdBodies bodies;
  std::vector<std::string> names;      // per type: "humanoid", then the characters' names
  std::vector<SkinnedMesh> meshes;     // per type, bound to the model's skeleton
  std::vector<TextureImage> textures;  // per type (empty: vertex colours)
};

// `humanoid`: the procedural mesh of the model's skeleton (make_humanoid_mesh). Throws
// InputError naming the scene and group ("crossing.json: groups[1].character: ...") when a
// character cannot be found, loaded or retargeted.
SceneBodies make_scene_bodies(const Scene& scene, const SynergyModel& model,
                              const SkinnedMesh& humanoid);

}  // namespace crowdsynth
