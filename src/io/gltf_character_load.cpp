// Reading: any glTF 2.0 file with a skinned mesh, validated (every index, accessor and buffer
// range) before use; see gltf_character.h for what is kept and how the rest pose is baked.
#include "io/gltf_character.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

#include <tiny_gltf.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "base/input_error.h"
#include "io/gltf_accessor.h"
#include "io/gltf_texture.h"
#include "io/input_file.h"

namespace crowdsynth {
namespace {

using namespace gltf_read;

bool finite(const glm::mat4& m) {
  for (int c = 0; c < 16; ++c)
    if (!std::isfinite(m[c / 4][c % 4])) return false;
  return true;
}

// Local rest transform of a node: its matrix, or T * R * S.
glm::mat4 local_transform(const Reader& r, int index) {
  const tinygltf::Node& n = r.model.nodes[index];
  const std::string name = cat("node ", index, " ('", n.name, "')");
  glm::mat4 m(1.0f);
  if (!n.matrix.empty()) {
    if (n.matrix.size() != 16) r.fail(name, ": matrix has ", n.matrix.size(), " values, not 16");
    for (int k = 0; k < 16; ++k) m[k / 4][k % 4] = static_cast<float>(n.matrix[k]);
  } else {
    if (!n.translation.empty() && n.translation.size() != 3)
      r.fail(name, ": translation must have 3 values");
    if (!n.rotation.empty() && n.rotation.size() != 4)
      r.fail(name, ": rotation must have 4 values");
    if (!n.scale.empty() && n.scale.size() != 3) r.fail(name, ": scale must have 3 values");
    if (n.translation.size() == 3)
      m = glm::translate(m, glm::vec3(n.translation[0], n.translation[1], n.translation[2]));
    if (n.rotation.size() == 4) {
      const auto& q = n.rotation;
      const glm::quat rot(static_cast<float>(q[3]), static_cast<float>(q[0]),
                          static_cast<float>(q[1]), static_cast<float>(q[2]));
      const float len = glm::length(rot);
      if (!(len > 1e-6f) || !std::isfinite(len))
        r.fail(name, ": rotation is not a unit quaternion");
      m = m * glm::mat4_cast(rot / len);
    }
    if (n.scale.size() == 3) m = glm::scale(m, glm::vec3(n.scale[0], n.scale[1], n.scale[2]));
  }
  if (!finite(m)) r.fail(name, ": transform is not finite");
  return m;
}

// The GLB container checked before tinygltf parses it, for messages that say what is wrong.
void check_glb(const std::string& file, const std::vector<unsigned char>& bytes) {
  auto u32 = [&](uint64_t at) {
    uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  auto fail = [&](const std::string& what) { throw InputError(file + ": " + what); };
  if (bytes.size() < 20) fail(cat("truncated GLB header (", bytes.size(), " bytes)"));
  if (u32(4) != 2) fail(cat("GLB version ", u32(4), " is not supported (only 2)"));
  const uint64_t length = u32(8), json_end = 20ull + u32(12);
  if (length > bytes.size())
    fail(cat("truncated GLB: the header gives ", length, " bytes, the file has ", bytes.size()));
  if (u32(16) != 0x4E4F534A) fail("the first GLB chunk is not JSON");
  if (json_end > length)
    fail(cat("the JSON chunk (", u32(12), " bytes) runs past the end of the GLB"));
  if (json_end + 8 <= length && json_end + 8 + u32(json_end) > length)
    fail(cat("the BIN chunk (", u32(json_end), " bytes) runs past the end of the GLB"));
}

std::vector<unsigned char> read_file(const std::filesystem::path& path) {
  // 512 MiB: the KayKit Knight is 1.2 MB; tinygltf takes at most 2 GiB.
  return read_input_bytes(path, "glTF file", uintmax_t{512} << 20);
}

// The files a glTF names by URI (external buffers, images) are read like every input: regular
// files only, at most 512 MiB (tinygltf's own callbacks fopen()ed them, which blocks on a FIFO).
bool referenced_file_exists(const std::string& path, void*) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

bool read_referenced_file(std::vector<unsigned char>* out, std::string* err,
                          const std::string& path, void*) {
  try {
    *out = read_input_bytes(path, "file the glTF names", uintmax_t{512} << 20);
    return true;
  } catch (const InputError& e) {
    if (err) *err += e.what();
    return false;
  }
}

tinygltf::Model parse_bytes(const std::vector<unsigned char>& bytes, const std::string& file,
                            const std::filesystem::path& base_dir) {
  if (bytes.empty()) throw InputError(file + ": empty file");
  if (bytes.size() > std::numeric_limits<int32_t>::max())
    throw InputError(file + ": larger than 2 GiB");
  const bool binary = bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0;
  if (binary) check_glb(file, bytes);
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(keep_encoded_gltf_image, nullptr);
  loader.SetFsCallbacks({&referenced_file_exists, &tinygltf::ExpandFilePath, &read_referenced_file,
                         &tinygltf::WriteWholeFile, nullptr});
  std::string err, warn;
  const std::string base = base_dir.string();
  const unsigned size = static_cast<unsigned>(bytes.size());
  const bool ok =
      binary ? loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), size, base)
             : loader.LoadASCIIFromString(&model, &err, &warn,
                                          reinterpret_cast<const char*>(bytes.data()), size, base);
  if (!ok) {
    while (!err.empty() && (err.back() == '\n' || err.back() == '\r')) err.pop_back();
    throw InputError(cat(file, ": not a valid glTF ", binary ? "binary (.glb)" : "file", ": ",
                         err.empty() ? "unknown error" : err));
  }
  return model;
}

// Node hierarchy in the rest pose.
struct NodeTree {
  std::vector<int> parent, depth;
  std::vector<glm::mat4> global;
  std::vector<uint8_t> translation_only;  // this node and all its ancestors only translate
  std::vector<glm::vec3> position;        // exact sums of translations where translation_only
};

NodeTree node_tree(const Reader& r) {
  const int n = static_cast<int>(r.model.nodes.size());
  NodeTree t{std::vector<int>(n, -1), std::vector<int>(n, 0), std::vector<glm::mat4>(n),
             std::vector<uint8_t>(n), std::vector<glm::vec3>(n)};
  for (int i = 0; i < n; ++i)
    for (int c : r.model.nodes[i].children) {
      if (c < 0 || c >= n) r.fail("node ", i, " has child ", c, " out of range (", n, " nodes)");
      if (t.parent[c] >= 0 || c == i) r.fail("node ", c, " has more than one parent");
      t.parent[c] = i;
    }
  for (int i = 0; i < n; ++i)
    for (int p = t.parent[i]; p >= 0; p = t.parent[p])
      if (++t.depth[i] > n) r.fail("the node hierarchy has a cycle through node ", i);
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return t.depth[a] < t.depth[b]; });
  for (int i : order) {
    const tinygltf::Node& node = r.model.nodes[i];
    const glm::mat4 local = local_transform(r, i);
    const int p = t.parent[i];
    t.global[i] = p >= 0 ? t.global[p] * local : local;
    t.translation_only[i] = node.matrix.empty() && node.rotation.empty() && node.scale.empty() &&
                            (p < 0 || t.translation_only[p]);
    t.position[i] = t.translation_only[i]
                        ? (p >= 0 ? t.position[p] : glm::vec3(0.0f)) + glm::vec3(local[3])
                        : glm::vec3(t.global[i][3]);
  }
  return t;
}

