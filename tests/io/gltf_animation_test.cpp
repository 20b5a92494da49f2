// Animated glTF export: files written by save_gltf_animation re-imported with tinygltf (no
// warnings), checked structurally by a small validator written here (accessor ranges, alignment,
// strides, sampler inputs, unit quaternions, skins, hierarchy), then evaluated by an independent
// glTF animation sampler (channels at keyframe times, node hierarchy composed) and compared with
// the CPU animation's forward kinematics (world joints) of the same characters at the same steps.
#include "io/gltf_animation.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tiny_gltf.h>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "anim/forward_kinematics.h"
#include "anim/humanoid_mesh.h"
#include "anim/synthesized_walk.h"
#include "crowd/crowd_test_util.h"
#include "crowd/scene_bodies.h"
#include "crowd/scene_recording.h"
#include "io/gltf_character.h"
#include "support/test_data.h"

namespace crowdsynth {
namespace {

tinygltf::Model reimport(const std::filesystem::path& path) {
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  const bool binary = path.extension() == ".glb";
  const bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, path.string())
                         : loader.LoadASCIIFromFile(&model, &err, &warn, path.string());
  EXPECT_TRUE(ok) << err;
  EXPECT_EQ(err, "");
  EXPECT_EQ(warn, "");
  return model;
}

size_t component_size(int type) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 2;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return 4;
    default:
      return 0;
  }
}

// Float elements of a tightly packed or strided float accessor (components per element in n).
std::vector<float> floats_of(const tinygltf::Model& m, int index, int* n = nullptr) {
  const tinygltf::Accessor& a = m.accessors.at(size_t(index));
  EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  const int comps = tinygltf::GetNumComponentsInType(uint32_t(a.type));
  if (n) *n = comps;
  const tinygltf::BufferView& v = m.bufferViews.at(size_t(a.bufferView));
  const size_t stride = v.byteStride ? v.byteStride : size_t(comps) * 4;
  const unsigned char* base =
      m.buffers.at(size_t(v.buffer)).data.data() + v.byteOffset + a.byteOffset;
  std::vector<float> out(a.count * size_t(comps));
  for (size_t e = 0; e < a.count; ++e)
    std::memcpy(&out[e * size_t(comps)], base + e * stride, size_t(comps) * 4);
  return out;
}

