// glTF characters: save/load round trips of the procedural humanoid, files with rest rotations,
// several roots, unordered joints and quantized attributes, the KayKit Knight from the shared
// folder, and malformed files (tests/bad_inputs/gltf/EXPECTED.txt) that must fail cleanly.
#include "io/gltf_character.h"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <sys/stat.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "anim/humanoid_mesh.h"
#include "base/input_error.h"
#include "io/png_writer.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

// CMU subject 16 retargeted skeleton (as in tests/anim/humanoid_mesh_test.cpp), metres.
Skeleton cmu16_skeleton() {
  Skeleton s;
  auto add = [&](const std::string& name, const std::string& parent, glm::vec3 offset,
                 bool end = false) {
    s.names.push_back(name);
    s.parents.push_back(parent.empty() ? -1 : s.find(parent));
    s.offsets.push_back(offset * 0.01f);
    s.is_end_site.push_back(end ? 1 : 0);
  };
  add("pelvis", "", {0, 87, 0});
  for (const std::string p : {"l", "r"}) {
    const float x = p == "l" ? 1.0f : -1.0f;
    add(p + "femur", "pelvis", {11.45f * x, 0, 0});
    add(p + "tibia", p + "femur", {0, -42.03f, 0});
    add(p + "foot", p + "tibia", {0, -39.93f, 0});
    add(p + "toes", p + "foot", {0, 0, 11.78f});
    add(p + "toes_end", p + "toes", {0, 0, 5}, true);
  }
  add("thorax", "pelvis", {0, 11.26f, -5});
  add("head", "thorax", {0, 43.8f, 0});
  add("head_end", "head", {0, 5, 0}, true);
  for (const std::string p : {"l", "r"}) {
    const float x = p == "l" ? 1.0f : -1.0f;
    add(p + "clavicle", "thorax", {0, 39.86f, 0});
    add(p + "humerus", p + "clavicle", {17.38f * x, 4.96f, 0});
    add(p + "radius", p + "humerus", {0, -27.56f, 0});
    add(p + "hand", p + "radius", {0, -26.93f, 0});
    add(p + "hand_end", p + "hand", {0, -5, 0}, true);
  }
  s.validate();
  return s;
}