// Skin joints as a Skeleton in parent-before-child order. skeleton_index maps skin joint k to
// its skeleton joint; position holds each skeleton joint's rest position.
Skeleton read_skeleton(const Reader& r, const NodeTree& t, const tinygltf::Skin& skin,
                       const std::string& skin_name, std::vector<int>& skeleton_index,
                       std::vector<glm::vec3>& position) {
  const int node_count = static_cast<int>(r.model.nodes.size());
  const int n = static_cast<int>(skin.joints.size());
  if (n == 0) r.fail(skin_name, " has no joints");
  if (n >= 65535) r.fail(skin_name, " has ", n, " joints (at most 65534)");
  std::vector<int> joint_of_node(node_count, -1), joint_parent(n, -1), order(n);
  for (int k = 0; k < n; ++k) {
    const int node = skin.joints[k];
    if (node < 0 || node >= node_count)
      r.fail(skin_name, " joint ", k, " is node ", node, ", out of range (", node_count, " nodes)");
    if (joint_of_node[node] >= 0) r.fail(skin_name, " lists node ", node, " twice");
    joint_of_node[node] = k;
  }
  bool ordered = true;
  for (int k = 0; k < n; ++k) {
    for (int p = t.parent[skin.joints[k]]; p >= 0 && joint_parent[k] < 0; p = t.parent[p])
      joint_parent[k] = joint_of_node[p];
    ordered = ordered && joint_parent[k] < k;
    order[k] = k;
  }
  if (!ordered)  // ancestors are shallower than descendants
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return t.depth[skin.joints[a]] < t.depth[skin.joints[b]];
    });
  const int shift = std::count(joint_parent.begin(), joint_parent.end(), -1) > 1 ? 1 : 0;
  skeleton_index.assign(n, 0);
  for (int i = 0; i < n; ++i) skeleton_index[order[i]] = i + shift;

  Skeleton sk;
  std::map<std::string, int> used;
  auto add = [&](std::string name, int parent, glm::vec3 offset, uint8_t end_site, glm::vec3 pos) {
    if (used[name]++) name += cat(".", sk.joint_count());  // keep names unique
    sk.names.push_back(name);
    sk.parents.push_back(parent);
    sk.offsets.push_back(offset);
    sk.is_end_site.push_back(end_site);
    position.push_back(pos);
  };
  if (shift) add("gltf_root", -1, glm::vec3(0.0f), 0, glm::vec3(0.0f));  // several roots
  for (int i = 0; i < n; ++i) {
    const int k = order[i], node = skin.joints[k];
    const tinygltf::Node& nd = r.model.nodes[node];
    const int p = joint_parent[k] >= 0 ? skeleton_index[joint_parent[k]] : shift - 1;
    const glm::vec3 pos = t.position[node];
    glm::vec3 offset = pos - (p >= 0 ? position[p] : glm::vec3(0.0f));
    // The node's own translation when only translations lie between it and its parent joint.
    const int parent_node = joint_parent[k] >= 0 ? skin.joints[joint_parent[k]] : -1;
    if (t.translation_only[node] && t.parent[node] == parent_node)
      offset = glm::vec3(local_transform(r, node)[3]);
    const bool end = nd.extras.IsObject() && nd.extras.Has(kGltfEndSiteExtra) &&
                     nd.extras.Get(kGltfEndSiteExtra).IsBool() &&
                     nd.extras.Get(kGltfEndSiteExtra).Get<bool>();
    add(nd.name.empty() ? cat("joint", k) : nd.name, p, offset, end ? 1 : 0, pos);
  }
  return sk;
}