// The structural rules of glTF 2.0 this exporter has to keep (Khronos validator's subset).
void check_structure(const tinygltf::Model& m) {
  for (size_t i = 0; i < m.bufferViews.size(); ++i) {
    const tinygltf::BufferView& v = m.bufferViews[i];
    ASSERT_LT(size_t(v.buffer), m.buffers.size());
    EXPECT_LE(v.byteOffset + v.byteLength, m.buffers[size_t(v.buffer)].data.size()) << "view " << i;
    EXPECT_EQ(v.byteOffset % 4, 0u) << "view " << i;
    EXPECT_TRUE(v.byteStride == 0 ||
                (v.byteStride >= 4 && v.byteStride <= 252 && v.byteStride % 4 == 0));
  }
  for (size_t i = 0; i < m.accessors.size(); ++i) {
    const tinygltf::Accessor& a = m.accessors[i];
    ASSERT_GE(a.bufferView, 0);
    ASSERT_LT(size_t(a.bufferView), m.bufferViews.size());
    const tinygltf::BufferView& v = m.bufferViews[size_t(a.bufferView)];
    const size_t comp = component_size(a.componentType);
    ASSERT_GT(comp, 0u) << "accessor " << i;
    const size_t element = comp * size_t(tinygltf::GetNumComponentsInType(uint32_t(a.type)));
    const size_t stride = v.byteStride ? v.byteStride : element;
    EXPECT_GE(stride, element);
    EXPECT_GT(a.count, 0u);
    EXPECT_LE(a.byteOffset + stride * (a.count - 1) + element, v.byteLength) << "accessor " << i;
    EXPECT_EQ((v.byteOffset + a.byteOffset) % comp, 0u) << "accessor " << i;
  }
  // Vertex attributes: 4-byte aligned elements, ARRAY_BUFFER views, POSITION with exact min/max.
  for (const tinygltf::Mesh& mesh : m.meshes)
    for (const tinygltf::Primitive& p : mesh.primitives) {
      for (const auto& [name, index] : p.attributes) {
        const tinygltf::Accessor& a = m.accessors[size_t(index)];
        const tinygltf::BufferView& v = m.bufferViews[size_t(a.bufferView)];
        EXPECT_EQ(v.target, TINYGLTF_TARGET_ARRAY_BUFFER) << name;
        EXPECT_EQ((v.byteOffset + a.byteOffset) % 4, 0u) << name;
        EXPECT_EQ(a.count, m.accessors[size_t(p.attributes.at("POSITION"))].count) << name;
      }
      const tinygltf::Accessor& pos = m.accessors[size_t(p.attributes.at("POSITION"))];
      ASSERT_EQ(pos.minValues.size(), 3u);
      ASSERT_EQ(pos.maxValues.size(), 3u);
      const std::vector<float> xyz = floats_of(m, p.attributes.at("POSITION"));
      for (int c = 0; c < 3; ++c) {
        float lo = 1e30f, hi = -1e30f;
        for (size_t e = 0; e < pos.count; ++e)
          lo = std::min(lo, xyz[e * 3 + size_t(c)]), hi = std::max(hi, xyz[e * 3 + size_t(c)]);
        EXPECT_EQ(float(pos.minValues[size_t(c)]), lo);
        EXPECT_EQ(float(pos.maxValues[size_t(c)]), hi);
      }
      ASSERT_GE(p.indices, 0);
      EXPECT_EQ(m.bufferViews[size_t(m.accessors[size_t(p.indices)].bufferView)].target,
                TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
    }
  // Hierarchy: every node has at most one parent, children in range, no cycles (a tree walk from
  // the scene roots reaches every node exactly once).
  std::vector<int> parents(m.nodes.size(), 0);
  for (const tinygltf::Node& n : m.nodes)
    for (int c : n.children) {
      ASSERT_LT(size_t(c), m.nodes.size());
      ++parents[size_t(c)];
    }
  for (size_t i = 0; i < parents.size(); ++i) EXPECT_LE(parents[i], 1) << "node " << i;
  std::vector<int> seen(m.nodes.size(), 0), stack(m.scenes.at(0).nodes);
  while (!stack.empty()) {
    const int n = stack.back();
    stack.pop_back();
    ASSERT_EQ(seen[size_t(n)]++, 0) << "node " << n << " reached twice";
    for (int c : m.nodes[size_t(n)].children) stack.push_back(c);
  }
  for (size_t i = 0; i < seen.size(); ++i)
    EXPECT_EQ(seen[i], 1) << "node " << i << " not in the scene";
  // Skins: joints in range, one inverse bind matrix per joint.
  for (const tinygltf::Skin& s : m.skins) {
    for (int j : s.joints) EXPECT_LT(size_t(j), m.nodes.size());
    ASSERT_GE(s.inverseBindMatrices, 0);
    EXPECT_EQ(m.accessors[size_t(s.inverseBindMatrices)].count, s.joints.size());
    EXPECT_EQ(m.accessors[size_t(s.inverseBindMatrices)].type, TINYGLTF_TYPE_MAT4);
  }
  // Animations: float scalar inputs with min/max equal to the first and last time, strictly
  // increasing; outputs with as many elements; unit quaternions; one channel per node and path.
  for (const tinygltf::Animation& anim : m.animations) {
    std::map<std::pair<int, std::string>, int> targets;
    for (const tinygltf::AnimationChannel& ch : anim.channels) {
      ASSERT_LT(size_t(ch.sampler), anim.samplers.size());
      ASSERT_LT(size_t(ch.target_node), m.nodes.size());
      EXPECT_EQ(targets[std::make_pair(ch.target_node, ch.target_path)]++, 0)
          << "two channels on one target";
      const tinygltf::AnimationSampler& s = anim.samplers[size_t(ch.sampler)];
      EXPECT_EQ(s.interpolation, "LINEAR");
      const tinygltf::Accessor& in = m.accessors[size_t(s.input)];
      EXPECT_EQ(in.type, TINYGLTF_TYPE_SCALAR);
      const std::vector<float> t = floats_of(m, s.input);
      ASSERT_EQ(in.minValues.size(), 1u);
      ASSERT_EQ(in.maxValues.size(), 1u);
      EXPECT_EQ(float(in.minValues[0]), t.front());
      EXPECT_EQ(float(in.maxValues[0]), t.back());
      for (size_t k = 1; k < t.size(); ++k) ASSERT_GT(t[k], t[k - 1]) << "keyframe " << k;
      int comps = 0;
      const std::vector<float> out = floats_of(m, s.output, &comps);
      EXPECT_EQ(m.accessors[size_t(s.output)].count, in.count);
      if (ch.target_path == "rotation") {
        ASSERT_EQ(comps, 4);
        for (size_t e = 0; e < out.size(); e += 4) {
          const float norm = std::sqrt(out[e] * out[e] + out[e + 1] * out[e + 1] +
                                       out[e + 2] * out[e + 2] + out[e + 3] * out[e + 3]);
          ASSERT_NEAR(norm, 1.0f, 1e-6f);
        }
      } else {
        EXPECT_EQ(ch.target_path, "translation");
        EXPECT_EQ(comps, 3);
      }
    }
  }
}

// An independent evaluator of the file: node local transforms with the animation's channels
// sampled at keyframe k (exact keyframe, no interpolation), composed from the scene roots.
std::vector<glm::mat4> evaluate_nodes(const tinygltf::Model& m, size_t k) {
  std::vector<glm::vec3> t(m.nodes.size(), glm::vec3(0.0f)), s(m.nodes.size(), glm::vec3(1.0f));
  std::vector<glm::quat> r(m.nodes.size(), glm::quat(1, 0, 0, 0));
  for (size_t i = 0; i < m.nodes.size(); ++i) {
    const tinygltf::Node& n = m.nodes[i];
    EXPECT_TRUE(n.matrix.empty());
    if (n.scale.size() == 3) s[i] = glm::vec3(n.scale[0], n.scale[1], n.scale[2]);
    if (n.translation.size() == 3)
      t[i] = glm::vec3(n.translation[0], n.translation[1], n.translation[2]);
    if (n.rotation.size() == 4)
      r[i] = glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]),
                       float(n.rotation[2]));
  }
  for (const tinygltf::AnimationChannel& ch : m.animations.at(0).channels) {
    const std::vector<float> v = floats_of(m, m.animations[0].samplers[size_t(ch.sampler)].output);
    const size_t n = size_t(ch.target_node);
    if (ch.target_path == "translation") {
      t[n] = glm::vec3(v[k * 3], v[k * 3 + 1], v[k * 3 + 2]);
    } else {
      r[n] = glm::quat(v[k * 4 + 3], v[k * 4], v[k * 4 + 1], v[k * 4 + 2]);
    }
  }
  std::vector<glm::mat4> global(m.nodes.size(), glm::mat4(1.0f));
  std::vector<std::pair<int, glm::mat4>> stack;
  for (int root : m.scenes.at(0).nodes) stack.push_back({root, glm::mat4(1.0f)});
  while (!stack.empty()) {
    const auto [node, parent] = stack.back();
    stack.pop_back();
    global[size_t(node)] =
        parent * glm::translate(glm::mat4(1.0f), t[size_t(node)]) * glm::mat4_cast(r[size_t(node)]) *
        glm::scale(glm::mat4(1.0f), s[size_t(node)]);
    for (int c : m.nodes[size_t(node)].children) stack.push_back({c, global[size_t(node)]});
  }
  return global;
}