std::string load_error(const std::filesystem::path& path) {
  try {
    load_gltf_character(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string read_text(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write_bytes(const std::filesystem::path& path, const std::string& bytes) {
  std::ofstream(path, std::ios::binary) << bytes;
}

void expect_same(const Skeleton& a, const SkinnedMesh& am, const GltfCharacter& b) {
  EXPECT_EQ(a.names, b.skeleton.names);
  EXPECT_EQ(a.parents, b.skeleton.parents);
  EXPECT_EQ(a.is_end_site, b.skeleton.is_end_site);
  ASSERT_EQ(a.offsets.size(), b.skeleton.offsets.size());
  for (size_t j = 0; j < a.offsets.size(); ++j)
    EXPECT_LE(glm::length(a.offsets[j] - b.skeleton.offsets[j]), 1e-6f) << a.names[j];
  const SkinnedMesh& bm = b.mesh;
  ASSERT_EQ(am.vertex_count(), bm.vertex_count());
  EXPECT_EQ(am.indices, bm.indices);
  EXPECT_EQ(am.joints, bm.joints);
  for (size_t v = 0; v < am.vertex_count(); ++v) {
    ASSERT_LE(glm::length(am.positions[v] - bm.positions[v]), 1e-6f) << v;
    ASSERT_LE(glm::length(am.normals[v] - bm.normals[v]), 1e-6f) << v;
    ASSERT_LE(glm::length(am.weights[v] - bm.weights[v]), 1e-6f) << v;
    ASSERT_LE(glm::length(am.colors[v] - bm.colors[v]), 1e-6f) << v;
  }
  ASSERT_EQ(am.inverse_bind.size(), bm.inverse_bind.size());
  for (size_t j = 0; j < am.inverse_bind.size(); ++j)
    for (int c = 0; c < 4; ++c)
      EXPECT_LE(glm::length(am.inverse_bind[j][c] - bm.inverse_bind[j][c]), 1e-6f);
}

TEST(GltfCharacter, RoundTripGlbAndGltf) {
  const std::filesystem::path dir = test::scratch_dir("gltf_round_trip");
  const Skeleton s = cmu16_skeleton();
  const SkinnedMesh m = make_humanoid_mesh(s);
  for (const char* name : {"humanoid.glb", "humanoid.gltf"}) {
    SCOPED_TRACE(name);
    const std::filesystem::path path = dir / name;
    save_gltf_character(path, s, m);
    save_gltf_character(path, s, m);  // overwriting an existing file works too
    EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
    const std::string bytes = read_text(path);
    if (path.extension() == ".glb") {
      EXPECT_EQ(bytes.substr(0, 4), "glTF");
    } else {
      EXPECT_EQ(bytes.substr(0, 1), "{");
      EXPECT_NE(bytes.find("data:application/octet-stream;base64,"), std::string::npos);
    }
    expect_same(s, m, load_gltf_character(path));
  }
}

TEST(GltfCharacter, SaveReportsUnwritablePaths) {
  const Skeleton s = cmu16_skeleton();
  const SkinnedMesh m = make_humanoid_mesh(s);
  const std::filesystem::path dir = test::scratch_dir("gltf_unwritable");
  EXPECT_THROW(save_gltf_character(dir / "no_such_dir" / "x.glb", s, m), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(dir / "no_such_dir"));
}

// A small skinned model written with tinygltf: joints with the given local transforms in a
// chain (or as given by `parents`), one vertex per joint skinned fully to it, and a triangle fan.
struct TestModel {
  std::vector<int> parents;  // node parent of each joint node, -1 for scene roots
  std::vector<glm::vec3> translation;
  std::vector<glm::quat> rotation;
  std::vector<glm::vec3> scale;
  std::vector<int> skin_order;  // skin.joints (node indices)
  bool with_normals = true;
  bool quantized = false;  // u8 joints, normalized u8 weights and colours
};

std::vector<glm::mat4> globals(const TestModel& t) {
  std::vector<glm::mat4> g(t.parents.size());
  for (size_t i = 0; i < g.size(); ++i) {
    glm::mat4 local = glm::translate(glm::mat4(1.0f), t.translation[i]) *
                      glm::mat4_cast(t.rotation[i]) * glm::scale(glm::mat4(1.0f), t.scale[i]);
    g[i] = t.parents[i] >= 0 ? g[t.parents[i]] * local : local;
  }
  return g;
}

// Vertex k sits 0.1 m along x from joint skin_order[k] (in the rest pose) and is bound to it.
void write_test_model(const std::filesystem::path& path, const TestModel& t) {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.buffers.resize(1);
  auto& data = model.buffers[0].data;
  auto add = [&](const void* p, size_t size, int component, int type, size_t count,
                 bool normalized) {
    data.resize((data.size() + 3) / 4 * 4);
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = data.size();
    v.byteLength = size;
    data.insert(data.end(), static_cast<const unsigned char*>(p),
                static_cast<const unsigned char*>(p) + size);
    model.bufferViews.push_back(v);
    tinygltf::Accessor a;
    a.bufferView = static_cast<int>(model.bufferViews.size() - 1);
    a.componentType = component;
    a.type = type;
    a.count = count;
    a.normalized = normalized;
    model.accessors.push_back(a);
    return static_cast<int>(model.accessors.size() - 1);
  };
  const size_t n = t.parents.size();
  for (size_t i = 0; i < n; ++i) {
    tinygltf::Node node;
    node.name = "j" + std::to_string(i);
    node.translation = {t.translation[i].x, t.translation[i].y, t.translation[i].z};
    if (t.rotation[i] != glm::quat(1, 0, 0, 0))
      node.rotation = {t.rotation[i].x, t.rotation[i].y, t.rotation[i].z, t.rotation[i].w};
    if (t.scale[i] != glm::vec3(1.0f)) node.scale = {t.scale[i].x, t.scale[i].y, t.scale[i].z};
    model.nodes.push_back(node);
  }
  for (size_t i = 0; i < n; ++i)
    if (t.parents[i] >= 0) model.nodes[t.parents[i]].children.push_back(static_cast<int>(i));
  const std::vector<glm::mat4> g = globals(t);
  std::vector<glm::vec3> pos, nrm;
  std::vector<glm::mat4> ibm;
  std::vector<uint16_t> joints16;
  std::vector<uint8_t> joints8, weights8, colors8;
  std::vector<glm::vec4> weights;
  for (size_t k = 0; k < t.skin_order.size(); ++k) {
    const glm::mat4& gj = g[t.skin_order[k]];
    ibm.push_back(glm::inverse(gj));
    pos.push_back(glm::vec3(gj[3]) + glm::vec3(0.1f, 0, 0));  // bind pose = rest pose here
    nrm.push_back(glm::vec3(0, 0, 1));
    joints16.insert(joints16.end(), {static_cast<uint16_t>(k), 0, 0, 0});
    joints8.insert(joints8.end(), {static_cast<uint8_t>(k), 0, 0, 0});
    weights.push_back(glm::vec4(1, 0, 0, 0));
    weights8.insert(weights8.end(), {255, 0, 0, 0});
    colors8.insert(colors8.end(), {255, 128, 0, 255});
  }
  tinygltf::Primitive prim;
  prim.mode = TINYGLTF_MODE_TRIANGLE_FAN;
  prim.attributes["POSITION"] = add(pos.data(), pos.size() * 12, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                    TINYGLTF_TYPE_VEC3, pos.size(), false);
  if (t.with_normals)
    prim.attributes["NORMAL"] = add(nrm.data(), nrm.size() * 12, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                    TINYGLTF_TYPE_VEC3, nrm.size(), false);
  if (t.quantized) {
    prim.attributes["JOINTS_0"] =
        add(joints8.data(), joints8.size(), TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
            TINYGLTF_TYPE_VEC4, pos.size(), false);
    prim.attributes["WEIGHTS_0"] =
        add(weights8.data(), weights8.size(), TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
            TINYGLTF_TYPE_VEC4, pos.size(), true);
    prim.attributes["COLOR_0"] =
        add(colors8.data(), colors8.size(), TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE,
            TINYGLTF_TYPE_VEC4, pos.size(), true);
  } else {
    prim.attributes["JOINTS_0"] =
        add(joints16.data(), joints16.size() * 2, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
            TINYGLTF_TYPE_VEC4, pos.size(), false);
    prim.attributes["WEIGHTS_0"] =
        add(weights.data(), weights.size() * 16, TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4,
            pos.size(), false);
  }
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(prim);
  model.meshes.push_back(mesh);
  tinygltf::Skin skin;
  skin.joints = t.skin_order;
  skin.inverseBindMatrices = add(ibm.data(), ibm.size() * 64, TINYGLTF_COMPONENT_TYPE_FLOAT,
                                 TINYGLTF_TYPE_MAT4, ibm.size(), false);
  model.skins.push_back(skin);
  tinygltf::Node mesh_node;
  mesh_node.mesh = 0;
  mesh_node.skin = 0;
  model.nodes.push_back(mesh_node);
  tinygltf::Scene scene;
  for (size_t i = 0; i <= n; ++i)
    if (i == n || t.parents[i] < 0) scene.nodes.push_back(static_cast<int>(i));
  model.scenes.push_back(scene);
  tinygltf::TinyGLTF writer;
  std::ofstream out(path, std::ios::binary);
  ASSERT_TRUE(writer.WriteGltfSceneToStream(&model, out, false, true));
}

TestModel chain3() {
  TestModel t;
  t.parents = {-1, 0, 1};
  t.translation = {{0, 1, 0}, {0, 0.5f, 0}, {0, 0.5f, 0}};
  t.rotation = {glm::quat(1, 0, 0, 0), glm::angleAxis(1.5707963f, glm::vec3(0, 0, 1)),
                glm::quat(1, 0, 0, 0)};
  t.scale = {glm::vec3(1.0f), glm::vec3(2.0f), glm::vec3(1.0f)};
  t.skin_order = {0, 1, 2};
  return t;
}

// Rest rotations and scales are baked: offsets are world-space displacements, the mesh is in the
// rest pose, and skinning with identity rotations reproduces it.
TEST(GltfCharacter, BakesRestRotationsAndScale) {
  const std::filesystem::path path = test::scratch_dir("gltf_rest_rotation") / "chain.glb";
  const TestModel t = chain3();
  write_test_model(path, t);
  const GltfCharacter c = load_gltf_character(path);
  ASSERT_EQ(c.skeleton.joint_count(), 3);
  EXPECT_EQ(c.skeleton.parents, (std::vector<int32_t>{-1, 0, 1}));
  const std::vector<glm::mat4> g = globals(t);
  // Node 1 is rotated 90 degrees about z and scaled 2: its child's +0.5 y lands at -1 x.
  EXPECT_LE(glm::length(c.skeleton.offsets[0] - glm::vec3(0, 1, 0)), 1e-6f);
  EXPECT_LE(glm::length(c.skeleton.offsets[1] - glm::vec3(0, 0.5f, 0)), 1e-6f);
  EXPECT_LE(glm::length(c.skeleton.offsets[2] - glm::vec3(-1.0f, 0, 0)), 1e-5f);
  for (int k = 0; k < 3; ++k) {
    EXPECT_LE(glm::length(c.mesh.positions[k] - (glm::vec3(g[k][3]) + glm::vec3(0.1f, 0, 0))),
              1e-5f);
    EXPECT_EQ(c.mesh.joints[k][0], k);
    // inverse_bind is the inverse of the baked (translation-only) rest pose.
    EXPECT_LE(glm::length(glm::vec3(c.mesh.inverse_bind[k][3]) + glm::vec3(g[k][3])), 1e-5f);
  }
  EXPECT_EQ(c.mesh.triangle_count(), 1u);  // a three-vertex fan
}

TEST(GltfCharacter, ReordersJointsAndAddsARootForSeveralRoots) {
  const std::filesystem::path dir = test::scratch_dir("gltf_reorder");
  TestModel t = chain3();
  t.skin_order = {2, 0, 1};  // child listed first
  write_test_model(dir / "unordered.glb", t);
  GltfCharacter c = load_gltf_character(dir / "unordered.glb");
  EXPECT_EQ(c.skeleton.names, (std::vector<std::string>{"j0", "j1", "j2"}));
  // Vertex 0 was bound to skin joint 0 = node 2, which is skeleton joint 2 now.
  EXPECT_EQ(c.mesh.joints[0][0], 2);
  EXPECT_EQ(c.mesh.joints[1][0], 0);

  TestModel two;
  two.parents = {-1, -1, 1};
  two.translation = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}};
  two.rotation = {glm::quat(1, 0, 0, 0), glm::quat(1, 0, 0, 0), glm::quat(1, 0, 0, 0)};
  two.scale = {glm::vec3(1.0f), glm::vec3(1.0f), glm::vec3(1.0f)};
  two.skin_order = {0, 1, 2};
  two.with_normals = false;
  two.quantized = true;
  write_test_model(dir / "two_roots.glb", two);
  c = load_gltf_character(dir / "two_roots.glb");
  EXPECT_EQ(c.skeleton.names, (std::vector<std::string>{"gltf_root", "j0", "j1", "j2"}));
  EXPECT_EQ(c.skeleton.parents, (std::vector<int32_t>{-1, 0, 0, 2}));
  EXPECT_LE(glm::length(c.skeleton.offsets[1] - glm::vec3(1, 0, 0)), 0.0f);
  EXPECT_LE(glm::length(c.skeleton.offsets[3] - glm::vec3(0, 1, 0)), 0.0f);
  EXPECT_EQ(c.mesh.joints[1][0], 2);
  EXPECT_FLOAT_EQ(c.mesh.weights[1][0], 1.0f);
  EXPECT_NEAR(c.mesh.colors[0].g, 128.0f / 255.0f, 1e-6f);
  // No NORMAL: computed, unit length.
  EXPECT_NEAR(glm::length(c.mesh.normals[0]), 1.0f, 1e-5f);
}

// The files a glTF names by URI are inputs too: a FIFO (which blocked the loader forever) or a
// device is refused with one line naming it, before anything is read from it.
TEST(GltfCharacter, ReferencedFilesMustBeRegularFiles) {
  const std::filesystem::path dir = test::scratch_dir("gltf_referenced_files");
  const std::filesystem::path fifo = dir / "buffer.fifo";
  std::filesystem::remove(fifo);
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  nlohmann::json doc = nlohmann::json::parse(
      read_text(test::source_dir() / "tests" / "bad_inputs" / "character" / "tiny_legs.gltf"));
  ASSERT_TRUE(doc["buffers"][0]["uri"].get<std::string>().rfind("data:", 0) == 0);
  for (const auto& [uri, what] :
       {std::pair<std::string, std::string>{"buffer.fifo", "a FIFO (named pipe)"},
        {std::filesystem::relative("/dev/zero", dir).string(), "a character device"}}) {
    doc["buffers"][0]["uri"] = uri;
    const std::filesystem::path path = dir / "external.gltf";
    std::ofstream(path) << doc.dump();
    const std::string error = load_error(path);
    EXPECT_NE(error.find(uri + ": the file the glTF names is " + what + ", not a regular file"),
              std::string::npos)
        << error;
    EXPECT_EQ(error.rfind(path.string() + ": ", 0), 0u) << error;
  }
}

TEST(GltfCharacter, LoadsTheKnight) {
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  const GltfCharacter c = load_gltf_character(mocap / "kaykit-adventurers" / "Knight.glb");
  // One skin of 41 joints; six skinned meshes (arms, body, head, legs) merged: 486 + 486 + 1141 +
  // 727 + 438 + 438 vertices and (1782 + 1782 + 3156 + 2868 + 1428 + 1428) / 3 triangles.
  EXPECT_EQ(c.skeleton.joint_count(), 41);
  EXPECT_EQ(c.mesh.vertex_count(), 3716u);
  EXPECT_EQ(c.mesh.triangle_count(), 4148u);
  EXPECT_EQ(c.skeleton.names[0], "root");
  for (const char* name : {"hips", "spine", "chest", "head", "upperarm.l", "lowerleg.r", "toes.l"})
    EXPECT_GE(c.skeleton.find(name), 0) << name;
  EXPECT_NO_THROW(c.mesh.validate(c.skeleton.joint_count()));
  float lo = 1e9f, hi = -1e9f;
  for (const glm::vec3& p : c.mesh.positions) lo = std::min(lo, p.y), hi = std::max(hi, p.y);
  EXPECT_NEAR(lo, 0.0f, 0.01f);    // feet on the ground
  EXPECT_NEAR(hi, 2.315f, 0.01f);  // top of the helmeted head (a big-headed toy figure)
  // The base-colour texture (a 1024 x 1024 PNG palette) and a texture coordinate per vertex.
  EXPECT_EQ(c.base_color.width, 1024u);
  EXPECT_EQ(c.base_color.height, 1024u);
  ASSERT_EQ(c.base_color.rgba.size(), 1024u * 1024u * 4u);
  ASSERT_EQ(c.mesh.uvs.size(), c.mesh.vertex_count());
  std::set<uint32_t> colours;  // the texels under the vertices: many palette colours, opaque
  for (const glm::vec2& uv : c.mesh.uvs) {
    EXPECT_TRUE(uv.x >= 0.0f && uv.x <= 1.0f && uv.y >= 0.0f && uv.y <= 1.0f);
    const uint32_t x = std::min(1023u, uint32_t(uv.x * 1024.0f)), y = std::min(1023u, uint32_t(uv.y * 1024.0f));
    const uint8_t* t = &c.base_color.rgba[(size_t(y) * 1024 + x) * 4];
    EXPECT_EQ(t[3], 255);
    colours.insert(uint32_t(t[0]) << 16 | uint32_t(t[1]) << 8 | t[2]);
  }
  EXPECT_GT(colours.size(), 10u);
}

// Rigid props (GltfLoadOptions::attach): the helmet and the cape join the merged mesh in their
// rest pose, every vertex fully on the joint above them (head, chest), with texture coordinates.
TEST(GltfCharacter, AttachesRigidPropsToTheJointAboveThem) {
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  const std::filesystem::path knight = mocap / "kaykit-adventurers" / "Knight.glb";
  const GltfCharacter plain = load_gltf_character(knight);
  const GltfCharacter c = load_gltf_character(knight, GltfLoadOptions{{"Knight_Helmet", "Knight_Cape"}});
  ASSERT_GT(c.mesh.vertex_count(), plain.mesh.vertex_count());
  EXPECT_GT(c.mesh.triangle_count(), plain.mesh.triangle_count());
  EXPECT_EQ(c.mesh.uvs.size(), c.mesh.vertex_count());
  const int head = c.skeleton.find("head"), chest = c.skeleton.find("chest");
  int on_head = 0, on_chest = 0;
  float top = -1e9f;
  for (size_t v = plain.mesh.vertex_count(); v < c.mesh.vertex_count(); ++v) {
    EXPECT_EQ(c.mesh.weights[v], glm::vec4(1, 0, 0, 0));
    on_head += c.mesh.joints[v][0] == head;
    on_chest += c.mesh.joints[v][0] == chest;
    top = std::max(top, c.mesh.positions[v].y);
  }
  EXPECT_EQ(on_head + on_chest, int(c.mesh.vertex_count() - plain.mesh.vertex_count()));
  EXPECT_GT(on_head, 0);
  EXPECT_GT(on_chest, 0);
  EXPECT_GT(top, 2.0f);  // the helmet sits on the (2.3-unit-tall) figure's head, not at the origin
  for (const char* bad : {"no_such_node", "hips", "Knight_Body"}) {
    try {
      load_gltf_character(knight, GltfLoadOptions{{bad}});
      ADD_FAILURE() << bad << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("attach: ")), std::string::npos) << e.what();
    }
  }
}