// Smooth area-weighted normals of the vertices from `first_vertex` on.
void normals_from_triangles(SkinnedMesh& mesh, size_t first_vertex, size_t first_index) {
  std::fill(mesh.normals.begin() + first_vertex, mesh.normals.end(), glm::vec3(0.0f));
  for (size_t i = first_index; i + 2 < mesh.indices.size(); i += 3) {
    const uint32_t a = mesh.indices[i], b = mesh.indices[i + 1], c = mesh.indices[i + 2];
    const glm::vec3 n =
        glm::cross(mesh.positions[b] - mesh.positions[a], mesh.positions[c] - mesh.positions[a]);
    mesh.normals[a] += n, mesh.normals[b] += n, mesh.normals[c] += n;
  }
  for (size_t v = first_vertex; v < mesh.positions.size(); ++v) {
    const float len = glm::length(mesh.normals[v]);
    mesh.normals[v] = len > 0.0f ? mesh.normals[v] / len : glm::vec3(0, 1, 0);
  }
}

// Per-skin-joint transform from the bind pose to the nodes' rest pose (identity when they agree).
struct Bind {
  std::vector<glm::mat4> to_rest;
  std::vector<glm::mat3> normal;
  std::vector<int> skeleton_index;
  bool baked = false;
};

// Appends one primitive of `mesh_index` to `out`, in the rest pose.
// A mesh node without a skin attached rigidly to a joint (GltfLoadOptions::attach).
struct Rigid {
  uint16_t skin_joint = 0;  // index into the skin's joints
  glm::mat4 transform{1.0f};  // the node's rest-pose global transform
  glm::mat3 normal{1.0f};
};

// The material of the primitives so far: one base-colour texture per character and, when it is
// textured, one baseColorFactor (drawn as TextureImage::factor).
struct Material {
  int texture = -2;              // -2: no primitive seen yet, -1: untextured
  glm::vec4 factor{1.0f};        // of the textured primitives
};

// The accessors of one primitive's vertex attributes (those absent have no data).
struct PrimitiveViews {
  const AccessorView &pos, &joints, &weights, &normals, &colors, &uvs;
};