// The largest differences between the file's joints (evaluate_nodes) and the CPU animation's
// world joints of the same characters at every keyframe's simulation step: joint positions
// (metres) and joint axes, each axis divided by its character's track scale.
struct JointTwinErrors {
  float position = 0.0f, axis = 0.0f;
};
JointTwinErrors joint_twin_errors(const Scene& scene, const SynergyModel& model, const tinygltf::Model& m,
                                  const SceneKeyframes& keys, const std::vector<int>& characters,
                                  const std::vector<GltfCharacterTrack>& tracks) {
  const int joints = model.skeleton.joint_count();
  SceneRunner twin(scene, model, false);
  JointTwinErrors e;
  for (size_t k = 0; k < keys.steps.size(); ++k) {
    while (twin.simulation().steps() < keys.steps[k]) twin.step();
    const std::vector<glm::mat4> global = evaluate_nodes(m, k);
    for (size_t c = 0; c < characters.size(); ++c)
      for (int j = 0; j < joints; ++j) {
        const glm::mat4& cpu =
            twin.cpu_animation()->world_joints()[size_t(characters[c]) * size_t(joints) + size_t(j)];
        const glm::mat4& file = global[size_t(m.skins[c].joints[size_t(j)])];
        e.position = std::max(e.position, glm::length(glm::vec3(cpu[3]) - glm::vec3(file[3])));
        for (int a = 0; a < 3; ++a)
          e.axis = std::max(e.axis, glm::length(glm::vec3(cpu[a]) - glm::vec3(file[a])) / tracks[c].scale);
      }
  }
  return e;
}

