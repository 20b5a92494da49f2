#include "crowd/scene_bodies.h"

#include <filesystem>
#include <random>

#include "anim/crowd_animation.h"
#include "base/input_error.h"
#include "io/character_file.h"

namespace crowdsynth {
namespace {

// Appends a character file's body as a new type (InputError from the loader, unprefixed).
void add_character_type(SceneBodies& out, const std::filesystem::path& file,
                        const SynergyModel& model) {
  LoadedCharacter loaded =
      load_character_body(file, model.skeleton, contact_rule(model).ankle_height);
  out.bodies.types.push_back({loaded.body.skeleton, loaded.body.mesh.inverse_bind,
                              loaded.body.root_height_scale, loaded.body.root_height_offset, loaded.body.heel,
                              loaded.body.toe});
  out.names.push_back(loaded.name);
  out.meshes.push_back(std::move(loaded.body.mesh));
  out.textures.push_back(std::move(loaded.texture));
  out.files.push_back(file);
}

SceneBodies humanoid_only(const SynergyModel& model, const SkinnedMesh& humanoid) {
  SceneBodies out;
  out.bodies.types.push_back(mesh_body_type(model.skeleton, humanoid));
  out.names.push_back("humanoid");
  out.meshes.push_back(humanoid);
  out.textures.emplace_back();
  out.files.emplace_back();
  return out;
}

template <typename T>
uint64_t hash_array(uint64_t h, const std::vector<T>& v) {
  const uint64_t n = v.size();
  h = fnv1a64(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(&n), sizeof(n)), h);
  return fnv1a64(
      std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(v.data()), v.size() * sizeof(T)),
      h);
}

}  // namespace

SceneBodies make_scene_bodies(const Scene& scene, const SynergyModel& model,
                              const SkinnedMesh& humanoid) {
  SceneBodies out = humanoid_only(model, humanoid);
  const std::vector<CharacterBody> sizes = scene_body_sizes(scene);
  int first = 0;
  for (size_t gi = 0; gi < scene.groups.size(); ++gi) {
    const SceneGroup& g = scene.groups[gi];
    const std::string where = scene.source + ": groups[" + std::to_string(gi) + "].character";
    uint32_t type = 0;
    if (!g.character.empty()) {
      const std::filesystem::path file =
          std::filesystem::weakly_canonical(resolve_character(g.character, scene.directory, where));
      size_t t = 1;
      while (t < out.files.size() && out.files[t] != file) ++t;
      if (t == out.files.size()) {
        try {
          add_character_type(out, file, model);
        } catch (const InputError& e) {
          throw InputError(where + ": " + e.what());
        }
      }
      type = static_cast<uint32_t>(t);
    }
    for (int i = 0; i < g.count; ++i) {
      CharacterBody b = sizes[size_t(first + i)];
      b.type = type;
      out.bodies.characters.push_back(b);
    }
    first += g.count;
  }
  return out;
}

std::vector<CharacterBody> scene_body_sizes(const Scene& scene) {
  std::vector<CharacterBody> out;
  out.reserve(size_t(scene.count()));
  for (size_t gi = 0; gi < scene.groups.size(); ++gi) {
    const SceneGroup& g = scene.groups[gi];
    std::mt19937_64 rng(scene.seed * 0x9E3779B97F4A7C15ull + 0xB0D1E5ull + gi);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (int i = 0; i < g.count; ++i) {
      CharacterBody b;
      const float hu = unit(rng),
                  wu = unit(rng);  // both drawn always: sizes do not shift when a jitter is 0
      b.height_scale = g.height_scale * (1.0f + g.height_jitter * (2.0f * hu - 1.0f));
      b.width_scale = 1.0f + g.width_jitter * (2.0f * wu - 1.0f);
      out.push_back(b);
    }
  }
  return out;
}

std::vector<float> scene_body_radii(const Scene& scene) {
  std::vector<float> r;
  for (const CharacterBody& b : scene_body_sizes(scene)) r.push_back(scene.body_radius * b.height_scale * b.width_scale);
  return r;
}

uint64_t body_type_fingerprint(const SceneBodies& bodies, size_t t) {
  const BodyType& type = bodies.bodies.types[t];
  const SkinnedMesh& m = bodies.meshes[t];
  const TextureImage& tex = bodies.textures[t];
  uint64_t h = hash_array(0xcbf29ce484222325ull, type.skeleton.offsets);
  h = hash_array(h, type.inverse_bind);
  const std::vector<float> scalars = {type.root_height_scale, type.root_height_offset,
                                      tex.factor.r,           tex.factor.g,
                                      tex.factor.b,           tex.factor.a};
  h = hash_array(h, scalars);
  h = hash_array(h, m.positions);
  h = hash_array(h, m.normals);
  h = hash_array(h, m.joints);
  h = hash_array(h, m.weights);
  h = hash_array(h, m.colors);
  h = hash_array(h, m.uvs);
  h = hash_array(h, m.indices);
  h = hash_array(h, m.inverse_bind);
  h = hash_array(h, std::vector<uint32_t>{tex.width, tex.height});
  return hash_array(h, tex.rgba);
}

CrowdStateBodies record_bodies(const SceneBodies& bodies) {
  CrowdStateBodies out;
  for (size_t t = 1; t < bodies.files.size(); ++t)
    out.files.push_back({bodies.files[t].string(), body_type_fingerprint(bodies, t)});
  for (const CharacterBody& b : bodies.bodies.characters)
    out.characters.push_back({b.type, b.height_scale, b.width_scale});
  return out;
}

SceneBodies make_recorded_bodies(const CrowdStateBodies& recorded, const SynergyModel& model,
                                 const SkinnedMesh& humanoid, const std::string& source) {
  SceneBodies out = humanoid_only(model, humanoid);
  for (size_t i = 0; i < recorded.files.size(); ++i) {
    const std::filesystem::path file = recorded.files[i].path;
    const std::string where = source + ": character files: body type " + std::to_string(i + 1) +
                              " (" + file.string() + ")";
    if (!std::filesystem::is_regular_file(file))
      throw InputError(where +
                       ": the character file is missing (render --state loads the character files "
                       "from the paths the recording resolved)");
    try {
      add_character_type(out, file, model);
    } catch (const InputError& e) {
      throw InputError(where + ": " + e.what());
    }
    if (body_type_fingerprint(out, i + 1) != recorded.files[i].body_fingerprint)
      throw InputError(where +
                       ": the character has changed since the recording (body fingerprints differ; "
                       "record the scene again)");
  }
  for (const CrowdStateBody& b : recorded.characters)
    out.bodies.characters.push_back({b.type, b.height_scale, b.width_scale});
  return out;
}

}  // namespace crowdsynth