// The primitive's material checked against the earlier primitives' (`material`): returns the
// factor its vertex colours are multiplied with (baseColorFactor where untextured, else 1) and
// sets prim_texture (-1: none).
glm::vec4 primitive_material(const Reader& r, const tinygltf::Primitive& prim, const std::string& where,
                             Material& material, int& prim_texture) {
  glm::vec4 factor(1.0f);  // the material's base colour multiplies COLOR_0
  if (prim.material >= 0) {
    if (static_cast<size_t>(prim.material) >= r.model.materials.size())
      r.fail(where, ": material ", prim.material, " is out of range (", r.model.materials.size(),
             " materials)");
    const tinygltf::PbrMetallicRoughness& pbr = r.model.materials[prim.material].pbrMetallicRoughness;
    const std::vector<double>& f = pbr.baseColorFactor;
    if (f.size() == 4) factor = glm::vec4(f[0], f[1], f[2], f[3]);
    prim_texture = pbr.baseColorTexture.index;
    if (prim_texture >= 0 && pbr.baseColorTexture.texCoord != 0)
      r.fail(where, ": baseColorTexture uses TEXCOORD_", pbr.baseColorTexture.texCoord,
             " (only TEXCOORD_0 is supported)");
  }
  if (material.texture != -2 && material.texture != prim_texture)
    r.fail(where, ": uses base-colour texture ", prim_texture, " but an earlier primitive uses ", material.texture,
           " (one texture per character)");
  if (prim_texture >= 0) {
    if (material.texture == prim_texture && material.factor != factor)
      r.fail(where, ": baseColorFactor (", factor.r, ", ", factor.g, ", ", factor.b, ", ", factor.a,
             ") differs from an earlier primitive's (", material.factor.r, ", ", material.factor.g, ", ",
             material.factor.b, ", ", material.factor.a, "): one base colour per textured character");
    if (!std::isfinite(factor.r + factor.g + factor.b + factor.a) || factor.r < 0.0f || factor.g < 0.0f ||
        factor.b < 0.0f)
      r.fail(where, ": baseColorFactor must be finite and non-negative");
    material.factor = factor;
    factor = glm::vec4(1.0f);  // applied to the texture when drawn, not to COLOR_0
  }
  material.texture = prim_texture;
  return factor;
}

// The primitive's vertices appended to `out`: weights normalised, joints mapped to the skeleton,
// bind pose baked into the rest pose (or the rigid attachment's transform applied), colours
// times `factor`. Reader::fail names the vertex on a bad value.
void append_vertices(const Reader& r, const std::string& where, const PrimitiveViews& views, const Bind& bind,
                     const Rigid* rigid, glm::vec4 factor, SkinnedMesh& out) {
  const size_t count = views.pos.count, skin_joints = bind.to_rest.size();
  for (size_t v = 0; v < count; ++v) {
    glm::u16vec4 jv(rigid ? rigid->skin_joint : 0, 0, 0, 0);
    glm::vec4 wv(1.0f, 0.0f, 0.0f, 0.0f);
    for (int c = 0; c < 4 && !rigid; ++c) {
      wv[c] = views.weights.get(v, c);
      if (!(wv[c] >= 0.0f) || !std::isfinite(wv[c]))
        r.fail(where, " vertex ", v, ": weight ", wv[c], " is negative or not finite");
      const uint32_t j = static_cast<uint32_t>(views.joints.get(v, c));
      if (wv[c] > 0.0f && j >= skin_joints)
        r.fail(where, " vertex ", v, " uses joint ", j, " but the skin has ", skin_joints);
      jv[c] = wv[c] > 0.0f ? static_cast<uint16_t>(j) : 0;
    }
    const float sum = wv.x + wv.y + wv.z + wv.w;
    if (!(sum > 0.0f)) r.fail(where, " vertex ", v, " has all weights zero");
    if (std::abs(sum - 1.0f) > 1e-5f) wv /= sum;
    glm::vec3 p(views.pos.get(v, 0), views.pos.get(v, 1), views.pos.get(v, 2)), n(0, 1, 0);
    if (views.normals.data) n = glm::vec3(views.normals.get(v, 0), views.normals.get(v, 1), views.normals.get(v, 2));
    if (!std::isfinite(p.x + p.y + p.z + n.x + n.y + n.z))
      r.fail(where, " vertex ", v, " has a non-finite position or normal");
    if (rigid) {  // the node's own rest transform
      p = glm::vec3(rigid->transform * glm::vec4(p, 1.0f));
      n = rigid->normal * n;
    } else if (bind.baked) {  // linear-blend skin the bind pose into the rest pose
      glm::vec4 q(0.0f);
      glm::vec3 nn(0.0f);
      for (int c = 0; c < 4; ++c) {
        q += wv[c] * (bind.to_rest[jv[c]] * glm::vec4(p, 1.0f));
        nn += wv[c] * (bind.normal[jv[c]] * n);
      }
      p = glm::vec3(q), n = nn;
    }
    const float len = glm::length(n);
    if (!(len > 0.0f))
      n = glm::vec3(0, 1, 0);
    else if (std::abs(len - 1.0f) > 1e-5f)
      n /= len;
    glm::vec4 color(1.0f);
    for (int c = 0; c < views.colors.components; ++c) color[c] = views.colors.get(v, c);
    for (int c = 0; c < 4; ++c) jv[c] = static_cast<uint16_t>(bind.skeleton_index[jv[c]]);
    out.positions.push_back(p);
    out.normals.push_back(n);
    out.joints.push_back(jv);
    out.weights.push_back(wv);
    out.colors.push_back(color * factor);
    if (views.uvs.data) {
      const glm::vec2 uv(views.uvs.get(v, 0), views.uvs.get(v, 1));
      if (!std::isfinite(uv.x + uv.y)) r.fail(where, " vertex ", v, " has a non-finite TEXCOORD_0");
      out.uvs.push_back(uv);
    }
  }
}