const char* kAnimationSuffix[] = {".glb", ".gltf"};

class GltfAnimationExport : public ::testing::TestWithParam<const char*> {};

// Three characters of the folk-dance scene (dancers on a circle: heading and root turn all the
// time) for 2 s at 30 fps, written, re-imported and compared with a second run of the same scene.
TEST_P(GltfAnimationExport, SceneRoundTripMatchesCpuForwardKinematics) {
  const SynergyModel& model = test::default_model();
  const Scene scene = test::shipped_scene("folk-dance");
  const std::vector<int> characters = {0, 5, 12};
  const SceneKeyframes keys = scene_keyframes(scene.dt, 2.0, 30.0);
  ASSERT_EQ(keys.times.size(), 61u);  // seconds x fps + 1
  std::vector<GltfCharacterTrack> tracks;
  {
    SceneRunner runner(scene, model, false);
    tracks = record_scene(runner, characters, keys);
  }
  const std::filesystem::path path =
      test::scratch_dir("gltf_animation") / (std::string("crowd") + GetParam());
  const SkinnedMesh mesh = make_humanoid_mesh(model.skeleton);
  save_gltf_animation(path, model.skeleton, mesh, keys.times, tracks);
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
  const tinygltf::Model m = reimport(path);
  check_structure(m);

  const int joints = model.skeleton.joint_count();
  ASSERT_EQ(m.skins.size(), characters.size());
  ASSERT_EQ(m.meshes.size(), characters.size());
  ASSERT_EQ(m.nodes.size(), characters.size() * size_t(joints + 2));  // joints, mesh, the character's own node
  ASSERT_EQ(m.animations.size(), 1u);
  EXPECT_EQ(m.animations[0].channels.size(), characters.size() * size_t(joints + 1));
  const tinygltf::Accessor& input = m.accessors[size_t(m.animations[0].samplers[0].input)];
  EXPECT_EQ(input.count, 61u);
  EXPECT_EQ(input.minValues[0], 0.0);
  EXPECT_NEAR(input.maxValues[0], 2.0, 1e-6);
  for (const tinygltf::Node& n : m.nodes) EXPECT_TRUE(n.scale.empty()) << n.name;  // all at size 1
  // Each skin lists its character's joints in skeleton order; their parents mirror the skeleton.
  std::vector<int> parent_node(m.nodes.size(), -1);
  for (size_t n = 0; n < m.nodes.size(); ++n)
    for (int c : m.nodes[n].children) parent_node[size_t(c)] = int(n);
  for (size_t c = 0; c < characters.size(); ++c) {
    const tinygltf::Skin& skin = m.skins[c];
    ASSERT_EQ(skin.joints.size(), size_t(joints));
    for (int j = 0; j < joints; ++j) {
      const tinygltf::Node& node = m.nodes[size_t(skin.joints[size_t(j)])];
      EXPECT_EQ(node.name,
                "c" + std::to_string(characters[c]) + "_" + model.skeleton.names[size_t(j)]);
      EXPECT_EQ(node.extras.Has(kGltfEndSiteExtra), model.skeleton.is_end_site[size_t(j)] != 0);
      const int p = model.skeleton.parents[size_t(j)];
      if (p >= 0) {
        EXPECT_EQ(parent_node[size_t(skin.joints[size_t(j)])], skin.joints[size_t(p)]);
      }
    }
    // One skeleton tree per character (an importer such as Blender makes one armature of each):
    // the root joint hangs from the character's own identity node "c<i>", a scene root that
    // holds nothing else and that no other character shares.
    const int holder = parent_node[size_t(skin.joints[0])];
    ASSERT_GE(holder, 0) << "the root joint is a scene root";
    const tinygltf::Node& h = m.nodes[size_t(holder)];
    EXPECT_EQ(h.name, "c" + std::to_string(characters[c]));
    EXPECT_EQ(h.children, std::vector<int>{skin.joints[0]});
    EXPECT_TRUE(h.translation.empty() && h.rotation.empty() && h.matrix.empty() && h.mesh < 0);
    EXPECT_EQ(parent_node[size_t(holder)], -1);
    EXPECT_NE(std::find(m.scenes[0].nodes.begin(), m.scenes[0].nodes.end(), holder), m.scenes[0].nodes.end());
    for (size_t o = 0; o < c; ++o) EXPECT_NE(parent_node[size_t(m.skins[o].joints[0])], holder);
    // Inverse bind matrices invert the rest pose the mesh was built in.
    std::vector<glm::mat4> rest(static_cast<size_t>(joints));
    rest_pose(model.skeleton, rest);
    const std::vector<float> ibm = floats_of(m, skin.inverseBindMatrices);
    for (int j = 0; j < joints; ++j) {
      const glm::mat4 product = glm::make_mat4(&ibm[size_t(j) * 16]) * rest[size_t(j)];
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) EXPECT_NEAR(product[a][b], a == b ? 1.0f : 0.0f, 1e-6f);
    }
  }

  // Twin: the file's joint world positions at every keyframe vs the CPU animation's world joints
  // at the same simulation step. Float rounding only (local-rotation recovery, quaternion round
  // trip, composing the chain again): measured max 1.01 um and 7.3e-7 on the unit axes (printed
  // below); bounds 10 um and 1e-5, far below any visible error (a wrong axis order, sign or
  // channel would be centimetres).
  const JointTwinErrors twin = joint_twin_errors(scene, model, m, keys, characters, tracks);
  const float max_error = twin.position, max_axis_error = twin.axis;
  std::printf("max joint position error %.3g m, max joint axis error %.3g\n", double(max_error),
              double(max_axis_error));
  EXPECT_LT(max_error, 1e-5f);
  EXPECT_LT(max_axis_error, 1e-5f);
  // The characters really move: the root travels and the joints turn between keyframes.
  const glm::vec3 start = tracks[0].root_translations.front(),
                  end = tracks[0].root_translations.back();
  EXPECT_GT(glm::length(end - start), 0.5f);
}

