// `crowdsynth learn`: mocap -> gait cycles -> anechoic synergies -> model file.
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

#include "anechoic.h"
#include "app/command.h"
#include "app/output_check.h"
#include "io/input_error.h"
#include "io/model_file.h"
#include "learn_config.h"
#include "learning_report.h"
#include "learning_report_write.h"
#include "lut_bake.h"
#include "model_builder.h"
#include "retarget.h"
#include "stance_floor.h"
#include "svr_maps.h"

namespace crowdsynth {
namespace {

struct LearnOptions {
  std::string config = "learning/configs/default.json";
  std::string out = "assets/default_model.csm";
  std::string mocap;
  int sources = 0;  // 0: the config's
  uint64_t seed = 1;
  std::string report;  // empty: no learning report
};

// The style whose cycles form the report's "straight walking alone" cases (learning_report.h).
constexpr const char* kStraightStyle = "straight";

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

// The learning report (learning_report.h): sweep of anechoic / PCA / FastICA, markdown, JSON, plots.
template <typename Elapsed>
void write_report(const LearnOptions& o, const learn::LearnConfig& config, const learn::MocapDataset& data,
                  const learn::HeldOutDataset& held, const learn::AnechoicOptions& fit_options,
                  const learn::AnechoicFit& fit, double data_seconds,
                  double fit_seconds, Elapsed elapsed) {
  learn::LearningReport report;
  report.run.config = o.config;
  report.run.samples_per_cycle = config.samples_per_cycle;
  report.run.sources = config.sources;
  report.run.seed = o.seed;
  report.run.fit = fit;
  report.run.fit_options = fit_options;
  report.run.data_seconds = data_seconds;
  report.run.fit_seconds = fit_seconds;
  report.training = data.report;
  report.held_out = held.data.report;
  report.held_out_skipped = held.skipped;
  report.straight_style = kStraightStyle;
  report.options = learn::default_sweep_options();
  report.options.anechoic.seed = o.seed;
  report.options.fastica.seed = o.seed;
  const double t0 = elapsed();
  std::fprintf(stderr, "learn: report sweep (n = 1..%d, 3 methods, raw and unit variance, %s and all styles)\n",
               report.options.max_sources, kStraightStyle);
  report.cases = learn::sweep_cases(data, held.data, kStraightStyle, report.options);
  report.sweep_seconds = elapsed() - t0;
  for (const learn::SweepCase& c : report.cases)
    for (const learn::ClaimCheck& k : c.claims)
      if (k.measure == "training, pooled cycles" || k.measure == "held-out, pooled, weights + delays refit")
        std::fprintf(stderr, "  %-10s %-13s %-40s anechoic n=3 %.4f vs PCA n=6 %.4f: %s\n", c.data.c_str(),
                     c.unit_variance ? "unit variance" : "raw", k.measure.c_str(), k.anechoic_3, k.pca_6,
                     k.reached ? "reached" : "not reached");
  const learn::WrittenReport written = learn::write_learning_report(report, o.report);
  for (const std::string& w : written.warnings) std::fprintf(stderr, "learn: warning: %s\n", w.c_str());
  std::printf("wrote the learning report to %s (%zu files; sweep %.1f s, total %.1f s)\n", o.report.c_str(),
              written.files.size(), report.sweep_seconds, elapsed());
}

int run_learn(const LearnOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto elapsed = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  const std::filesystem::path mocap = o.mocap.empty() ? default_mocap_dir() : std::filesystem::path(o.mocap);
  if (!std::filesystem::is_directory(mocap))
    throw InputError("learn: mocap folder " + mocap.string() + " does not exist (use --mocap or CROWDSYNTH_MOCAP_DIR)");
  learn::LearnConfig config = learn::load_learn_config(o.config, mocap);
  // Output folders are checked before the (long) run, so a typo fails at once.
  check_writable_folder(std::filesystem::path(o.out).parent_path(), "--out");
  if (!o.report.empty()) check_writable_folder(o.report, "--report");
  if (o.sources > 0) config.sources = o.sources;

  std::fprintf(stderr, "learn: %zu styles from %s\n", config.styles.size(), o.config.c_str());
  learn::MocapDatasetOptions dopt;
  dopt.cycles.samples = config.samples_per_cycle;
  learn::MocapDataset data = learn::build_training_dataset(config, dopt);
  for (const learn::ClipReport& c : data.report.clips)
    if (!c.no_cycle_reason.empty())
      std::fprintf(stderr, "learn: warning: %s (style '%s') gives no training cycle: %s\n", c.path.c_str(),
                   c.style.c_str(), c.no_cycle_reason.c_str());
  for (const learn::StyleReport& s : data.report.styles)
    std::fprintf(stderr, "  %-12s %3d cycles from %zu clips, %.2f s/cycle, %.2f m/s, %+.1f deg/cycle\n",
                 s.name.c_str(), s.cycles, s.clips.size(), s.mean_duration_s, s.mean_speed_mps, s.mean_curvature_deg);
  std::fprintf(stderr, "learn: %zu trials, %zu DOFs kept, %zu dropped, %zu cycles rejected (%.1f s)\n",
               data.trials.size(), data.report.kept_dofs.size(), data.report.dropped.size(),
               data.report.rejected.size(), elapsed());
  learn::HeldOutDataset held;
  if (!o.report.empty()) {
    held = learn::build_held_out_dataset(config.entries(true), dopt, data.report);
    std::fprintf(stderr, "learn: %zu held-out cycles from %zu clips (%.1f s)\n", held.data.trials.size(),
                 held.data.report.clips.size(), elapsed());
    for (const std::string& s : held.skipped) std::fprintf(stderr, "learn: warning: held-out %s\n", s.c_str());
  }
  const double data_seconds = elapsed();

  learn::AnechoicOptions aopt;
  aopt.sources = config.sources;
  aopt.seed = o.seed;
  learn::AnechoicFit fit = learn::fit_anechoic(data.trials, aopt);
  std::fprintf(stderr, "learn: anechoic n=%d: training VAF %.4f after %d iterations (%.1f s)\n", config.sources,
               fit.training_vaf, fit.iterations, elapsed());
  const double fit_seconds = elapsed() - data_seconds;

  nlohmann::json prov;
  prov["config"] = o.config;
  prov["sources"] = config.sources;
  prov["samples_per_cycle"] = config.samples_per_cycle;
  prov["training_vaf"] = fit.training_vaf;
  for (const learn::StyleReport& s : data.report.styles) {
    nlohmann::json js;
    js["name"] = s.name;
    js["cycles"] = s.cycles;
    js["clips"] = s.clips;
    prov["styles"].push_back(js);
  }
  for (const learn::DroppedDof& d : data.report.dropped) prov["dropped_dofs"].push_back(d.name);
  SynergyModel model = learn::build_synergy_model(data, fit, prov);
  // Each style's synthesized stance back on the canonical floor (stance_floor.h).
  const std::vector<double> shifts = learn::level_stance_floor(model, learn::kCanonicalStanceAnkleHeight);
  std::fprintf(stderr, "learn: stance floor, root height moved by");
  for (size_t s = 0; s < shifts.size(); ++s)
    std::fprintf(stderr, "%s %s %+.1f cm", s ? "," : "", model.styles[s].name.c_str(), shifts[s] * 100.0);
  std::fprintf(stderr, "\n");
  // Dynamic primitives: one epsilon-SVR per (DOF, source) from the oscillator state to the
  // delayed source, baked into the lookup table the runtime samples.
  learn::SvrMapSet maps = learn::train_svr_maps(model);
  model.lut = learn::bake_synergy_lut(maps, learn::kDefaultLutResolution);
  std::fprintf(stderr, "learn: %zu SVR maps trained (%.1f s) and baked at %ux%u (%.1f s)\n", maps.maps.size(),
               maps.train_seconds, model.lut.resolution, model.lut.resolution, elapsed());
  std::filesystem::path out(o.out);
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  save_model(out, model);
  std::printf("wrote %s (%ju bytes, %zu styles, %u sources, %zu learned DOFs) in %.1f s\n", out.c_str(),
              static_cast<uintmax_t>(std::filesystem::file_size(out)), model.styles.size(), model.sources,
              model.learned_count(), elapsed());
  if (!o.report.empty()) write_report(o, config, data, held, aopt, fit, data_seconds, fit_seconds, elapsed);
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
  sub->add_option("--seed", o->seed, "Seed of the demixing restarts")->check(seed_value())->capture_default_str();
  sub->add_option("--report", o->report,
                  "Also write a learning report (anechoic vs PCA vs FastICA VAF tables, JSON, plots) to this folder")->check(non_empty_path());
  return {sub, [o] { return run_learn(*o); }};
}

}  // namespace crowdsynth
