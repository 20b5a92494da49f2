// `crowdsynth export-bvh`: a walk synthesized by the synergy model, written as BVH on the model's
// (canonical) skeleton (io/bvh_write.h), for other tools to play or inspect.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "anim/synthesized_walk.h"
#include "app/command.h"
#include "app/render_scene.h"
#include "io/bvh_write.h"
#include "io/input_error.h"
#include "io/model_file.h"

namespace crowdsynth {
namespace {

struct ExportOptions {
  std::string out;
  std::string model;
  std::string style;
  std::string blend;
  double seconds = 5.0;
  double fps = 30.0;
  std::string drive;  // empty: oscillators when the model has a LUT, else phase
};

std::string format_number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

std::string style_names(const SynergyModel& m) {
  std::string known;
  for (const SynergyStyle& s : m.styles) known += (known.empty() ? "" : ", ") + s.name;
  return known;
}

int style_index(const SynergyModel& m, const std::string& name) {
  const int s = m.find_style(name);
  if (s < 0)
    throw InputError("unknown style '" + name + "' (the model has: " + style_names(m) + ")");
  return s;
}

// "--blend name=w,name=w": weights >= 0 (finite), each style at most once, not all zero.
std::vector<float> parse_blend(const SynergyModel& m, const std::string& text) {
  std::vector<float> blend(m.styles.size(), 0.0f);
  std::vector<bool> seen(m.styles.size(), false);
  std::stringstream list(text);
  int terms = 0;
  for (std::string term; std::getline(list, term, ',');) {
    const size_t eq = term.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == term.size())
      throw InputError("--blend: '" + term +
                       "' is not name=weight (e.g. --blend straight=0.7,angry=0.3)");
    const int s = style_index(m, term.substr(0, eq));
    const std::string value = term.substr(eq + 1);
    size_t used = 0;
    double w = 0.0;
    try {
      w = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != value.size() || !std::isfinite(w) || w < 0.0)
      throw InputError("--blend: weight '" + value + "' of style '" + term.substr(0, eq) +
                       "' is not a finite number >= 0");
    if (seen[s]) throw InputError("--blend: style '" + term.substr(0, eq) + "' is given twice");
    seen[s] = true;
    blend[s] = static_cast<float>(w);
    ++terms;
  }
  if (terms == 0) throw InputError("--blend: no name=weight terms in '" + text + "'");
  float total = 0.0f;
  for (float w : blend) total += w;
  if (!(total > 0.0f)) throw InputError("--blend: the weights sum to 0");
  return blend;
}

// The output's folder must exist and be writable (checked before synthesizing).
void check_output(const std::filesystem::path& out) {
  const std::filesystem::path dir =
      out.has_parent_path() ? out.parent_path() : std::filesystem::path(".");
  if (!std::filesystem::is_directory(dir))
    throw InputError("--out: cannot write " + out.string() + ": " + dir.string() +
                     " is not an existing folder");
  if (::access(dir.c_str(), W_OK | X_OK) != 0)
    throw InputError("--out: cannot write " + out.string() + ": " + dir.string() +
                     " is not writable");
  if (std::filesystem::is_directory(out))
    throw InputError("--out: " + out.string() + " is a folder");
}

int run_export(const ExportOptions& o) {
  if (!(o.seconds > 0.0) || !std::isfinite(o.seconds))
    throw InputError("--seconds: must be a positive number of seconds, got " +
                     format_number(o.seconds));
  const double frames_exact = o.seconds * o.fps;
  if (frames_exact > 10'000'000.0)
    throw InputError("--seconds x --fps: more than 10,000,000 frames");
  const int frames = std::max(1, static_cast<int>(std::lround(frames_exact)));
  check_output(o.out);
  const SynergyModel model = o.model.empty()
                                 ? decode_model(default_model_bytes(), "embedded default model")
                                 : load_model(o.model);
  std::vector<float> blend(model.styles.size(), 0.0f);
  std::string what;
  if (!o.blend.empty()) {
    blend = parse_blend(model, o.blend);
    what = "blend " + o.blend;
  } else {
    const int s = o.style.empty() ? 0 : style_index(model, o.style);
    blend[s] = 1.0f;
    what = "style " + model.styles[s].name;
  }
  SynergyCrowd::Drive drive =
      model.lut.resolution > 0 ? SynergyCrowd::Drive::Oscillators : SynergyCrowd::Drive::Phase;
  if (o.drive == "phase") drive = SynergyCrowd::Drive::Phase;
  if (o.drive == "oscillators") {
    if (model.lut.resolution == 0)
      throw InputError("--drive oscillators: the model has no baked LUT (use --drive phase)");
    drive = SynergyCrowd::Drive::Oscillators;
  }
  const SynthesizedWalk walk = synthesize_walk(model, blend, frames, 1.0 / o.fps, drive);
  try {
    write_bvh(o.out, model.skeleton,
              {walk.frame_count, walk.frame_time, walk.local_rotations, walk.root_positions});
  } catch (const std::runtime_error& e) {
    // The folder passed the checks above but the file still cannot be made (a read-only or
    // special file system, a full disk): the destination the user chose is unusable.
    throw InputError(std::string("--out: ") + e.what());
  }
  std::printf("wrote %s (%d frames at %g fps, %s, %s drive)\n", o.out.c_str(), frames, o.fps,
              what.c_str(), drive == SynergyCrowd::Drive::Oscillators ? "oscillator" : "phase");
  return kExitOk;
}

}  // namespace

Command add_export_bvh_command(CLI::App& parent) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* sub =
      parent.add_subcommand("export-bvh", "Write a walk synthesized by the synergy model as BVH");
  sub->add_option("--out", o->out, "BVH file to write")->required();
  sub->add_option("--model", o->model, "Synergy model file (default: the embedded default model)")
      ->check(CLI::ExistingFile);
  CLI::Option* style =
      sub->add_option("--style", o->style, "Model style to walk in (default: the first)");
  CLI::Option* blend = sub->add_option(
      "--blend", o->blend, "Blend of styles, name=weight,name=weight (weights >= 0, normalized)");
  style->excludes(blend);
  sub->add_option("--seconds", o->seconds, "Length of the walk in seconds (> 0)")
      ->capture_default_str();
  sub->add_option("--fps", o->fps, "Frames per second")
      ->check(CLI::Range(1.0, 1000.0))
      ->capture_default_str();
  sub->add_option("--drive", o->drive,
                  "oscillators (dynamic primitives through the LUT) or phase (the sources sampled "
                  "at the gait "
                  "phase); default: oscillators when the model has a LUT")
      ->check(CLI::IsMember({"oscillators", "phase"}));
  return {sub, [o] { return run_export(*o); }};
}

}  // namespace crowdsynth
