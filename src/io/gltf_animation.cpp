#include "io/gltf_animation.h"

// Writing an animated crowd as glTF: shared geometry accessors, per-character joint nodes, skins,
// tinted colours and animation channels (layout in gltf_animation.h).
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "io/atomic_file.h"
#include "io/gltf_write.h"
#include "io/gltf_character.h"

namespace crowdsynth {
namespace {

using gltf_write::add_accessor;
using gltf_write::kF32;
using gltf_write::kU16;
using gltf_write::kU32;

bool finite(const glm::vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}
bool finite(const glm::quat& q) {
  return finite(glm::vec3(q.x, q.y, q.z)) && std::isfinite(q.w);
}

void check_inputs(const Skeleton& skeleton, const SkinnedMesh& mesh, std::span<const float> times,
                  std::span<const GltfCharacterTrack> characters) {
  skeleton.validate();
  mesh.validate(skeleton.joint_count());
  if (characters.empty()) throw std::invalid_argument("glTF animation: no characters");
  if (times.empty()) throw std::invalid_argument("glTF animation: no keyframe times");
  for (size_t k = 0; k < times.size(); ++k) {
    if (!std::isfinite(times[k]) || times[k] < 0.0f)
      throw std::invalid_argument("glTF animation: keyframe time " + std::to_string(k) +
                                  " is negative or not finite");
    if (k > 0 && !(times[k] > times[k - 1]))
      throw std::invalid_argument("glTF animation: keyframe times are not strictly increasing at " +
                                  std::to_string(k));
  }
  const size_t frames = times.size(), joints = size_t(skeleton.joint_count());
  for (const GltfCharacterTrack& c : characters) {
    if (c.local_rotations.size() != frames * joints || c.root_translations.size() != frames)
      throw std::invalid_argument("glTF animation: character '" + c.name + "' has " +
                                  std::to_string(c.local_rotations.size()) + " rotations and " +
                                  std::to_string(c.root_translations.size()) +
                                  " root positions for " + std::to_string(frames) +
                                  " keyframes x " + std::to_string(joints) + " joints");
    for (const glm::quat& q : c.local_rotations)
      if (!finite(q) || !(glm::dot(q, q) > 0.0f))
        throw std::invalid_argument("glTF animation: character '" + c.name +
                                    "' has a zero or non-finite rotation");
    for (const glm::vec3& p : c.root_translations)
      if (!finite(p))
        throw std::invalid_argument("glTF animation: character '" + c.name +
                                    "' has a non-finite root position");
    if (!(c.scale > 0.0f) || !std::isfinite(c.scale))
      throw std::invalid_argument("glTF animation: character '" + c.name +
                                  "' has a scale that is not a positive finite number");
  }
}

// Joint j's rotations over all keyframes as (x, y, z, w), glTF's order: normalized, each in the
// hemisphere of the one before.
std::vector<glm::vec4> rotation_track(const GltfCharacterTrack& c, int joints, int j,
                                      size_t frames) {
  std::vector<glm::vec4> out;
  out.reserve(frames);
  glm::quat previous(1.0f, 0.0f, 0.0f, 0.0f);
  for (size_t k = 0; k < frames; ++k) {
    glm::quat q = glm::normalize(c.local_rotations[k * size_t(joints) + size_t(j)]);
    if (k > 0 && glm::dot(q, previous) < 0.0f) q = -q;
    previous = q;
    out.emplace_back(q.x, q.y, q.z, q.w);
  }
  return out;
}

// The mesh's colours with the character's clothing tints applied as the renderer does
// (shaders/skinning.glsl: alpha > 0.75 upper, > 0.25 lower, else untinted); alpha set to 1.
std::vector<glm::vec4> tinted_colors(const SkinnedMesh& mesh, const GltfCharacterTrack& c) {
  std::vector<glm::vec4> out(mesh.colors.size());
  for (size_t v = 0; v < out.size(); ++v) {
    const glm::vec4 base = mesh.colors[v];
    const glm::vec3 tint = base.a > 0.75f   ? glm::vec3(c.tint_upper)
                           : base.a > 0.25f ? glm::vec3(c.tint_lower)
                                            : glm::vec3(1.0f);
    out[v] = glm::vec4(glm::clamp(glm::vec3(base) * tint, 0.0f, 1.0f), 1.0f);
  }
  return out;
}

bool is_text_gltf(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return std::tolower(ch); });
  if (ext != ".gltf" && ext != ".glb")
    throw std::invalid_argument(path.string() + ": the extension must be .glb or .gltf");
  return ext == ".gltf";
}

}  // namespace