INSTANTIATE_TEST_SUITE_P(Formats, GltfAnimationExport, ::testing::ValuesIn(kAnimationSuffix));

// Characters of uniform size (height_scale, height_jitter): the root joint node carries the
// size, and the file's joints (translations and scaled axes) equal the CPU animation's world
// joints, which include the size transform (anim/crowd_bodies.h).
TEST(GltfAnimation, SizedCharactersMatchTheCpuWorldJoints) {
  const SynergyModel& model = test::default_model();
  const Scene scene = test::scene_from(R"({"name": "sizes", "duration": 2, "seed": 3, "groups": [
    {"name": "tall", "count": 4, "style": "straight", "heading": 0.4,
     "placement": {"pattern": "line", "from": [-2, 0], "to": [2, 0]}, "goals": [[0, 20]],
     "goals_relative": true, "height_scale": 1.2, "height_jitter": 0.1},
    {"name": "plain", "count": 2, "style": "brisk", "placement": {"pattern": "line", "from": [-1, -3], "to": [1, -3]}}]})");
  const std::vector<int> characters = {1, 3, 5};
  const SceneKeyframes keys = scene_keyframes(scene.dt, 1.0, 30.0);
  std::vector<GltfCharacterTrack> tracks;
  {
    SceneRunner runner(scene, model, false);
    tracks = record_scene(runner, characters, keys);
  }
  // The sizes are the scene's (scene_bodies.h): 1.2 (1 +- 0.1) for the first group, 1 for the other.
  const CrowdBodies bodies = make_scene_bodies(scene, model, make_humanoid_mesh(model.skeleton)).bodies;
  for (size_t c = 0; c < characters.size(); ++c) {
    const float h = bodies.characters[size_t(characters[c])].height_scale;
    EXPECT_EQ(tracks[c].scale, h) << c;
  }
  EXPECT_GT(std::abs(tracks[0].scale - 1.0f), 0.05f);
  EXPECT_NE(tracks[0].scale, tracks[1].scale);
  EXPECT_EQ(tracks[2].scale, 1.0f);
  const std::filesystem::path path = test::scratch_dir("gltf_animation_sizes") / "sizes.glb";
  save_gltf_animation(path, model.skeleton, make_humanoid_mesh(model.skeleton), keys.times, tracks);
  const tinygltf::Model m = reimport(path);
  check_structure(m);
  const int joints = model.skeleton.joint_count();
  for (size_t c = 0; c < characters.size(); ++c) {
    const tinygltf::Node& root = m.nodes[size_t(m.skins[c].joints[0])];
    if (c < 2) {
      ASSERT_EQ(root.scale.size(), 3u);
      for (double v : root.scale) EXPECT_EQ(float(v), tracks[c].scale);
    } else {
      EXPECT_TRUE(root.scale.empty());
    }
    for (int j = 1; j < joints; ++j) EXPECT_TRUE(m.nodes[size_t(m.skins[c].joints[size_t(j)])].scale.empty());
  }
  // Twin, as in SceneRoundTripMatchesCpuForwardKinematics: positions within 10 um, axes (of
  // length h) within 1e-5 h.
  const JointTwinErrors twin = joint_twin_errors(scene, model, m, keys, characters, tracks);
  const float max_error = twin.position, max_axis_error = twin.axis;
  std::printf("sized characters: max joint position error %.3g m, max joint axis error %.3g\n", double(max_error),
              double(max_axis_error));
  EXPECT_LT(max_error, 1e-5f);
  EXPECT_LT(max_axis_error, 1e-5f);
}

