// `crowdsynth export-bvh`: a walk synthesized by the synergy model, written as BVH on the model's
// (canonical) skeleton (io/bvh_write.h), for other tools to play or inspect.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "anim/synthesized_walk.h"
#include "anim/walk_ground.h"
#include "anim/walk_root_motion.h"
#include "app/command.h"
#include "app/output_check.h"
#include "app/render_scene.h"
#include "app/walk_choice.h"
#include "base/input_error.h"
#include "io/bvh_write.h"
#include "io/model_file.h"
#include "io/readable_number.h"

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
  std::string root = "feet";
};

int run_export(const ExportOptions& o) {
  if (!(o.seconds > 0.0) || !std::isfinite(o.seconds))
    throw InputError("--seconds: must be a positive number of seconds, got " +
                     readable_number(o.seconds));
  const double frames_exact = o.seconds * o.fps;
  if (frames_exact > 10'000'000.0)
    throw InputError("--seconds x --fps: more than 10,000,000 frames");
  const int frames = std::max(1, static_cast<int>(std::lround(frames_exact)));
  check_output_file(o.out);
  const SynergyModel model = o.model.empty()
                                 ? decode_model(default_model_bytes(), "embedded default model")
                                 : load_model(o.model);
  const WalkChoice choice = choose_walk(model, o.style, o.blend, o.drive);
  SynthesizedWalk walk = synthesize_walk(model, choice.blend, frames, 1.0 / o.fps, choice.drive);
  if (o.root == "feet") plant_walk_feet(model, walk);
  try {
    write_bvh(o.out, model.skeleton,
              {walk.frame_count, walk.frame_time, walk.local_rotations, walk.root_positions});
  } catch (const std::runtime_error& e) {
    // The folder passed the checks above but the file still cannot be made (a read-only or
    // special file system, a full disk): a runtime failure, exit 1, as the README's table says
    // for a full or unwritable disk (nothing is left behind: the writer removes its temporary).
    if (dynamic_cast<const InputError*>(&e)) throw;
    throw std::runtime_error(std::string("--out: ") + e.what());
  }
  std::printf("wrote %s (%d frames at %g fps, %s, %s drive)\n", o.out.c_str(), frames, o.fps,
              choice.description.c_str(),
              choice.drive == SynergyCrowd::Drive::Oscillators ? "oscillator" : "phase");
  print_walk_ground(model, walk, choice.description);
  return kExitOk;
}

}  // namespace

Command add_export_bvh_command(CLI::App& parent) {
  auto o = std::make_shared<ExportOptions>();
  CLI::App* sub =
      parent.add_subcommand("export-bvh", "Write a walk synthesized by the synergy model as BVH");
  sub->add_option("--out", o->out, "BVH file to write")->check(non_empty_path())->required();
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
      ->check(finite_range(1.0, 1000.0))
      ->capture_default_str();
  sub->add_option("--drive", o->drive,
                  "oscillators (dynamic primitives through the LUT) or phase (the sources sampled "
                  "at the gait "
                  "phase); default: oscillators when the model has a LUT")
      ->check(CLI::IsMember({"oscillators", "phase"}));
  sub->add_option("--root", o->root,
                  "Root motion: feet (the planted foot stays put, as in the scenes; the root moves at "
                  "the gait cycle's mean pace and leg IK holds the planted foot) or constant (the "
                  "style's constant speed)")
      ->check(CLI::IsMember({"feet", "constant"}))
      ->capture_default_str();
  return {sub, [o] { return run_export(*o); }};
}

}  // namespace crowdsynth