// Each bad file fails with an InputError naming the file and containing the expected text.
TEST(GltfCharacter, MalformedFilesFailCleanly) {
  const std::filesystem::path dir = test::source_dir() / "tests" / "bad_inputs" / "gltf";
  int count = 0;
  for (const auto& [name, fields] : test::read_corpus_manifest(dir, 2)) {
    const std::string& expected = fields[1];
    const std::string message = load_error(dir / name);
    EXPECT_NE(message.find(name), std::string::npos) << name << ": " << message;
    EXPECT_NE(message.find(expected), std::string::npos) << name << ": got \"" << message << "\"";
    ++count;
  }
  EXPECT_GE(count, 30);
  // The file the bad ones were derived from loads.
  EXPECT_EQ(load_error(dir / "valid_minimal.gltf"), "");
}

// The humanoid saved as .gltf, then textured by hand: a 2 x 2 PNG (tex.png), TEXCOORD_0 from
// uv.bin (every vertex at (0.25, 0.25)), material 0 with the texture and `factor`; with
// `second_factor`, the primitive is drawn a second time with material 1 (same texture, that factor).
std::filesystem::path textured_humanoid(const std::filesystem::path& dir, const std::vector<double>& factor,
                                        const std::vector<double>& second_factor = {}) {
  const Skeleton s = cmu16_skeleton();
  const SkinnedMesh mesh = make_humanoid_mesh(s);
  save_gltf_character(dir / "plain.gltf", s, mesh);
  nlohmann::json j = nlohmann::json::parse(read_text(dir / "plain.gltf"));
  const std::vector<uint8_t> texels = {200, 180, 160, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 0, 255, 255};
  write_png(dir / "tex.png", texels, 2, 2);
  std::vector<float> uv(2 * mesh.vertex_count(), 0.25f);
  write_bytes(dir / "uv.bin", std::string(reinterpret_cast<const char*>(uv.data()), uv.size() * sizeof(float)));
  const int buffer = int(j["buffers"].size()), view = int(j["bufferViews"].size()), accessor = int(j["accessors"].size());
  j["buffers"].push_back({{"uri", "uv.bin"}, {"byteLength", uv.size() * sizeof(float)}});
  j["bufferViews"].push_back({{"buffer", buffer}, {"byteLength", uv.size() * sizeof(float)}});
  j["accessors"].push_back({{"bufferView", view}, {"componentType", 5126}, {"count", mesh.vertex_count()}, {"type", "VEC2"}});
  j["images"] = nlohmann::json::array({{{"uri", "tex.png"}}});
  j["textures"] = nlohmann::json::array({{{"source", 0}}});
  nlohmann::json& prim = j["meshes"][0]["primitives"][0];
  prim["attributes"]["TEXCOORD_0"] = accessor;
  prim["material"] = 0;
  j["materials"] = nlohmann::json::array(
      {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"baseColorFactor", factor}}}}});
  if (!second_factor.empty()) {
    j["materials"].push_back({{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}, {"baseColorFactor", second_factor}}}});
    nlohmann::json again = prim;
    again["material"] = 1;
    j["meshes"][0]["primitives"].push_back(again);
  }
  write_bytes(dir / "textured.gltf", j.dump());
  return dir / "textured.gltf";
}

