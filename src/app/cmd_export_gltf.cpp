// `crowdsynth export-gltf`: characters of a crowd scene (or one synthesized walk) as an animated
// skinned glTF 2.0 file (io/gltf_animation.h): the procedural humanoid (at each character's
// height scale), one skeleton per character, rotation keyframes per joint and the root's world
// motion, for Blender, three.js or any glTF viewer.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "anim/humanoid_mesh.h"
#include "anim/synthesized_walk.h"
#include "anim/walk_ground.h"
#include "anim/walk_root_motion.h"
#include "app/command.h"
#include "app/output_check.h"
#include "app/scene_run.h"
#include "app/walk_choice.h"
#include "base/input_error.h"
#include "crowd/scene_recording.h"
#include "io/gltf_animation.h"
#include "io/readable_number.h"

namespace crowdsynth {
namespace {

struct ExportGltfOptions {
  std::string out;
  std::string model;
  std::string scene;
  std::string characters;
  std::string style;
  std::string blend;
  std::string drive;
  std::string root = "feet";
  double seconds = 0.0;  // used only when given (--seconds)
  double fps = 30.0;
  bool seconds_given = false;
};

// Joint keyframes (characters x keyframes x joints) above which the export is refused: 20 M
// quaternions are 320 MB in memory and in the file.
constexpr double kMaxJointKeyframes = 20'000'000.0;

// "--characters 0,5,12": scene indices, each once, all in range.
std::vector<int> parse_characters(const std::string& text, int count, const std::string& scene) {
  std::vector<int> out;
  std::stringstream list(text);
  for (std::string term; std::getline(list, term, ',');) {
    size_t used = 0;
    long long v = -1;
    try {
      v = std::stoll(term, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (term.empty() || used != term.size() || !std::isdigit(static_cast<unsigned char>(term[0])))
      throw InputError("--characters: '" + term +
                       "' is not a character index (e.g. --characters 0,5,12)");
    if (v >= count)
      throw InputError("--characters: character " + term + " is not in the scene (" + scene +
                       " has " + std::to_string(count) + " characters, 0 .. " +
                       std::to_string(count - 1) + ")");
    if (std::find(out.begin(), out.end(), int(v)) != out.end())
      throw InputError("--characters: character " + term + " is given twice");
    out.push_back(int(v));
  }
  if (out.empty()) throw InputError("--characters: no character indices in '" + text + "'");
  return out;
}

void check_extension(const std::filesystem::path& out) {
  std::string ext = out.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (ext != ".glb" && ext != ".gltf")
    throw InputError("--out: " + out.string() +
                     ": the extension must be .glb (binary) or .gltf (text)");
}

void check_size(double characters, double keyframes, int joints) {
  if (characters * keyframes * joints > kMaxJointKeyframes)
    throw InputError("--characters x --seconds x --fps: more than 20,000,000 joint keyframes (" +
                     readable_number(characters) + " characters x " + readable_number(keyframes) +
                     " keyframes x " + std::to_string(joints) + " joints)");
}

void write(const ExportGltfOptions& o, const SynergyModel& model, std::span<const float> times,
           std::span<const GltfCharacterTrack> tracks) {
  try {
    save_gltf_animation(o.out, model.skeleton, make_humanoid_mesh(model.skeleton), times, tracks);
  } catch (const std::runtime_error& e) {
    // The folder passed the checks above but the file still cannot be made (a read-only or
    // special file system, a full disk): a runtime failure, exit 1, as the README's table says
    // for a full or unwritable disk (nothing is left behind: the writer removes its temporary).
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw std::runtime_error(std::string("--out: ") + e.what());
  }
}

// The file carries one body, the procedural humanoid, at a uniform size per character (its
// height scale, save_gltf_animation's track scale): a chosen character whose group wears another
// body (a glTF character) or has a width scale (width_jitter) would be exported as something the
// scene does not show. Refused, naming the first such character, its group and the field, rather
// than written wrong.
void check_bodies(const Scene& scene, const std::vector<int>& characters, const std::string& scene_name) {
  for (int c : characters) {
    size_t g = 0;
    for (int first = 0; g < scene.groups.size() && c >= first + scene.groups[g].count; ++g)
      first += scene.groups[g].count;
    const SceneGroup& grp = scene.groups[g];
    const std::string where = "--characters: character " + std::to_string(c) + " is in group " + std::to_string(g) +
                              (grp.name.empty() ? "" : " '" + grp.name + "'") + " of " + scene_name + ", which ";
    if (!grp.character.empty())
      throw InputError(where + "wears the character '" + grp.character +
                       "': export-gltf writes the procedural humanoid only (docs/export.md)");
    if (grp.width_jitter != 0.0f)
      throw InputError(where + "has width_jitter " + readable_number(grp.width_jitter) +
                       ": export-gltf writes uniform sizes only (height_scale, height_jitter; docs/export.md)");
  }
}

int export_scene(const ExportGltfOptions& o, const SynergyModel& model) {
  const Scene scene = load_scene_or_default(o.scene, model);
  const std::string scene_name = o.scene.empty() ? "the embedded default scene" : o.scene;
  if (o.characters.empty())
    throw InputError("--characters: required with --scene (e.g. --characters 0,5,12)");
  const std::vector<int> characters = parse_characters(o.characters, scene.count(), scene_name);
  check_bodies(scene, characters, scene_name);
  const double seconds = o.seconds_given ? o.seconds : scene.duration;
  if (o.fps * scene.dt > 1.0 + 1e-9)
    throw InputError("--fps: at most the scene's step rate, " + readable_number(1.0 / scene.dt) +
                     " (its dt is " + readable_number(scene.dt) + " s)");
  check_size(double(characters.size()), std::round(seconds * o.fps) + 1.0,
             model.skeleton.joint_count());
  const SceneKeyframes keys = scene_keyframes(scene.dt, seconds, o.fps);
  SceneRunner runner(scene, model, /*measure=*/false);
  const std::vector<GltfCharacterTrack> tracks = record_scene(runner, characters, keys);
  write(o, model, keys.times, tracks);
  std::printf("wrote %s (%zu character%s, %zu keyframes at %g fps over %g s, scene %s)\n",
              o.out.c_str(), tracks.size(), tracks.size() == 1 ? "" : "s", keys.times.size(), o.fps,
              double(keys.times.back()),
              scene.name.empty() ? scene_name.c_str() : scene.name.c_str());
  return kExitOk;
}

int export_walk(const ExportGltfOptions& o, const SynergyModel& model) {
  const double seconds = o.seconds_given ? o.seconds : 5.0;
  const double keyframes = std::round(seconds * o.fps) + 1.0;
  check_size(1.0, keyframes, model.skeleton.joint_count());
  const WalkChoice choice = choose_walk(model, o.style, o.blend, o.drive);
  SynthesizedWalk walk = synthesize_walk(model, choice.blend, int(keyframes), 1.0 / o.fps, choice.drive);
  if (o.root == "feet") plant_walk_feet(model, walk);
  std::vector<float> times(size_t(walk.frame_count));
  for (int f = 0; f < walk.frame_count; ++f) times[size_t(f)] = float(f * walk.frame_time);
  GltfCharacterTrack track;
  track.name = "walk";
  track.local_rotations = walk.local_rotations;
  track.root_translations = walk.root_positions;
  write(o, model, times, std::span<const GltfCharacterTrack>(&track, 1));
  std::printf("wrote %s (1 character, %d keyframes at %g fps over %g s, %s, %s drive)\n",
              o.out.c_str(), walk.frame_count, o.fps, double(times.back()),
              choice.description.c_str(),
              choice.drive == SynergyCrowd::Drive::Oscillators ? "oscillator" : "phase");
  print_walk_ground(model, walk, choice.description);
  return kExitOk;
}

int run_export_gltf(const ExportGltfOptions& o) {
  if (o.seconds_given && (!(o.seconds > 0.0) || !std::isfinite(o.seconds)))
    throw InputError("--seconds: must be a positive number of seconds, got " +
                     readable_number(o.seconds));
  check_extension(o.out);
  check_output_file(o.out);
  const SynergyModel model = load_model_or_default(o.model);
  const bool scene_mode = !o.scene.empty() || !o.characters.empty();
  return scene_mode ? export_scene(o, model) : export_walk(o, model);
}

}  // namespace

Command add_export_gltf_command(CLI::App& parent) {
  auto o = std::make_shared<ExportGltfOptions>();
  CLI::App* sub = parent.add_subcommand(
      "export-gltf",
      "Write characters of a scene (or one synthesized walk) as an animated skinned glTF");
  sub->add_option("--out", o->out,
                  "glTF file to write: .glb (binary) or .gltf (text, embedded buffers)")->check(non_empty_path())
      ->required();
  sub->add_option("--model", o->model, "Synergy model file (default: the embedded default model)")
      ->check(CLI::ExistingFile);
  CLI::Option* scene =
      sub->add_option("--scene", o->scene,
                      "Scene file (JSON, docs/scenes.md; default with --characters: the "
                      "embedded default scene)")
          ->check(CLI::ExistingFile);
  CLI::Option* characters =
      sub->add_option("--characters", o->characters,
                      "Scene characters to export, by index (e.g. 0,5,12); selects the scene mode");
  sub->add_option("--seconds", o->seconds,
                  "Length in seconds (> 0; default: the scene's duration, or 5 for a walk)")
      ->each([o](const std::string&) { o->seconds_given = true; });
  sub->add_option("--fps", o->fps,
                  "Keyframes per second (scene mode: at most the scene's step rate)")
      ->check(finite_range(1.0, 1000.0))
      ->capture_default_str();
  CLI::Option* style = sub->add_option(
      "--style", o->style, "Without a scene: model style to walk in (default: the first)");
  CLI::Option* blend = sub->add_option(
      "--blend", o->blend,
      "Without a scene: blend of styles, name=weight,name=weight (weights >= 0, normalized)");
  CLI::Option* drive =
      sub->add_option("--drive", o->drive,
                      "Without a scene: oscillators or phase (default: oscillators when the model "
                      "has a LUT)")
          ->check(CLI::IsMember({"oscillators", "phase"}));
  CLI::Option* root = sub->add_option("--root", o->root,
                  "Without a scene: root motion, feet (the planted foot stays put, as in the scenes; the "
                  "root moves at the gait cycle's mean pace and leg IK holds the planted foot) or "
                  "constant (the style's constant speed)")
      ->check(CLI::IsMember({"feet", "constant"}))
      ->capture_default_str();
  style->excludes(blend);
  for (CLI::Option* walk_only : {style, blend, drive, root}) {
    walk_only->excludes(scene);
    walk_only->excludes(characters);
  }
  return {sub, [o] { return run_export_gltf(*o); }};
}

}  // namespace crowdsynth