namespace {

// The accessors every character shares: geometry, inverse bind matrices, keyframe times.
struct SharedAccessors {
  int positions = -1, normals = -1, joint_ids = -1, weights = -1, indices = -1, inverse_bind = -1, input = -1;
};

SharedAccessors add_shared_accessors(tinygltf::Model& model, const SkinnedMesh& mesh, std::span<const float> times) {
  SharedAccessors a;
  const int array = TINYGLTF_TARGET_ARRAY_BUFFER;
  a.positions = add_accessor(model, mesh.positions, kF32, TINYGLTF_TYPE_VEC3, array);
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const glm::vec3& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  model.accessors[a.positions].minValues = {lo.x, lo.y, lo.z};  // required for POSITION
  model.accessors[a.positions].maxValues = {hi.x, hi.y, hi.z};
  a.normals = add_accessor(model, mesh.normals, kF32, TINYGLTF_TYPE_VEC3, array);
  a.joint_ids = add_accessor(model, mesh.joints, kU16, TINYGLTF_TYPE_VEC4, array);
  a.weights = add_accessor(model, mesh.weights, kF32, TINYGLTF_TYPE_VEC4, array);
  a.indices = add_accessor(model, mesh.indices, kU32, TINYGLTF_TYPE_SCALAR, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  a.inverse_bind = add_accessor(model, mesh.inverse_bind, kF32, TINYGLTF_TYPE_MAT4, 0);
  a.input = add_accessor(model, std::vector<float>(times.begin(), times.end()), kF32, TINYGLTF_TYPE_SCALAR, 0);
  model.accessors[a.input].minValues = {times.front()};  // required for animation inputs
  model.accessors[a.input].maxValues = {times.back()};
  return a;
}

// A character's nodes from `base` on: joint j is node base + j, the mesh node base + joints, and
// the character's own node (track.name, identity) base + joints + 1, whose one child is the root
// joint: so that every character is its own skeleton tree (Blender imports one armature, with its
// own action, per such tree; with the root joints as scene roots it merged all of them into one).
// The character node and the mesh node are the scene roots (a skinned mesh node's own transform
// is ignored, so it has none and no parent: the validator's NODE_SKINNED_MESH_NON_ROOT).
void add_character_nodes(tinygltf::Model& model, tinygltf::Scene& scene, const Skeleton& skeleton,
                         const GltfCharacterTrack& track, int mesh_index) {
  const int joints = skeleton.joint_count();
  const int base = static_cast<int>(model.nodes.size());
  scene.nodes.push_back(base + joints + 1);
  scene.nodes.push_back(base + joints);
  for (int j = 0; j < joints; ++j) {
    tinygltf::Node node;
    node.name = track.name + "_" + skeleton.names[j];
    const glm::vec3 t = j == 0 ? track.root_translations[0] : skeleton.offsets[j];
    node.translation = {t.x, t.y, t.z};
    const glm::quat q = glm::normalize(track.local_rotations[size_t(j)]);
    node.rotation = {q.x, q.y, q.z, q.w};
    if (j == 0 && track.scale != 1.0f) node.scale = {track.scale, track.scale, track.scale};
    if (skeleton.is_end_site[j]) {
      tinygltf::Value::Object extras;
      extras[kGltfEndSiteExtra] = tinygltf::Value(true);
      node.extras = tinygltf::Value(extras);
    }
    model.nodes.push_back(node);
    if (skeleton.parents[j] >= 0)
      model.nodes[size_t(base + skeleton.parents[j])].children.push_back(base + j);
  }
  tinygltf::Node mesh_node;
  mesh_node.name = track.name + "_mesh";
  mesh_node.mesh = mesh_index;
  mesh_node.skin = mesh_index;
  model.nodes.push_back(mesh_node);
  tinygltf::Node character_node;
  character_node.name = track.name;
  character_node.children = {base};
  model.nodes.push_back(character_node);
}

// The character's skin over joints base .. base + joints - 1 and its mesh, the shared geometry
// with its own tinted colours.
void add_character_mesh(tinygltf::Model& model, const SkinnedMesh& mesh, const GltfCharacterTrack& track,
                        const SharedAccessors& shared, int base, int joints) {
  tinygltf::Skin skin;
  skin.name = track.name;
  for (int j = 0; j < joints; ++j) skin.joints.push_back(base + j);
  skin.skeleton = base;
  skin.inverseBindMatrices = shared.inverse_bind;
  model.skins.push_back(skin);

  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  prim.attributes["POSITION"] = shared.positions;
  prim.attributes["NORMAL"] = shared.normals;
  prim.attributes["JOINTS_0"] = shared.joint_ids;
  prim.attributes["WEIGHTS_0"] = shared.weights;
  prim.attributes["COLOR_0"] =
      add_accessor(model, tinted_colors(mesh, track), kF32, TINYGLTF_TYPE_VEC4, TINYGLTF_TARGET_ARRAY_BUFFER);
  prim.indices = shared.indices;
  prim.material = 0;
  tinygltf::Mesh gmesh;
  gmesh.name = track.name;
  gmesh.primitives.push_back(prim);
  model.meshes.push_back(gmesh);
}

// The character's channels: root translation, then one rotation per joint, on keyframe times
// `input`.
void add_character_channels(tinygltf::Model& model, tinygltf::Animation& animation, const GltfCharacterTrack& track,
                            int input, int base, int joints, size_t frames) {
  auto add_channel = [&](int node, const char* property, int output) {
    tinygltf::AnimationSampler sampler;
    sampler.input = input;
    sampler.output = output;
    sampler.interpolation = "LINEAR";
    animation.samplers.push_back(sampler);
    tinygltf::AnimationChannel channel;
    channel.sampler = static_cast<int>(animation.samplers.size() - 1);
    channel.target_node = node;
    channel.target_path = property;
    animation.channels.push_back(channel);
  };
  add_channel(base, "translation", add_accessor(model, track.root_translations, kF32, TINYGLTF_TYPE_VEC3, 0));
  for (int j = 0; j < joints; ++j)
    add_channel(base + j, "rotation",
                add_accessor(model, rotation_track(track, joints, j, frames), kF32, TINYGLTF_TYPE_VEC4, 0));
}

}  // namespace

void save_gltf_animation(const std::filesystem::path& path, const Skeleton& skeleton,
                         const SkinnedMesh& mesh, std::span<const float> times,
                         std::span<const GltfCharacterTrack> characters) {
  const bool text = is_text_gltf(path);
  check_inputs(skeleton, mesh, times, characters);
  const int joints = skeleton.joint_count();
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "crowdsynth";
  model.buffers.resize(1);
  const SharedAccessors shared = add_shared_accessors(model, mesh, times);
  model.materials.push_back(gltf_write::vertex_color_material());

  tinygltf::Scene scene;
  tinygltf::Animation animation;
  animation.name = "crowd";
  for (size_t c = 0; c < characters.size(); ++c) {
    const GltfCharacterTrack& track = characters[c];
    const int base = static_cast<int>(model.nodes.size());
    add_character_nodes(model, scene, skeleton, track, static_cast<int>(c));
    add_character_mesh(model, mesh, track, shared, base, joints);
    add_character_channels(model, animation, track, shared.input, base, joints, times.size());
  }
  model.animations.push_back(animation);
  model.scenes.push_back(scene);
  model.defaultScene = 0;

  std::ostringstream out(std::ios::binary);
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&model, out, text, !text))
    throw std::runtime_error(path.string() + ": glTF serialization failed");
  const std::string bytes = out.str();
  write_file_atomic(
      path, std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
}

}  // namespace crowdsynth