// glTF 2.0: base colour = baseColorFactor x texture sample (x COLOR_0). The factor of a textured
// character goes with its texture (drawn by character_textured.frag); COLOR_0 stays unscaled.
TEST(GltfCharacter, TexturedMaterialKeepsItsBaseColorFactor) {
  const std::filesystem::path dir = test::scratch_dir("gltf_factor");
  const GltfCharacter c = load_gltf_character(textured_humanoid(dir, {0.9, 0.45, 0.2, 1.0}));
  EXPECT_EQ(c.base_color.width, 2u);
  EXPECT_EQ(c.base_color.height, 2u);
  EXPECT_EQ(c.base_color.rgba,
            (std::vector<uint8_t>{200, 180, 160, 255, 0, 255, 0, 255, 0, 0, 255, 255, 255, 0, 255, 255}));
  EXPECT_EQ(c.base_color.factor, glm::vec4(0.9f, 0.45f, 0.2f, 1.0f));
  const SkinnedMesh plain = make_humanoid_mesh(cmu16_skeleton());
  ASSERT_EQ(c.mesh.colors.size(), plain.colors.size());
  for (size_t v = 0; v < plain.colors.size(); ++v) ASSERT_LE(glm::length(c.mesh.colors[v] - plain.colors[v]), 1e-6f);
  for (const glm::vec2& uv : c.mesh.uvs) ASSERT_EQ(uv, glm::vec2(0.25f));
  // The same factor on two primitives is one material colour; two factors are not supported.
  const GltfCharacter twice = load_gltf_character(textured_humanoid(dir, {0.9, 0.45, 0.2, 1.0}, {0.9, 0.45, 0.2, 1.0}));
  EXPECT_EQ(twice.base_color.factor, glm::vec4(0.9f, 0.45f, 0.2f, 1.0f));
  const std::string two = load_error(textured_humanoid(dir, {0.9, 0.45, 0.2, 1.0}, {1.0, 1.0, 1.0, 1.0}));
  EXPECT_NE(two.find("textured.gltf: mesh 0 primitive 1: baseColorFactor (1, 1, 1, 1) differs from an earlier "
                     "primitive's (0.9, 0.45, 0.2, 1): one base colour per textured character"),
            std::string::npos)
      << two;
  EXPECT_NE(load_error(textured_humanoid(dir, {0.9, -0.5, 0.2, 1.0})).find("baseColorFactor must be finite and non-negative"),
            std::string::npos);
}