// The primitive's indices (or 0 .. count - 1) as a triangle list from `base` on, strips and fans
// unrolled; Reader::fail on an index out of range or a list not of whole triangles.
void append_triangles(const Reader& r, const tinygltf::Primitive& prim, const std::string& where, int mode,
                      size_t count, uint32_t base, SkinnedMesh& out) {
  std::vector<uint32_t> idx(count);
  for (size_t i = 0; i < count; ++i) idx[i] = static_cast<uint32_t>(i);
  if (prim.indices >= 0) {
    const AccessorView iv = view_accessor(r, prim.indices, where + " indices",
                                          {TINYGLTF_TYPE_SCALAR}, {kU8, kU16, kU32}, 0);
    idx.resize(iv.count);
    for (size_t i = 0; i < iv.count; ++i)
      if ((idx[i] = iv.index(i)) >= count)
        r.fail(where, " index ", i, " is ", idx[i], " but there are ", count, " vertices");
  }
  if (mode == TINYGLTF_MODE_TRIANGLES) {
    if (idx.size() % 3 != 0) r.fail(where, ": ", idx.size(), " indices is not a multiple of 3");
    for (uint32_t i : idx) out.indices.push_back(base + i);
  } else {
    for (size_t i = 2; i < idx.size(); ++i) {
      uint32_t a = idx[i - 2], b = idx[i - 1], c = idx[i];
      if (mode == TINYGLTF_MODE_TRIANGLE_FAN)
        a = idx[0];
      else if (i % 2 == 1)
        std::swap(a, b);  // strips alternate their winding
      out.indices.insert(out.indices.end(), {base + a, base + b, base + c});
    }
  }
}

