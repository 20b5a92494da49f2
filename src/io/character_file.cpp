#include "io/character_file.h"

#include <cctype>

#include <nlohmann/json.hpp>

#include "base/input_error.h"
#include "io/gltf_character.h"
#include "io/input_file.h"
#include "io/readable_number.h"
#include "io/strict_json.h"

namespace crowdsynth {

using nlohmann::json;

namespace {
constexpr double kMinCharacterScale = 1e-4;
constexpr double kMaxCharacterScale = 100.0;
}  // namespace

CharacterFile parse_character_file(const std::string& text, const std::string& source,
                                   const std::filesystem::path& base_dir) {
  auto fail = [&](const std::string& what) -> void { throw InputError(source + ": " + what); };
  const json doc = parse_json_input(text, source);
  if (!doc.is_object()) fail("expected a JSON object");
  CharacterFile out;
  out.source = source;
  out.name = std::filesystem::path(source).stem().string();
  for (const auto& [key, value] : doc.items()) {
    if (key == "name") {
      if (!value.is_string() || value.get<std::string>().empty())
        fail("name: expected a non-empty string");
      out.name = value.get<std::string>();
    } else if (key == "gltf") {
      if (!value.is_string() || value.get<std::string>().empty())
        fail("gltf: expected a non-empty string (a path)");
      out.gltf = base_dir / value.get<std::string>();
    } else if (key == "scale") {
      // 0.1 mm to 100 m per unit (a glTF in millimetres is 0.001), checked as a double: every
      // value in the range is a normal 32-bit float, so none underflows to 0 where it is used.
      const double scale = value.is_number() ? value.get<double>() : 0.0;
      if (!value.is_number() || !(scale >= kMinCharacterScale && scale <= kMaxCharacterScale))
        fail("scale: expected a number in [0.0001, 100] (metres per glTF unit), got " +
             (value.is_number() ? readable_number(scale) : value.dump()));
      out.scale = float(scale);
    } else if (key == "attach") {
      if (!value.is_array()) fail("attach: expected an array of node names");
      for (const auto& n : value) {
        if (!n.is_string() || n.get<std::string>().empty())
          fail("attach: expected an array of node names");
        out.attach.push_back(n.get<std::string>());
      }
    } else if (key == "joint_map") {
      if (!value.is_object() || value.empty())
        fail("joint_map: expected a non-empty object (canonical joint -> character joint)");
      for (const auto& [can, chr] : value.items()) {
        if (!chr.is_string() || chr.get<std::string>().empty())
          fail("joint_map." + can + ": expected a non-empty string (a joint of the character)");
        out.joint_map.pairs.emplace_back(can, chr.get<std::string>());
      }
    } else {
      fail("unknown field '" + key + "' (expected name, gltf, scale, attach, joint_map)");
    }
  }
  if (out.gltf.empty()) fail("gltf: missing");
  if (out.joint_map.pairs.empty()) fail("joint_map: missing");
  return out;
}

CharacterFile load_character_file(const std::filesystem::path& path) {
  // 1 MiB: a character file is a joint map of a few dozen lines.
  return parse_character_file(read_input_text(path, "character file", uintmax_t{1} << 20), path.string(),
                              path.parent_path());
}

std::filesystem::path resolve_character(const std::string& spec,
                                        const std::filesystem::path& scene_dir,
                                        const std::string& where) {
  bool name = !spec.empty();
  for (char ch : spec)
    name = name && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '-' || ch == '_');
  if (!name) return scene_dir / spec;
  const std::filesystem::path builtin =
      std::filesystem::path(CROWDSYNTH_ASSET_DIR) / "characters" / (spec + ".json");
  if (!std::filesystem::exists(builtin))
    throw InputError(where + ": unknown built-in character '" + spec + "' (no " + builtin.string() +
                     "; give a path to a character .json instead)");
  return builtin;
}

LoadedCharacter load_character_body(const std::filesystem::path& path, const Skeleton& canonical,
                                    float ankle_height) {
  const CharacterFile file = load_character_file(path);
  GltfCharacter gltf;
  try {
    gltf = load_gltf_character(file.gltf, GltfLoadOptions{file.attach});
  } catch (const InputError& e) {
    throw InputError(file.source + ": " + e.what());
  }
  if (file.scale != 1.0f) {
    for (glm::vec3& o : gltf.skeleton.offsets) o *= file.scale;
    for (glm::vec3& p : gltf.mesh.positions) p *= file.scale;
    for (glm::mat4& m : gltf.mesh.inverse_bind)
      m[3] = glm::vec4(glm::vec3(m[3]) * file.scale, 1.0f);
  }
  LoadedCharacter out;
  out.name = file.name;
  out.body = retarget_character(canonical, ankle_height, gltf.skeleton, gltf.mesh, file.joint_map,
                                file.source);
  out.texture = gltf.base_color;
  return out;
}

}  // namespace crowdsynth