TEST(GltfCharacter, BadFilesMadeHere) {
  const std::filesystem::path dir = test::scratch_dir("gltf_bad");
  write_bytes(dir / "garbage.glb", std::string("\x01\x02garbage\xff\xfe", 12));
  EXPECT_NE(load_error(dir / "garbage.glb").find("not a valid glTF"), std::string::npos);
  const Skeleton s = cmu16_skeleton();
  save_gltf_character(dir / "good.glb", s, make_humanoid_mesh(s));
  const std::string good = read_text(dir / "good.glb");
  write_bytes(dir / "truncated.glb", good.substr(0, good.size() / 3));
  EXPECT_NE(load_error(dir / "truncated.glb").find("truncated GLB"), std::string::npos);
  write_bytes(dir / "no_skin.gltf",
              R"({"asset":{"version":"2.0"},"nodes":[{"name":"a"}],"scenes":[{"nodes":[0]}]})");
  EXPECT_NE(load_error(dir / "no_skin.gltf").find("no skin"), std::string::npos);
  save_gltf_character(dir / "good.gltf", s, make_humanoid_mesh(s));
  std::string text = read_text(dir / "good.gltf");
  const size_t at = text.find("\"POSITION\":");
  ASSERT_NE(at, std::string::npos);
  const size_t value = text.find_first_of("0123456789", at);
  text.replace(value, text.find_first_not_of("0123456789", value) - value, "1234");
  write_bytes(dir / "bad_accessor.gltf", text);
  EXPECT_NE(load_error(dir / "bad_accessor.gltf").find("accessor 1234 is out of range"),
            std::string::npos)
      << load_error(dir / "bad_accessor.gltf");
  EXPECT_NE(load_error(dir / "missing.glb").find("does not exist"), std::string::npos);
}

}  // namespace
}  // namespace crowdsynth
