#include "crowd/scene_bodies.h"

#include <filesystem>
#include <random>

#include "anim/crowd_animation.h"
#include "io/character_file.h"
#include "io/input_error.h"

namespace crowdsynth {

SceneBodies make_scene_bodies(const Scene& scene, const SynergyModel& model,
                              const SkinnedMesh& humanoid) {
  SceneBodies out;
  out.bodies.types.push_back({model.skeleton, humanoid.inverse_bind, 1.0f, 0.0f});
  out.names.push_back("humanoid");
  out.meshes.push_back(humanoid);
  out.textures.emplace_back();
  std::vector<std::filesystem::path> files;  // per type after 0
  const float ankle = contact_rule(model).ankle_height;
  for (size_t gi = 0; gi < scene.groups.size(); ++gi) {
    const SceneGroup& g = scene.groups[gi];
    const std::string where = scene.source + ": groups[" + std::to_string(gi) + "].character";
    uint32_t type = 0;
    if (!g.character.empty()) {
      const std::filesystem::path file =
          std::filesystem::weakly_canonical(resolve_character(g.character, scene.directory, where));
      size_t t = 0;
      while (t < files.size() && files[t] != file) ++t;
      if (t == files.size()) {
        LoadedCharacter loaded;
        try {
          loaded = load_character_body(file, model.skeleton, ankle);
        } catch (const InputError& e) {
          throw InputError(where + ": " + e.what());
        }
        files.push_back(file);
        out.bodies.types.push_back({loaded.body.skeleton, loaded.body.mesh.inverse_bind,
                                    loaded.body.root_height_scale, loaded.body.root_height_offset});
        out.names.push_back(loaded.name);
        out.meshes.push_back(std::move(loaded.body.mesh));
        out.textures.push_back(std::move(loaded.texture));
      }
      type = static_cast<uint32_t>(t + 1);
    }
    std::mt19937_64 rng(scene.seed * 0x9E3779B97F4A7C15ull + 0xB0D1E5ull + gi);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    for (int i = 0; i < g.count; ++i) {
      CharacterBody b;
      b.type = type;
      const float hu = unit(rng),
                  wu = unit(rng);  // both drawn always: sizes do not shift when a jitter is 0
      b.height_scale = g.height_scale * (1.0f + g.height_jitter * (2.0f * hu - 1.0f));
      b.width_scale = 1.0f + g.width_jitter * (2.0f * wu - 1.0f);
      out.bodies.characters.push_back(b);
    }
  }
  return out;
}

}  // namespace crowdsynth
