#include "pipeline/learn_pipeline.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <vector>

#include <nlohmann/json.hpp>

#include "anim/synergy_model.h"
#include "data/canonical_skeleton.h"
#include "demixing/anechoic.h"
#include "demixing/mixture_model.h"
#include "io/model_file.h"
#include "pipeline/learn_config.h"
#include "primitives/lut_bake.h"
#include "primitives/model_builder.h"
#include "primitives/stance_floor.h"
#include "primitives/svr_maps.h"
#include "report/learning_report.h"
#include "report/learning_report_write.h"

namespace crowdsynth::learn {
namespace {

// The style whose cycles form the report's "straight walking alone" cases (learning_report.h).
constexpr const char* kStraightStyle = "straight";

// Seconds since construction (steady clock).
class Stopwatch {
 public:
  double operator()() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_ = Clock::now();
};

// The learning report (learning_report.h): sweep of anechoic / PCA / FastICA, markdown, JSON,
// plots.
void write_report(const LearnRun& o, const LearnConfig& config, const MocapDataset& data,
                  const HeldOutDataset& held, const AnechoicOptions& fit_options,
                  const AnechoicFit& fit, double data_seconds, double fit_seconds,
                  const Stopwatch& elapsed) {
  LearningReport report;
  const std::uint64_t seed = fit_options.seed;
  report.run.config = o.config.string();
  report.run.samples_per_cycle = config.samples_per_cycle;
  report.run.sources = config.sources;
  report.run.seed = seed;
  report.run.fit = fit;
  report.run.fit_options = fit_options;
  report.run.data_seconds = data_seconds;
  report.run.fit_seconds = fit_seconds;
  report.training = data.report;
  report.held_out = held.data.report;
  report.held_out_skipped = held.skipped;
  report.straight_style = kStraightStyle;
  report.options = default_sweep_options();
  report.options.anechoic.seed = seed;
  report.options.fastica.seed = seed;
  const double t0 = elapsed();
  std::fprintf(
      stderr,
      "learn: report sweep (n = 1..%d, 3 methods, raw and unit variance, %s and all styles)\n",
      report.options.max_sources, kStraightStyle);
  report.cases = sweep_cases(data, held.data, kStraightStyle, report.options);
  report.sweep_seconds = elapsed() - t0;
  for (const SweepCase& c : report.cases)
    for (const ClaimCheck& k : c.claims)
      if (k.measure == "training, pooled cycles" ||
          k.measure == "held-out, pooled, weights + delays refit")
        std::fprintf(stderr, "  %-10s %-13s %-40s anechoic n=3 %.4f vs PCA n=6 %.4f: %s\n",
                     c.data.c_str(), c.unit_variance ? "unit variance" : "raw", k.measure.c_str(),
                     k.anechoic_3, k.pca_6, k.reached ? "reached" : "not reached");
  const WrittenReport written = write_learning_report(report, o.report);
  for (const std::string& w : written.warnings)
    std::fprintf(stderr, "learn: warning: %s\n", w.c_str());
  std::printf("wrote the learning report to %s (%zu files; sweep %.1f s, total %.1f s)\n",
              o.report.c_str(), written.files.size(), report.sweep_seconds, elapsed());
}

}  // namespace

void run_learn_pipeline(const LearnRun& o) {
  const Stopwatch elapsed;
  LearnConfig config = load_learn_config(o.config, o.mocap);
  if (o.sources > 0) config.sources = o.sources;
  if (o.seed) config.search.options.seed = *o.seed;

  std::fprintf(stderr, "learn: %zu styles from %s\n", config.styles.size(), o.config.c_str());
  MocapDatasetOptions dopt;
  dopt.cycles.samples = config.samples_per_cycle;
  MocapDataset data = build_training_dataset(config, dopt);
  for (const ClipReport& c : data.report.clips)
    if (!c.no_cycle_reason.empty())
      std::fprintf(stderr, "learn: warning: %s (style '%s') gives no training cycle: %s\n",
                   c.path.c_str(), c.style.c_str(), c.no_cycle_reason.c_str());
  for (const StyleReport& s : data.report.styles)
    std::fprintf(stderr,
                 "  %-12s %3d cycles from %zu clips, %.2f s/cycle, %.2f m/s, %+.1f deg/cycle\n",
                 s.name.c_str(), s.cycles, s.clips.size(), s.mean_duration_s, s.mean_speed_mps,
                 s.mean_curvature_deg);
  std::fprintf(stderr,
               "learn: %zu trials, %zu DOFs kept, %zu dropped, %zu cycles rejected (%.1f s)\n",
               data.trials.size(), data.report.kept_dofs.size(), data.report.dropped.size(),
               data.report.rejected.size(), elapsed());
  HeldOutDataset held;
  if (!o.report.empty()) {
    held = build_held_out_dataset(config.entries(true), dopt, data.report);
    std::fprintf(stderr, "learn: %zu held-out cycles from %zu clips (%.1f s)\n",
                 held.data.trials.size(), held.data.report.clips.size(), elapsed());
    for (const std::string& s : held.skipped)
      std::fprintf(stderr, "learn: warning: held-out %s\n", s.c_str());
  }
  const double data_seconds = elapsed();

  AnechoicOptions aopt = config.search.options;
  aopt.sources = config.sources;
  std::vector<int> cycles;
  for (const StyleReport& s : data.report.styles) cycles.push_back(s.cycles);
  aopt.group_weight = style_balance_weights(cycles, config.style_balance);
  if (!aopt.group_weight.empty()) {
    std::fprintf(stderr, "learn: style_balance %g: each cycle counts", config.style_balance);
    for (size_t s = 0; s < cycles.size(); ++s)
      std::fprintf(stderr, "%s %s %.2fx", s ? "," : "", data.report.styles[s].name.c_str(),
                   aopt.group_weight[s]);
    std::fprintf(stderr, "\n");
  }
  AnechoicFit fit = fit_anechoic(data.trials, aopt);
  // A style-balanced fit's own VAF is the weighted one; the model's is every cycle once, as
  // without balance (so runs compare), and that is the one the report and provenance keep.
  const double weighted_vaf = fit.training_vaf;
  if (!aopt.group_weight.empty()) fit.training_vaf = model_vaf(fit.model, data.trials);
  // The training VAF is pooled over every cycle (each around its own DOF means), and the model
  // gives each style one cycle: the cycle-to-cycle scatter within a style counts as error, so
  // the style mean cycles themselves bound it (the "ceiling").
  const GroupMeans means = group_means(data.trials);
  const double ceiling = means.sst > 0.0 ? 1.0 - means.within_sse / means.sst : 1.0;
  std::fprintf(stderr,
               "learn: anechoic n=%d: training VAF %.4f pooled over %zu cycles (the style mean "
               "cycles themselves: %.4f) after %d iterations (%.1f s)\n",
               config.sources, fit.training_vaf, data.trials.size(), ceiling, fit.iterations,
               elapsed());
  if (!aopt.group_weight.empty())
    std::fprintf(stderr, "learn: the style-balanced training VAF (weighted cycles): %.4f\n",
                 weighted_vaf);
  const double fit_seconds = elapsed() - data_seconds;

  nlohmann::json prov;
  prov["config"] = o.config.string();
  prov["sources"] = config.sources;
  prov["samples_per_cycle"] = config.samples_per_cycle;
  prov["training_vaf"] = fit.training_vaf;
  prov["style_balance"] = config.style_balance;
  for (const StyleReport& s : data.report.styles) {
    nlohmann::json js;
    js["name"] = s.name;
    js["cycles"] = s.cycles;
    js["clips"] = s.clips;
    prov["styles"].push_back(js);
  }
  for (const DroppedDof& d : data.report.dropped) prov["dropped_dofs"].push_back(d.name);
  SynergyModel model = build_synergy_model(data, fit, prov);
  // Each style's synthesized stance back on the canonical floor (stance_floor.h).
  const std::vector<double> shifts = level_stance_floor(model, kCanonicalStanceAnkleHeight);
  std::fprintf(stderr, "learn: stance floor, root height moved by");
  for (size_t s = 0; s < shifts.size(); ++s)
    std::fprintf(stderr, "%s %s %+.1f cm", s ? "," : "", model.styles[s].name.c_str(),
                 shifts[s] * 100.0);
  std::fprintf(stderr, "\n");
  // Dynamic primitives: one epsilon-SVR per (DOF, source) from the oscillator state to the
  // delayed source, baked into the lookup table the runtime samples.
  SvrMapSet maps = train_svr_maps(model);
  model.lut = bake_synergy_lut(maps, kDefaultLutResolution);
  std::fprintf(stderr, "learn: %zu SVR maps trained (%.1f s) and baked at %ux%u (%.1f s)\n",
               maps.maps.size(), maps.train_seconds, model.lut.resolution, model.lut.resolution,
               elapsed());
  const std::filesystem::path& out = o.out;
  if (out.has_parent_path()) std::filesystem::create_directories(out.parent_path());
  save_model(out, model);
  std::printf("wrote %s (%ju bytes, %zu styles, %u sources, %zu learned DOFs) in %.1f s\n",
              out.c_str(), static_cast<uintmax_t>(std::filesystem::file_size(out)),
              model.styles.size(), model.sources, model.learned_count(), elapsed());
  if (!o.report.empty())
    write_report(o, config, data, held, aopt, fit, data_seconds, fit_seconds, elapsed);
}

}  // namespace crowdsynth::learn