// A width scale (non-uniform) cannot be a node scale of the root: record_scene refuses it.
TEST(GltfAnimation, WidthScaledCharactersAreNotRecorded) {
  const SynergyModel& model = test::default_model();
  const Scene scene = test::scene_from(R"({"name": "wide", "duration": 1, "groups": [
    {"name": "wide", "count": 2, "style": "straight", "placement": {"pattern": "line", "from": [-1, 0], "to": [1, 0]},
     "width_jitter": 0.1}]})");
  SceneRunner runner(scene, model, false);
  const std::vector<int> characters = {0};
  EXPECT_THROW(record_scene(runner, characters, scene_keyframes(scene.dt, 0.5, 30.0)), std::invalid_argument);
}

// The single synthesized walk: the file's joints at keyframe f equal forward kinematics of the
// walk's frame f (root at its world position), and the clothing tints reach COLOR_0.
TEST(GltfAnimation, SynthesizedWalkMatchesForwardKinematics) {
  const SynergyModel& model = test::default_model();
  std::vector<float> blend(model.styles.size(), 0.0f);
  blend[0] = 1.0f;
  const SynthesizedWalk walk =
      synthesize_walk(model, blend, 31, 1.0 / 30.0, SynergyCrowd::Drive::Oscillators);
  GltfCharacterTrack track;
  track.name = "walk";
  track.local_rotations = walk.local_rotations;
  track.root_translations = walk.root_positions;
  track.tint_upper = glm::vec4(0.5f, 0.25f, 1.0f, 1.0f);
  std::vector<float> times;
  for (int f = 0; f < walk.frame_count; ++f) times.push_back(float(f / 30.0));
  const SkinnedMesh mesh = make_humanoid_mesh(model.skeleton);
  const std::filesystem::path path = test::scratch_dir("gltf_animation_walk") / "walk.glb";
  save_gltf_animation(path, model.skeleton, mesh, times,
                      std::span<const GltfCharacterTrack>(&track, 1));
  const tinygltf::Model m = reimport(path);
  check_structure(m);
  const int joints = model.skeleton.joint_count();
  std::vector<glm::mat4> world(static_cast<size_t>(joints));
  std::vector<glm::vec3> translations = model.skeleton.offsets;
  float max_error = 0.0f;
  for (int f = 0; f < walk.frame_count; ++f) {
    translations[0] = walk.root_positions[size_t(f)];
    forward_kinematics(model.skeleton,
                       std::span<const glm::quat>(walk.local_rotations)
                           .subspan(size_t(f) * size_t(joints), size_t(joints)),
                       translations, glm::mat4(1.0f), world);
    const std::vector<glm::mat4> global = evaluate_nodes(m, size_t(f));
    for (int j = 0; j < joints; ++j)
      max_error = std::max(max_error,
                           glm::length(glm::vec3(world[size_t(j)][3]) -
                                       glm::vec3(global[size_t(m.skins[0].joints[size_t(j)])][3])));
  }
  EXPECT_LT(max_error, 1e-5f);  // float rounding, as in the scene test above
  // Upper clothing (alpha 1 in the mesh) carries the tint; skin (alpha 0) does not.
  const std::vector<float> colors =
      floats_of(m, m.meshes[0].primitives[0].attributes.at("COLOR_0"));
  bool upper = false, untinted = false;
  for (size_t v = 0; v < mesh.colors.size(); ++v) {
    const glm::vec3 expect = mesh.colors[v].a > 0.75f
                                 ? glm::vec3(mesh.colors[v]) * glm::vec3(0.5f, 0.25f, 1.0f)
                                 : glm::vec3(mesh.colors[v]);
    upper |= mesh.colors[v].a > 0.75f;
    untinted |= mesh.colors[v].a < 0.25f;
    ASSERT_NEAR(colors[v * 4], expect.x, 1e-6f);
    ASSERT_NEAR(colors[v * 4 + 1], expect.y, 1e-6f);
    ASSERT_NEAR(colors[v * 4 + 2], expect.z, 1e-6f);
    ASSERT_EQ(colors[v * 4 + 3], 1.0f);
  }
  EXPECT_TRUE(upper && untinted);
}