// `rigid`: null for a skinned primitive; else the attachment (no JOINTS_0 / WEIGHTS_0 needed).
// Untextured primitives bake baseColorFactor into the vertex colours; textured ones keep COLOR_0
// as it is (it is not drawn) and their factor goes to `material`.
void append_primitive(const Reader& r, int mesh_index, size_t pi, const Bind& bind,
                      SkinnedMesh& out, Material& material, const Rigid* rigid = nullptr) {
  const tinygltf::Primitive& prim = r.model.meshes[mesh_index].primitives[pi];
  const std::string where = cat("mesh ", mesh_index, " primitive ", pi);
  const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
  if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
      mode != TINYGLTF_MODE_TRIANGLE_FAN)
    r.fail(where, ": mode ", mode, " is not a triangle mode");
  auto attribute = [&](const char* key) {
    auto it = prim.attributes.find(key);
    return it == prim.attributes.end() ? -2 : it->second;
  };
  if (attribute("POSITION") == -2) r.fail(where, " has no POSITION");
  if (!rigid && (attribute("JOINTS_0") == -2 || attribute("WEIGHTS_0") == -2))
    r.fail(where, " has no JOINTS_0 / WEIGHTS_0 (not skinned)");
  const AccessorView pos = view_accessor(r, attribute("POSITION"), where + " POSITION",
                                         {TINYGLTF_TYPE_VEC3}, {kF32, kI8, kU8, kI16, kU16});
  auto view = [&](const char* key, std::vector<int> types, std::vector<int> components,
                  int normalized) {
    AccessorView v =
        view_accessor(r, attribute(key), cat(where, " ", key), types, components, normalized);
    if (v.count != pos.count)
      r.fail(where, " ", key, " has ", v.count, " elements, POSITION has ", pos.count);
    return v;
  };
  AccessorView joints, weights;
  if (!rigid) {
    joints = view("JOINTS_0", {TINYGLTF_TYPE_VEC4}, {kU8, kU16}, 0);
    weights = view("WEIGHTS_0", {TINYGLTF_TYPE_VEC4}, {kF32, kU8, kU16}, 1);
  }
  if (!rigid && attribute("WEIGHTS_1") != -2) {
    const AccessorView w1 = view("WEIGHTS_1", {TINYGLTF_TYPE_VEC4}, {kF32, kU8, kU16}, 1);
    for (size_t v = 0; v < w1.count; ++v)
      for (int c = 0; c < 4; ++c)
        if (w1.get(v, c) != 0.0f)
          r.fail(where, ": more than 4 influences per vertex (WEIGHTS_1) are not supported");
  }
  AccessorView normals, colors;
  if (attribute("NORMAL") != -2)
    normals = view("NORMAL", {TINYGLTF_TYPE_VEC3}, {kF32, kI8, kI16}, 1);
  if (attribute("COLOR_0") != -2)
    colors = view("COLOR_0", {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4}, {kF32, kU8, kU16}, 1);
  int prim_texture = -1;
  const glm::vec4 factor = primitive_material(r, prim, where, material, prim_texture);
  AccessorView uvs;
  if (prim_texture >= 0) {
    if (attribute("TEXCOORD_0") == -2) r.fail(where, " is textured but has no TEXCOORD_0");
    uvs = view("TEXCOORD_0", {TINYGLTF_TYPE_VEC2}, {kF32, kU8, kU16}, 1);
  }
  const size_t count = pos.count;
  if (out.positions.size() + count > std::numeric_limits<uint32_t>::max())
    r.fail("too many vertices");
  const uint32_t base = static_cast<uint32_t>(out.positions.size());
  const size_t first_index = out.indices.size();
  const PrimitiveViews views{pos, joints, weights, normals, colors, uvs};
  append_vertices(r, where, views, bind, rigid, factor, out);
  append_triangles(r, prim, where, mode, count, base, out);
  if (!normals.data) normals_from_triangles(out, base, first_index);
}

// Bind pose -> rest pose: global rest transform * inverse bind matrix (identity when absent),
// per joint of `skin` into bind.to_rest and its normal matrix; bind.baked where any is not the
// identity. Reader::fail on too few or non-finite matrices.
void bind_to_rest(const Reader& r, const NodeTree& tree, const tinygltf::Skin& skin, const std::string& skin_name,
                  Bind& bind) {
  const size_t joints = skin.joints.size();
  bind.to_rest.resize(joints);
  AccessorView ibm;
  if (skin.inverseBindMatrices >= 0) {
    ibm = view_accessor(r, skin.inverseBindMatrices, skin_name + " inverseBindMatrices",
                        {TINYGLTF_TYPE_MAT4}, {kF32});
    if (ibm.count < joints)
      r.fail(skin_name, " inverseBindMatrices has ", ibm.count, " matrices for ", joints,
             " joints");
  }
  for (size_t k = 0; k < joints; ++k) {
    glm::mat4 m(1.0f);
    for (int c = 0; c < 16 && ibm.data; ++c) m[c / 4][c % 4] = ibm.get(k, c);
    if (!finite(m)) r.fail(skin_name, " inverse bind matrix ", k, " is not finite");
    bind.to_rest[k] = tree.global[skin.joints[k]] * m;
    bind.normal.push_back(glm::transpose(glm::inverse(glm::mat3(bind.to_rest[k]))));
    for (int c = 0; c < 16; ++c)
      bind.baked = bind.baked ||
                   std::abs(bind.to_rest[k][c / 4][c % 4] - (c % 5 == 0 ? 1.0f : 0.0f)) > 1e-5f;
  }
}

}  // namespace

