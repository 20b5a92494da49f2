// `crowdsynth learn`: parses the flags and runs the learner (learning/pipeline/learn_pipeline.h),
// or with --add-style adds one style to a learned model (learning/pipeline/add_style.h).
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <unistd.h>

#include "app/command.h"
#include "app/output_check.h"
#include "base/input_error.h"
#include "app/render_scene.h"
#include "io/model_file.h"
#include "pipeline/add_style.h"
#include "pipeline/learn_pipeline.h"

namespace crowdsynth {
namespace {

struct LearnOptions {
  std::string config = "learning/configs/default.json";
  std::string out = "assets/default_model.csm";
  std::string mocap;
  int sources = 0;  // 0: the config's
  uint64_t seed = 1;
  bool seed_given = false;  // --seed was on the command line (else the config's "search.seed")
  std::string report;  // empty: no learning report
  std::string add_style;  // NAME=FILE.bvh; empty: the full learning run
  std::string model;      // --add-style's base model; empty: the embedded default model
  std::string joint_map;  // --add-style's joint map; empty: detected from the joint names
  bool out_given = false;  // --out was on the command line
};

std::filesystem::path default_mocap_dir() {
  if (const char* env = std::getenv("CROWDSYNTH_MOCAP_DIR"); env && *env) return env;
  return "../shared/mocap";
}

// Checks that `folder` (empty: the current folder) is a writable folder or can be created
// (check_folder_writable), before the minutes of learning: InputError naming the flag where the
// nearest existing ancestor is no folder, std::runtime_error with the system's reason where no
// file can be made there.
void check_writable_folder(const std::filesystem::path& folder, const char* flag) {
  check_folder_writable(
      folder, std::string(flag) + ": cannot write to " + (folder.empty() ? "." : folder.string()));
}

// --add-style NAME=FILE.bvh [--model M] [--joint-map J] --out M2.
int run_add_style(const LearnOptions& o) {
  const size_t eq = o.add_style.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == o.add_style.size())
    throw InputError("--add-style: '" + o.add_style + "' is not NAME=FILE.bvh");
  if (!o.out_given)
    throw InputError("--add-style needs --out (the model file to write; the input model is not replaced)");
  if (!o.report.empty() || o.sources > 0 || o.seed_given || !o.mocap.empty())
    throw InputError("--add-style fits one style against a model's frozen sources: --report, --sources, --seed "
                     "and --mocap belong to the full learning run");
  check_writable_folder(std::filesystem::path(o.out).parent_path(), "--out");
  learn::AddStyleRun run;
  run.name = o.add_style.substr(0, eq);
  run.bvh = o.add_style.substr(eq + 1);
  run.joint_map = o.joint_map;
  run.joint_maps = std::filesystem::path(o.config).parent_path() / "joint_maps";
  std::error_code ec;
  if (run.joint_map.empty() && !std::filesystem::is_directory(run.joint_maps, ec))
    throw InputError("--add-style: the joint-map folder " + run.joint_maps.string() +
                     " does not exist (it lies next to --config; or name the clip's map with --joint-map)");
  run.model_name = o.model.empty() ? std::string("the embedded default model") : o.model;
  const SynergyModel base =
      o.model.empty() ? decode_model(default_model_bytes(), run.model_name) : load_model(o.model);
  learn::run_add_style(base, run, o.out);
  return kExitOk;
}

int run_learn(const LearnOptions& o) {
  if (!o.add_style.empty()) return run_add_style(o);
  if (!o.model.empty() || !o.joint_map.empty())
    throw InputError(std::string(o.model.empty() ? "--joint-map" : "--model") + " belongs to --add-style");
  const std::filesystem::path mocap = o.mocap.empty() ? default_mocap_dir() : std::filesystem::path(o.mocap);
  if (!std::filesystem::is_directory(mocap))
    throw InputError("learn: mocap folder " + mocap.string() + " does not exist (use --mocap or CROWDSYNTH_MOCAP_DIR)");
  // Output folders are checked before the (long) run, so a typo fails at once.
  check_writable_folder(std::filesystem::path(o.out).parent_path(), "--out");
  if (!o.report.empty()) check_writable_folder(o.report, "--report");
  learn::LearnRun run;
  run.config = o.config;
  run.mocap = mocap;
  run.out = o.out;
  run.sources = o.sources;
  if (o.seed_given) run.seed = o.seed;
  run.report = o.report;
  learn::run_learn_pipeline(run);
  return kExitOk;
}

}  // namespace

Command add_learn_command(CLI::App& parent) {
  auto o = std::make_shared<LearnOptions>();
  CLI::App* sub = parent.add_subcommand("learn", "Learn the synergy model from motion capture");
  sub->add_option("--config", o->config, "Learner configuration (JSON)")->check(CLI::ExistingFile)->capture_default_str();
  sub->add_option("--out", o->out, "Model file to write")->check(non_empty_path())->capture_default_str();
  sub->add_option("--mocap", o->mocap, "Motion-capture folder (default $CROWDSYNTH_MOCAP_DIR or ../shared/mocap)");
  sub->add_option("--sources", o->sources, "Number of sources (overrides the config)")->check(integer_range(1, 16));
  sub->add_option("--seed", o->seed, "Seed of the demixing restarts (default: the config's search.seed, else 1)")
      ->check(seed_value());
  sub->add_option("--report", o->report,
                  "Also write a learning report (anechoic vs PCA vs FastICA VAF tables, JSON, plots) to this folder")->check(non_empty_path());
  sub->add_option("--add-style", o->add_style,
                  "Add one style to a learned model: NAME=FILE.bvh (fitted against the model's frozen sources; "
                  "needs --out)");
  sub->add_option("--model", o->model, "--add-style: the model to add to (default: the embedded default model)")
      ->check(CLI::ExistingFile);
  sub->add_option("--joint-map", o->joint_map,
                  "--add-style: the clip's joint map, a name in <config folder>/joint_maps or a file (default: "
                  "detected from the joint names)")
      ->check(non_empty_path());
  return {sub, [o, sub] {
            o->seed_given = sub->count("--seed") > 0;
            o->out_given = sub->count("--out") > 0;
            return run_learn(*o);
          }};
}

}  // namespace crowdsynth