// Quaternions are written normalized and sign-continuous: a track that flips q -> -q every frame
// (the same rotation) comes out with every neighbouring pair in the same hemisphere.
TEST(GltfAnimation, RotationsAreNormalizedAndSignContinuous) {
  const SynergyModel& model = test::default_model();
  const int joints = model.skeleton.joint_count();
  GltfCharacterTrack track;
  track.name = "flip";
  const std::vector<float> times = {0.0f, 0.5f, 1.0f, 1.5f};
  for (size_t f = 0; f < times.size(); ++f) {
    for (int j = 0; j < joints; ++j) {
      const glm::quat q =
          glm::angleAxis(0.3f * float(f) + 0.1f * float(j), glm::normalize(glm::vec3(1, 2, 3)));
      track.local_rotations.push_back((f % 2 ? -2.0f : 3.0f) * q);
    }
    track.root_translations.push_back(glm::vec3(0.0f, 1.0f, float(f)));
  }
  const std::filesystem::path path = test::scratch_dir("gltf_animation_flip") / "flip.gltf";
  save_gltf_animation(path, model.skeleton, make_humanoid_mesh(model.skeleton), times,
                      std::span<const GltfCharacterTrack>(&track, 1));
  const tinygltf::Model m = reimport(path);
  check_structure(m);
  for (const tinygltf::AnimationChannel& ch : m.animations[0].channels) {
    if (ch.target_path != "rotation") continue;
    const std::vector<float> v = floats_of(m, m.animations[0].samplers[size_t(ch.sampler)].output);
    for (size_t e = 4; e < v.size(); e += 4)
      EXPECT_GT(v[e] * v[e - 4] + v[e + 1] * v[e - 3] + v[e + 2] * v[e - 2] + v[e + 3] * v[e - 1],
                0.0f);
  }
}

