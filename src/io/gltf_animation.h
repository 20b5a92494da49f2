#pragma once
// Animated skinned glTF 2.0 export: several characters sharing one skeleton and one skinned mesh,
// each with its own joint node hierarchy, skin and keyframed motion, in one file (.glb or .gltf
// with base64-embedded buffers). The static character (no animation) is io/gltf_character.h.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "anim/skeleton.h"
#include "anim/skinned_mesh.h"

namespace crowdsynth {

// The motion of one character at the keyframe times of the export.
//  - local_rotations: keyframes x joints, row per keyframe; joint j's rotation relative to its
//    parent joint (for the root: relative to the world, heading included), as in
//    forward_kinematics (world[j] = world[parent] * T(offset[j]) * R(local_rotations[j])).
//    Need not be normalized; each is normalized on write and kept in the hemisphere of the
//    previous keyframe (q and -q are the same rotation; LINEAR slerps the short way).
//  - root_translations: keyframes, the root joint's world position (metres, Y up); it replaces
//    the root's skeleton offset.
//  - tint_upper / tint_lower: linear RGB multipliers of the mesh's upper / lower clothing (vertex
//    colour alpha 1 / 0.5, shaders/shared/render_layout.h), baked into this character's COLOR_0
//    so a viewer shows the same clothes as our renderer.
//  - scale: the character's uniform size (> 0, finite; a scene character's height scale), the
//    root joint node's scale: its skeleton and mesh are scaled by it about the root joint, whose
//    world position root_translations still gives. 1 writes no scale.
struct GltfCharacterTrack {
  std::string name;  // node name prefix ("c12" -> nodes "c12_pelvis", ..., "c12_mesh")
  std::vector<glm::quat> local_rotations;
  std::vector<glm::vec3> root_translations;
  float scale = 1.0f;
  glm::vec4 tint_upper{1.0f};
  glm::vec4 tint_lower{1.0f};
};

// Writes the characters as an animated skinned glTF 2.0 file: binary .glb, or .gltf with
// base64-embedded buffers (extension, case-insensitive; anything else is std::invalid_argument).
//
// Layout, for character c with J joints (node base b = c (J + 1)); the scene's roots are, per
// character, its root joint and its mesh node:
//   node b+j     "<name>_<joint>": translation = skeleton.offsets[j] (the root's = its first
//                root translation), rotation = its first keyframe, children = its child joints;
//                the root's scale = the track's scale when it is not 1
//   node b+J     "<name>_mesh": mesh c, skin c, no transform (ignored for skinned meshes)
//   skin c       joints = nodes b .. b+J-1 in skeleton order, skeleton = b, the shared
//                inverseBindMatrices accessor (mesh.inverse_bind)
//   mesh c       one triangle primitive; POSITION (min/max), NORMAL, JOINTS_0, WEIGHTS_0 and the
//                indices are shared by all meshes; COLOR_0 (float RGBA, alpha 1) is the
//                character's tinted colour; one white vertex-colour material.
// One animation "crowd" holds every character's channels (so viewers that play one animation at
// a time play the whole crowd): per character, a rotation channel per joint (VEC4 float
// quaternions x, y, z, w) and one translation channel for the root (VEC3 float), all LINEAR,
// all sampling the one shared input accessor `times` (with min/max). Channel order: character,
// then the root translation, then the rotations in joint order.
// Buffer views are 4-byte aligned and tightly packed (no byteStride); vertex attributes and
// indices carry their targets, animation and inverse-bind data none.
// The file is written to "<path>.tmp" and renamed, so a failed write leaves no file.
// Throws std::invalid_argument when skeleton or mesh do not validate, there are no characters,
// times are not finite, start at a negative value or are not strictly increasing, a track's
// sizes disagree with times x joints, a value is not finite, or a scale is not positive; std::runtime_error naming the
// path when the file cannot be written.
void save_gltf_animation(const std::filesystem::path& path, const Skeleton& skeleton,
                         const SkinnedMesh& mesh, std::span<const float> times,
                         std::span<const GltfCharacterTrack> characters);

}  // namespace crowdsynth
