#pragma once
// glTF 2.0 (via tinygltf) for skinned characters: write a Skeleton + SkinnedMesh as .gltf/.glb
// and read one back (ours, or any file with a skinned mesh, such as the KayKit characters).
#include <filesystem>
#include <string>
#include <vector>

#include "anim/skeleton.h"
#include "anim/skinned_mesh.h"
#include "anim/texture_image.h"

namespace crowdsynth {

struct GltfCharacter {
  Skeleton skeleton;
  SkinnedMesh mesh;
  TextureImage base_color;  // the materials' base-colour texture (empty when untextured)
};

// Node "extras" key that marks a joint as a BVH End Site ({"crowdsynth_end_site": true}), so
// is_end_site survives a round trip; files without it load with is_end_site = 0.
inline constexpr const char* kGltfEndSiteExtra = "crowdsynth_end_site";

// Writes a binary .glb, or a .gltf with base64-embedded buffers when the extension is .gltf
// (case-insensitive). Layout: node j = joint j (name, translation = offset, children), then one
// mesh node; one skin listing nodes 0..n-1 with inverseBindMatrices = mesh.inverse_bind; one
// triangle primitive with POSITION (with min/max), NORMAL, COLOR_0 (float RGBA), JOINTS_0
// (unsigned short), WEIGHTS_0 (float) and 32-bit indices; one white material so COLOR_0 shows.
// The file is written to "<path>.tmp" and renamed, so a failed write leaves no partial file.
// Throws std::invalid_argument when skeleton or mesh do not validate and std::runtime_error
// when the file cannot be written.
void save_gltf_character(const std::filesystem::path& path, const Skeleton& skeleton,
                         const SkinnedMesh& mesh);

// Options of load_gltf_character. `attach`: names of mesh nodes without a skin to include, each
// attached rigidly (weight 1) to its nearest ancestor that is a joint of the skin, in its rest
// pose (props such as a helmet or a cape); an unknown name, a node without a mesh, a skinned node
// or one below no joint of the skin is an InputError.
struct GltfLoadOptions {
  std::vector<std::string> attach;
};

// Reads a .glb or .gltf (detected from the content, not the extension; external buffers are
// read relative to the file). The skin is the one used by the first node with a mesh and a skin;
// every primitive of every node using that skin is merged into one SkinnedMesh.
//  - Skeleton: the skin's joints, parent = nearest ancestor node that is also a joint, reordered
//    parents-before-children only if the skin lists them otherwise (joint indices remapped).
//    Several root joints get a synthetic root "gltf_root" at the origin. Duplicate names get
//    ".<index>" appended.
//  - Rest pose: node transforms (matrix or T*R*S) composed down the hierarchy, non-joint
//    ancestors included. Skeleton rest rotations are identity by definition, so rotations and
//    scales are baked: offsets are world-space displacements from the parent joint (the node's own
//    translation, exactly, when only translations are involved), and vertices are skinned from
//    the bind pose (inverseBindMatrices) into the nodes' rest pose when the two differ. Local
//    rotations applied later are therefore about world-aligned axes, as for BVH; an animation
//    authored against the file's own joint frames would need retargeting.
//  - Mesh: triangles, strips and fans (as a triangle list); POSITION, JOINTS_0 and WEIGHTS_0
//    required; float or normalized integer weights/colours/normals (KHR_mesh_quantization-style
//    integer positions too); weights renormalized to sum 1; missing NORMAL computed (smooth,
//    area-weighted); colour = COLOR_0 (or white) x material baseColorFactor for untextured
//    primitives, COLOR_0 (or white) alone for textured ones (not drawn: see Texture).
//  - Texture: when the primitives' material has a baseColorTexture, TEXCOORD_0 (float or
//    normalized integers) goes to mesh.uvs and the image (PNG/JPEG, decoded with stb_image to
//    RGBA8) to base_color, with the material's baseColorFactor as base_color.factor (drawn
//    colour = factor x texel). Every primitive must then use the same texture and the same
//    factor (one material colour per character), with texCoord 0.
//    inverse_bind[j] = translate(-rest position of joint j).
// Throws InputError naming the file and the problem: not glTF / malformed JSON or GLB chunks,
// no skin, indices (nodes, children, skins, meshes, accessors, buffer views, buffers, materials,
// joints, vertex indices) out of range, accessor ranges outside their buffers, wrong accessor
// types, sparse accessors, non-triangle primitives, more than 4 influences (non-zero WEIGHTS_1),
// negative or all-zero weights, non-finite values, node cycles or nodes with two parents,
// textured and untextured or differently textured primitives, textured primitives with different
// or negative baseColorFactors, an image that does not decode.
GltfCharacter load_gltf_character(const std::filesystem::path& path, const GltfLoadOptions& options = {});

// The same from bytes already in memory (what load_gltf_character does after reading the file):
// `source` names the input in messages, external buffer URIs are resolved against `base_dir`.
// Throws InputError as load_gltf_character does.
GltfCharacter parse_gltf_character(const std::vector<unsigned char>& bytes, const std::string& source,
                                   const std::filesystem::path& base_dir, const GltfLoadOptions& options = {});

}  // namespace crowdsynth
