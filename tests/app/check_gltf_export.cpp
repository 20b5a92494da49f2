// check_gltf_export FILE MODEL CHARACTERS KEYFRAMES SECONDS: re-reads a file written by
// `crowdsynth export-gltf` (.glb or .gltf, with tinygltf: no errors, no warnings) and checks it
// against the model it was exported with (MODEL, a model file): CHARACTERS skins, each with the
// model skeleton's joints in skeleton order (node names c<i>_<joint> or walk_<joint>, parents as in
// the skeleton); one animation with, per character, a root translation channel and a rotation
// channel per joint, all on one keyframe-time accessor of KEYFRAMES times from 0 to SECONDS (its
// min/max and its data). Prints what it read. Exit 0 when all hold, 1 otherwise.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <set>
#include <string>
#include <vector>

#include <tiny_gltf.h>

#include "io/model_file.h"

namespace {

bool fail(const std::string& what) {
  std::printf("FAIL: %s\n", what.c_str());
  return false;
}

// Reads accessor `index` as floats (tightly packed or strided, scalar component type float).
std::vector<float> floats(const tinygltf::Model& m, int index) {
  const tinygltf::Accessor& a = m.accessors.at(size_t(index));
  const tinygltf::BufferView& v = m.bufferViews.at(size_t(a.bufferView));
  const tinygltf::Buffer& b = m.buffers.at(size_t(v.buffer));
  const size_t comps = size_t(tinygltf::GetNumComponentsInType(uint32_t(a.type)));
  const size_t stride = v.byteStride ? v.byteStride : comps * sizeof(float);
  if (a.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT)
    throw std::runtime_error("accessor is not float");
  std::vector<float> out(a.count * comps);
  for (size_t i = 0; i < a.count; ++i) {
    const size_t at = v.byteOffset + a.byteOffset + i * stride;
    if (at + comps * sizeof(float) > b.data.size())
      throw std::runtime_error("accessor outside its buffer");
    std::memcpy(out.data() + i * comps, b.data.data() + at, comps * sizeof(float));
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: check_gltf_export FILE MODEL CHARACTERS KEYFRAMES SECONDS\n");
    return 2;
  }
  try {
    const std::string path = argv[1];
    const crowdsynth::SynergyModel model = crowdsynth::load_model(argv[2]);
    const size_t characters = size_t(std::atoi(argv[3])), keyframes = size_t(std::atoi(argv[4]));
    const double seconds = std::atof(argv[5]);
    const crowdsynth::Skeleton& skel = model.skeleton;
    const size_t joints = size_t(skel.joint_count());

    tinygltf::TinyGLTF loader;
    tinygltf::Model m;
    std::string err, warn;
    const bool binary = path.size() > 4 && path.substr(path.size() - 4) == ".glb";
    const bool loaded = binary ? loader.LoadBinaryFromFile(&m, &err, &warn, path)
                               : loader.LoadASCIIFromFile(&m, &err, &warn, path);
    if (!loaded || !err.empty() || !warn.empty()) {
      std::printf("FAIL: tinygltf: %s%s\n", err.c_str(), warn.c_str());
      return 1;
    }
    std::printf("%s: %zu skins, %zu nodes, %zu animations\n", path.c_str(), m.skins.size(),
                m.nodes.size(), m.animations.size());
    bool ok = true;
    if (m.skins.size() != characters)
      ok = fail(std::to_string(m.skins.size()) + " skins, expected " + std::to_string(characters));
    // Each node's parent (-1: a scene root).
    std::vector<int> parent(m.nodes.size(), -1);
    for (size_t n = 0; n < m.nodes.size(); ++n)
      for (int c : m.nodes[n].children) parent.at(size_t(c)) = int(n);
    std::set<int> holders;  // the characters' own nodes
    for (const tinygltf::Skin& skin : m.skins) {
      std::printf("skin %s: %zu joints\n", skin.name.c_str(), skin.joints.size());
      if (skin.joints.size() != joints) {
        ok = fail("skin " + skin.name + " has " + std::to_string(skin.joints.size()) +
                  " joints, the model " + std::to_string(joints));
        continue;
      }
      for (size_t j = 0; j < joints; ++j) {
        const std::string want = skin.name + "_" + skel.names[j];
        const std::string& got = m.nodes.at(size_t(skin.joints[j])).name;
        if (got != want)
          ok = fail("skin " + skin.name + " joint " + std::to_string(j) + " is " + got + ", not " +
                    want);
        const int p = skel.parents[j];
        if (p < 0) continue;  // the root joint: below the character's own node (next)
        if (parent[size_t(skin.joints[j])] != skin.joints[size_t(p)])
          ok = fail("skin " + skin.name + " joint " + want +
                    " has another parent than in the skeleton");
      }
      // One skeleton tree per character (Blender: one armature each): the root joint's parent
      // is a node of the skin's name, a scene root without mesh or transform whose only child
      // is that joint, and no other skin's root joint has it.
      const int root = skin.joints[0], holder = parent[size_t(root)];
      if (holder < 0) {
        ok = fail("skin " + skin.name + ": its root joint is a scene root, not under its own node");
        continue;
      }
      const tinygltf::Node& h = m.nodes[size_t(holder)];
      const bool identity = h.translation.empty() && h.rotation.empty() && h.scale.empty() && h.matrix.empty();
      if (h.name != skin.name || parent[size_t(holder)] >= 0 || h.mesh >= 0 || !identity || h.children.size() != 1)
        ok = fail("skin " + skin.name + ": the root joint's parent " + h.name +
                  " is not the character's own identity scene root with that one child");
      if (!holders.insert(holder).second) ok = fail("skin " + skin.name + " shares its skeleton's node");
    }
    if (m.animations.size() != 1) {
      fail(std::to_string(m.animations.size()) + " animations, expected 1");
      return 1;
    }
    const tinygltf::Animation& anim = m.animations[0];
    size_t translations = 0, rotations = 0;
    std::vector<int> inputs;
    for (const tinygltf::AnimationChannel& ch : anim.channels) {
      translations += ch.target_path == "translation";
      rotations += ch.target_path == "rotation";
      inputs.push_back(anim.samplers.at(size_t(ch.sampler)).input);
    }
    std::sort(inputs.begin(), inputs.end());
    inputs.erase(std::unique(inputs.begin(), inputs.end()), inputs.end());
    std::printf(
        "animation %s: %zu channels (%zu translation, %zu rotation), %zu time accessor(s)\n",
        anim.name.c_str(), anim.channels.size(), translations, rotations, inputs.size());
    if (translations != characters || rotations != characters * joints ||
        anim.channels.size() != characters * (joints + 1))
      ok = fail("expected " + std::to_string(characters) + " translation and " +
                std::to_string(characters * joints) + " rotation channels");
    if (inputs.size() != 1) {
      fail("the channels do not share one keyframe-time accessor");
      return 1;
    }
    const tinygltf::Accessor& times = m.accessors.at(size_t(inputs[0]));
    const std::vector<float> t = floats(m, inputs[0]);
    std::printf("keyframes: %zu, min %g, max %g, data %g .. %g\n", t.size(),
                times.minValues.empty() ? -1.0 : times.minValues[0],
                times.maxValues.empty() ? -1.0 : times.maxValues[0], t.empty() ? -1.0 : t.front(),
                t.empty() ? -1.0 : t.back());
    if (t.size() != keyframes)
      ok = fail(std::to_string(t.size()) + " keyframes, expected " + std::to_string(keyframes));
    if (times.minValues.size() != 1 || times.maxValues.size() != 1) {
      fail("the time accessor has no min/max");
      return 1;
    }
    if (times.minValues[0] != 0.0 || t.empty() || t.front() != 0.0f)
      ok = fail("the first keyframe is not at 0");
    if (std::abs(times.maxValues[0] - seconds) > 1e-6 || t.empty() ||
        std::abs(double(t.back()) - seconds) > 1e-6)
      ok = fail("the duration is not " + std::string(argv[5]) + " s");
    for (size_t i = 1; i < t.size(); ++i)
      if (!(t[i] > t[i - 1])) ok = fail("keyframe times do not increase at " + std::to_string(i));
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::printf("FAIL: %s\n", e.what());
    return 1;
  }
}
