#include "io/gltf_character.h"

// Writing: glTF nodes for the joints, one skin, one mesh primitive; see gltf_character_load.cpp
// for reading.
#include <algorithm>
#include <cctype>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <tiny_gltf.h>

#include "io/gltf_write.h"

namespace crowdsynth {

using gltf_write::add_accessor;
using gltf_write::kF32;
using gltf_write::kU16;
using gltf_write::kU32;

namespace {

// One node per joint (same index), translation = offset; End Sites flagged in extras.
void add_joint_nodes(tinygltf::Model& model, const Skeleton& skeleton) {
  for (int j = 0; j < skeleton.joint_count(); ++j) {
    tinygltf::Node node;
    node.name = skeleton.names[j];
    node.translation = {skeleton.offsets[j].x, skeleton.offsets[j].y, skeleton.offsets[j].z};
    if (skeleton.is_end_site[j]) {
      tinygltf::Value::Object extras;
      extras[kGltfEndSiteExtra] = tinygltf::Value(true);
      node.extras = tinygltf::Value(extras);
    }
    model.nodes.push_back(node);
    if (skeleton.parents[j] >= 0) model.nodes[skeleton.parents[j]].children.push_back(j);
  }
}

// The mesh's triangles with positions (and their bounds), normals, colours, joints and weights,
// its vertex-colour material the model's material 0.
tinygltf::Primitive add_character_primitive(tinygltf::Model& model, const SkinnedMesh& mesh) {
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  const int array = TINYGLTF_TARGET_ARRAY_BUFFER;
  prim.attributes["POSITION"] =
      add_accessor(model, mesh.positions, kF32, TINYGLTF_TYPE_VEC3, array);
  glm::vec3 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  for (const glm::vec3& p : mesh.positions) lo = glm::min(lo, p), hi = glm::max(hi, p);
  model.accessors.back().minValues = {lo.x, lo.y, lo.z};  // required for POSITION
  model.accessors.back().maxValues = {hi.x, hi.y, hi.z};
  prim.attributes["NORMAL"] = add_accessor(model, mesh.normals, kF32, TINYGLTF_TYPE_VEC3, array);
  prim.attributes["COLOR_0"] = add_accessor(model, mesh.colors, kF32, TINYGLTF_TYPE_VEC4, array);
  prim.attributes["JOINTS_0"] = add_accessor(model, mesh.joints, kU16, TINYGLTF_TYPE_VEC4, array);
  prim.attributes["WEIGHTS_0"] = add_accessor(model, mesh.weights, kF32, TINYGLTF_TYPE_VEC4, array);
  prim.indices = add_accessor(model, mesh.indices, kU32, TINYGLTF_TYPE_SCALAR,
                              TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
  model.materials.push_back(gltf_write::vertex_color_material());
  prim.material = 0;
  return prim;
}

// `model` written to `path` (.gltf: JSON with embedded buffers, else binary .glb) through a
// temporary file and a rename; std::runtime_error naming the file on failure.
void write_gltf_file(const std::filesystem::path& path, const tinygltf::Model& model) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  const bool text = ext == ".gltf";
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  std::error_code ec;
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(tmp.string() + ": cannot open for writing");
    tinygltf::TinyGLTF writer;
    const bool ok = writer.WriteGltfSceneToStream(&model, out, text, !text);
    out.flush();
    if (!ok || !out) {
      out.close();
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(tmp.string() + ": write failed");
    }
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    const std::string why = ec.message();
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path.string() + ": cannot rename the temporary file: " + why);
  }
}

}  // namespace

void save_gltf_character(const std::filesystem::path& path, const Skeleton& skeleton,
                         const SkinnedMesh& mesh) {
  skeleton.validate();
  const int n = skeleton.joint_count();
  mesh.validate(n);
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "crowdsynth";
  model.buffers.resize(1);
  add_joint_nodes(model, skeleton);
  tinygltf::Node mesh_node;
  mesh_node.name = "character";
  mesh_node.mesh = 0;
  mesh_node.skin = 0;
  model.nodes.push_back(mesh_node);
  tinygltf::Scene scene;
  scene.nodes = {0, n};
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  tinygltf::Skin skin;
  for (int j = 0; j < n; ++j) skin.joints.push_back(j);
  skin.skeleton = 0;
  skin.inverseBindMatrices = add_accessor(model, mesh.inverse_bind, kF32, TINYGLTF_TYPE_MAT4, 0);
  model.skins.push_back(skin);

  const tinygltf::Primitive prim = add_character_primitive(model, mesh);
  tinygltf::Mesh gmesh;
  gmesh.name = "character";
  gmesh.primitives.push_back(prim);
  model.meshes.push_back(gmesh);

  write_gltf_file(path, model);
}

}  // namespace crowdsynth