GltfCharacter load_gltf_character(const std::filesystem::path& path, const GltfLoadOptions& options) {
  return parse_gltf_character(read_file(path), path.string(), path.parent_path(), options);
}

GltfCharacter parse_gltf_character(const std::vector<unsigned char>& bytes, const std::string& source,
                                   const std::filesystem::path& base_dir, const GltfLoadOptions& options) {
  const tinygltf::Model model = parse_bytes(bytes, source, base_dir);
  const Reader r{source, model};
  const int node_count = static_cast<int>(model.nodes.size());
  // The skin: the one used by the first node that has a mesh and a skin.
  if (model.skins.empty()) r.fail("no skin (a skinned character needs exactly one skin)");
  int skin_index = -1;
  for (int i = 0; i < node_count && skin_index < 0; ++i) {
    const tinygltf::Node& n = model.nodes[i];
    if (n.skin < 0 || n.mesh < 0) continue;
    if (static_cast<size_t>(n.skin) >= model.skins.size())
      r.fail("node ", i, " refers to skin ", n.skin, " of ", model.skins.size());
    skin_index = n.skin;
  }
  if (skin_index < 0) r.fail("no node has both a mesh and a skin");
  const tinygltf::Skin& skin = model.skins[skin_index];
  const std::string skin_name = cat("skin ", skin_index);
  const NodeTree tree = node_tree(r);

  GltfCharacter out;
  Bind bind;
  std::vector<glm::vec3> position;
  out.skeleton = read_skeleton(r, tree, skin, skin_name, bind.skeleton_index, position);
  try {
    out.skeleton.validate();
  } catch (const std::invalid_argument& e) {
    r.fail(e.what());
  }
  bind_to_rest(r, tree, skin, skin_name, bind);
  // Every primitive of every node skinned by this skin, merged.
  Material material;
  for (int ni = 0; ni < node_count; ++ni) {
    const tinygltf::Node& node = model.nodes[ni];
    if (node.skin != skin_index || node.mesh < 0) continue;
    if (static_cast<size_t>(node.mesh) >= model.meshes.size())
      r.fail("node ", ni, " refers to mesh ", node.mesh, " of ", model.meshes.size());
    for (size_t pi = 0; pi < model.meshes[node.mesh].primitives.size(); ++pi)
      append_primitive(r, node.mesh, pi, bind, out.mesh, material);
  }
  // Rigid attachments.
  for (const std::string& name : options.attach) {
    int ni = 0;
    while (ni < node_count && model.nodes[ni].name != name) ++ni;
    if (ni == node_count) r.fail("attach: no node is named '", name, "'");
    const tinygltf::Node& node = model.nodes[ni];
    if (node.mesh < 0 || static_cast<size_t>(node.mesh) >= model.meshes.size())
      r.fail("attach: node '", name, "' has no mesh");
    if (node.skin >= 0) r.fail("attach: node '", name, "' is skinned (its skin's meshes are loaded anyway)");
    Rigid rigid;
    int joint = -1;
    for (int a = tree.parent[ni]; a >= 0 && joint < 0; a = tree.parent[a])
      for (size_t k = 0; k < skin.joints.size() && joint < 0; ++k)
        if (skin.joints[k] == a) joint = static_cast<int>(k);
    if (joint < 0) r.fail("attach: node '", name, "' is not below a joint of ", skin_name);
    rigid.skin_joint = static_cast<uint16_t>(joint);
    rigid.transform = tree.global[ni];
    rigid.normal = glm::transpose(glm::inverse(glm::mat3(rigid.transform)));
    for (size_t pi = 0; pi < model.meshes[node.mesh].primitives.size(); ++pi)
      append_primitive(r, node.mesh, pi, bind, out.mesh, material, &rigid);
  }
  if (out.mesh.indices.empty()) r.fail("the skinned meshes have no triangles");
  if (material.texture >= 0) {
    out.base_color = decode_gltf_texture(model, material.texture, source);
    out.base_color.factor = material.factor;
  }
  for (const glm::vec3& p : position)
    out.mesh.inverse_bind.push_back(glm::translate(glm::mat4(1.0f), -p));
  try {
    out.mesh.validate(out.skeleton.joint_count());
  } catch (const std::invalid_argument& e) {
    r.fail(e.what());
  }
  return out;
}

}  // namespace crowdsynth