// Bad arguments throw before anything is written.
TEST(GltfAnimation, BadInputsThrowAndWriteNothing) {
  const SynergyModel& model = test::default_model();
  const SkinnedMesh mesh = make_humanoid_mesh(model.skeleton);
  const int joints = model.skeleton.joint_count();
  GltfCharacterTrack good;
  good.name = "c0";
  good.local_rotations.assign(size_t(joints) * 2, glm::quat(1, 0, 0, 0));
  good.root_translations.assign(2, glm::vec3(0.0f, 1.0f, 0.0f));
  const std::vector<float> times = {0.0f, 1.0f};
  const std::filesystem::path dir = test::scratch_dir("gltf_animation_bad");
  auto expect_throw = [&](const std::filesystem::path& file, std::span<const float> t,
                          const std::vector<GltfCharacterTrack>& tracks) {
    EXPECT_THROW(save_gltf_animation(dir / file, model.skeleton, mesh, t, tracks),
                 std::invalid_argument)
        << file;
    EXPECT_FALSE(std::filesystem::exists(dir / file));
  };
  expect_throw("a.fbx", times, {good});
  expect_throw("b.glb", times, {});
  const std::vector<float> repeated = {0.0f, 0.0f}, negative = {-1.0f, 0.0f},
                           nan = {0.0f, std::nanf("")};
  expect_throw("c.glb", repeated, {good});
  expect_throw("d.glb", negative, {good});
  expect_throw("e.glb", nan, {good});
  GltfCharacterTrack short_track = good;
  short_track.local_rotations.pop_back();
  expect_throw("f.glb", times, {short_track});
  GltfCharacterTrack zero = good;
  zero.local_rotations[3] = glm::quat(0, 0, 0, 0);
  expect_throw("g.glb", times, {zero});
  GltfCharacterTrack inf = good;
  inf.root_translations[1].x = INFINITY;
  expect_throw("h.glb", times, {inf});
  for (float bad : {0.0f, -1.0f, std::nanf(""), INFINITY}) {
    GltfCharacterTrack scaled = good;
    scaled.scale = bad;
    expect_throw("i.glb", times, {scaled});
  }
}

}  // namespace
}  // namespace crowdsynth
