#pragma once
// Character files (docs/characters.md): a small JSON that names a skinned glTF/GLB and maps the
// model's canonical joints onto the file's joints, e.g. assets/characters/knight.json:
//   {"name": "knight", "gltf": "../../../shared/mocap/kaykit-adventurers/Knight.glb", "scale": 0.7,
//    "joint_map": {"pelvis": "hips", "lfemur": "upperleg.l", ...}}
// "gltf" is resolved relative to the character file. load_character_body reads the file, the
// glTF (mesh, skeleton, base-colour texture) and retargets it (anim/retarget.h).
#include <filesystem>
#include <string>
#include <vector>

#include "anim/retarget.h"
#include "anim/texture_image.h"

namespace crowdsynth {

struct CharacterFile {
  std::string source;          // the file, for messages
  std::string name;            // "name", or the file's stem
  std::filesystem::path gltf;  // resolved against the character file's folder
  float scale = 1.0f;          // metres per glTF unit, (0, 100]: applied to the rest pose and mesh
  std::vector<std::string> attach;  // unskinned mesh nodes to attach rigidly (GltfLoadOptions)
  JointMap joint_map;
};

// Parses character JSON. Throws InputError naming `source` and the field for malformed JSON,
// unknown fields, a missing or non-string "gltf", a "scale" that is not a number in (0, 100], a
// missing, empty or non-object "joint_map" or a mapping that is not a non-empty string.
CharacterFile parse_character_file(const std::string& text, const std::string& source,
                                   const std::filesystem::path& base_dir);
CharacterFile load_character_file(const std::filesystem::path& path);

// A scene's "character" value -> a character file: a built-in name (letters, digits, '-', '_':
// assets/characters/<name>.json of the source tree) or a path relative to `scene_dir`.
// Throws InputError naming `where` when a built-in name is unknown.
std::filesystem::path resolve_character(const std::string& spec,
                                        const std::filesystem::path& scene_dir,
                                        const std::string& where);

struct LoadedCharacter {
  std::string name;
  RetargetedBody body;   // mesh and skeleton on the canonical joints
  TextureImage texture;  // base colour (empty: vertex colours)
};

// load_character_file + load_gltf_character + retarget_character onto `canonical`
// (`ankle_height`: ContactRule::ankle_height of the model). Throws InputError.
LoadedCharacter load_character_body(const std::filesystem::path& path, const Skeleton& canonical,
                                    float ankle_height);

}  // namespace crowdsynth
