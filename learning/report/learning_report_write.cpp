#include "report/learning_report_write.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "report/learning_report_plots.h"

namespace crowdsynth::learn {

namespace {

using nlohmann::json;

std::string num(double v, int digits = 4) {
  if (std::isnan(v)) return "–";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

json jnum(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json jvec(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(jnum(v[i]));
  return a;
}

json jmat(const Eigen::MatrixXd& m) {
  json a = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) a.push_back(jvec(m.row(r).transpose()));
  return a;
}

json jpair(const VafPair& p) { return {{"pooled", jnum(p.pooled)}, {"means", jnum(p.means)}}; }

std::string scaling_name(bool unit) { return unit ? "unit variance" : "raw"; }

std::string file_name(const std::string& path) { return std::filesystem::path(path).filename().string(); }

const SweepRow* row_of(const SweepCase& c, ReportMethod m, int n) {
  for (const MethodSweep& s : c.methods)
    if (s.method == m)
      for (const SweepRow& r : s.rows)
        if (r.n == n) return &r;
  return nullptr;
}

// The starts and iteration limits of an anechoic fit, e.g. "starts: stagewise, 4 marginal, PCA; at
// most 4 runs of <= 300 coarse-band ALS iterations (reseat every 5), <= 100 full-band".
std::string describe(const AnechoicOptions& o) {
  std::ostringstream s;
  s << "starts: " << (o.stagewise_start ? "stagewise, " : "") << o.restarts << " marginal"
    << (o.pca_start ? ", PCA" : "") << "; at most " << o.max_runs << " runs of <= " << o.max_iterations
    << " coarse-band ALS iterations (reseat every " << o.reseat_every << "), <= " << o.fine_iterations
    << " full-band";
  return s.str();
}

void styles_table(std::ostringstream& md, const MocapDatasetReport& rep) {
  md << "| style | group | clips | cycles | s/cycle | m/s (canonical) | deg/cycle | |deg|/cycle |\n"
        "|---|---:|---|---:|---:|---:|---:|---:|\n";
  for (const StyleReport& s : rep.styles) {
    std::string clips;
    for (const std::string& c : s.clips) clips += (clips.empty() ? "" : ", ") + file_name(c);
    md << "| " << s.name << " | " << s.group << " | " << clips << " | " << s.cycles << " | "
       << num(s.mean_duration_s, 2) << " | " << num(s.mean_speed_mps, 2) << " | "
       << num(s.mean_curvature_deg, 1) << " | " << num(s.mean_abs_curvature_deg, 1) << " |\n";
  }
}

void clips_table(std::ostringstream& md, const MocapDatasetReport& rep, const char* split) {
  for (const ClipReport& c : rep.clips) {
    md << "| " << file_name(c.path) << " | " << c.style << " | " << split << " | " << c.map << " | "
       << c.frames << " | " << num(c.duration_s, 1) << " | " << num(c.scale, 3) << " | "
       << c.cycles_found << " | " << c.cycles_accepted << " |\n";
  }
}

void rejected_table(std::ostringstream& md, const MocapDatasetReport& rep, const char* split) {
  for (const RejectedCycle& r : rep.rejected) {
    md << "| " << file_name(r.clip) << " | " << split << " | " << r.cycle << " | " << r.start_frame
       << "-" << r.end_frame << " | " << r.reason << " |\n";
  }
}

void vaf_tables(std::ostringstream& md, const SweepCase& c) {
  const ReportMethod a = ReportMethod::anechoic, p = ReportMethod::pca, f = ReportMethod::fastica;
  const bool held = c.held_out_trials > 0;
  for (int kind = 0; kind < 2; ++kind) {
    const bool means = kind == 1;
    auto get = [&](const VafPair& v) { return means ? v.means : v.pooled; };
    md << "\n" << (means ? "Mean cycles (per style, weighted by cycle count):" : "Pooled over cycles:")
       << "\n\n| n | anechoic train | PCA train | FastICA train |";
    if (held) md << " anechoic held-out (W) | anechoic held-out (W+tau) | PCA held-out (W) | FastICA held-out (W) |";
    md << "\n|---:|---:|---:|---:|" << (held ? "---:|---:|---:|---:|" : "") << "\n";
    const int rows = c.methods.empty() ? 0 : static_cast<int>(c.methods[0].rows.size());
    for (int n = 1; n <= rows; ++n) {
      const SweepRow *ra = row_of(c, a, n), *rp = row_of(c, p, n), *rf = row_of(c, f, n);
      md << "| " << n << " | " << num(ra ? get(ra->training) : kNoValue) << " | "
         << num(rp ? get(rp->training) : kNoValue) << " | " << num(rf ? get(rf->training) : kNoValue) << " |";
      if (held) {
        md << " " << num(ra ? get(ra->held_weights) : kNoValue) << " | "
           << num(ra ? get(ra->held_delays) : kNoValue) << " | "
           << num(rp ? get(rp->held_weights) : kNoValue) << " | "
           << num(rf ? get(rf->held_weights) : kNoValue) << " |";
      }
      md << "\n";
    }
    if (!means) {
      md << "| ceiling | " << num(c.training_ceiling) << " | " << num(c.training_ceiling) << " | "
         << num(c.training_ceiling) << " |";
      if (held) {
        for (int k = 0; k < 4; ++k) md << " " << num(c.held_out_ceiling) << " |";
      }
      md << "\n";
    }
  }
  for (const MethodSweep& s : c.methods)
    for (const SweepRow& r : s.rows)
      if (!r.error.empty()) md << "\n- " << method_name(s.method) << " n=" << r.n << ": not fitted (" << r.error << ")";
  md << "\n";
}

// The DOFs that cap the pooled VAF most: largest cycle-to-cycle scatter, as % of the pooled SST.
void scatter_line(std::ostringstream& md, const SweepCase& c, const std::vector<std::string>& names) {
  if (c.dof_within_sse.size() == 0) return;
  const double sst = c.dof_sst.sum();
  if (!(sst > 0.0)) return;
  std::vector<int> idx(static_cast<std::size_t>(c.dof_within_sse.size()));
  for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = static_cast<int>(i);
  std::sort(idx.begin(), idx.end(), [&](int a, int b) { return c.dof_within_sse[a] > c.dof_within_sse[b]; });
  md << "\nCycle-to-cycle scatter = " << num(100.0 * c.dof_within_sse.sum() / sst, 1)
     << "% of SST (" << num(100.0 * c.dof_offset_sse.sum() / sst, 1)
     << "% from cycle means differing from the style's: posture offsets the pooled SST, taken about "
        "each cycle's own mean, does not contain). Largest: ";
  for (std::size_t k = 0; k < std::min<std::size_t>(6, idx.size()); ++k) {
    const int i = idx[k];
    md << (k ? ", " : "") << (static_cast<std::size_t>(i) < names.size() ? names[static_cast<std::size_t>(i)] : std::to_string(i))
       << " " << num(100.0 * c.dof_within_sse[i] / sst, 1) << "% (offset " << num(100.0 * c.dof_offset_sse[i] / sst, 1)
       << "%, own SST " << num(100.0 * c.dof_sst[i] / sst, 1) << "%)";
  }
  md << ".\n";
}

}  // namespace

std::string report_markdown(const LearningReport& r, const std::vector<std::string>& plots) {
  std::ostringstream md;
  const LearnerRun& run = r.run;
  md << "# Learning report\n\n";
  md << "Anechoic demixing vs PCA vs FastICA (docs/algorithms.md section 2). VAF = 1 - SSE/SST, SST about each "
        "cycle's row mean. *Pooled*: over every gait cycle (capped by the cycle-to-cycle scatter: the "
        "*ceiling* 1 - within-style scatter / SST). *Mean cycles*: the per-style mean cycles the paper "
        "fits. *Held-out*: the method's sources frozen (anechoic: and its delays, (W); or delays "
        "refitted too, (W+tau)), the per-style weights and means refitted on cycles of clips kept out "
        "of the fit. *Unit variance*: every DOF divided by its training standard deviation before "
        "fitting, VAF in that space.\n\n";

  md << "## Run\n\n| item | value |\n|---|---|\n";
  md << "| config | " << run.config << " |\n| samples per cycle | " << run.samples_per_cycle
     << " |\n| model sources | " << run.sources << " |\n| seed | " << run.seed << " |\n";
  md << "| model fit: training VAF (pooled) | " << num(run.fit.training_vaf) << " |\n";
  md << "| model fit: ALS iterations / converged | " << run.fit.iterations << " / "
     << (run.fit.converged ? "yes" : "no") << " |\n";
  md << "| data set (training + held-out) | " << num(run.data_seconds, 1) << " s |\n";
  md << "| model fit (" << describe(run.fit_options) << "; ran " << run.fit.start_kind.size() << ") | "
     << num(run.fit_seconds, 1) << " s |\n";
  md << "| report sweep (" << r.cases.size() << " cases x " << r.options.max_sources << " n x 3 methods; anechoic "
     << describe(r.options.anechoic) << "; delay refit <= " << r.options.refit.max_iterations
     << " alternations; " << r.options.threads << " threads) | " << num(r.sweep_seconds, 1) << " s |\n";
  for (const SweepCase& c : r.cases)
    md << "| sweep: " << c.data << ", " << scaling_name(c.unit_variance) << " | " << num(c.seconds, 1) << " s |\n";

  md << "\n## Data set\n\n### Training styles\n\n";
  styles_table(md, r.training);
  md << "\n### Held-out styles\n\n";
  if (r.held_out.styles.empty()) {
    md << "No held-out cycles (no clip marked \"held_out\": true, or none with an accepted cycle).\n";
  } else {
    styles_table(md, r.held_out);
  }
  for (const std::string& s : r.held_out_skipped) md << "\n- held-out clip skipped: " << s;
  md << "\n### Clips\n\n| clip | style | split | map | frames | s | scale | cycles found | accepted |\n"
        "|---|---|---|---|---:|---:|---:|---:|---:|\n";
  clips_table(md, r.training, "training");
  clips_table(md, r.held_out, "held-out");
  for (const MocapDatasetReport* rep : {&r.training, &r.held_out})
    for (const ClipReport& c : rep->clips)
      if (!c.no_cycle_reason.empty()) md << "\n- " << file_name(c.path) << " gives no cycle: " << c.no_cycle_reason;
  md << "\n### Rejected cycles\n\n";
  if (r.training.rejected.empty() && r.held_out.rejected.empty()) {
    md << "None.\n";
  } else {
    md << "| clip | split | cycle | frames | reason |\n|---|---|---:|---|---|\n";
    rejected_table(md, r.training, "training");
    rejected_table(md, r.held_out, "held-out");
  }
  md << "\n### DOFs\n\n" << r.training.kept_dofs.size() << " of " << r.training.full_dof_count
     << " DOFs learned. ";
  if (r.training.dropped.empty()) {
    md << "None dropped: every DOF's RMS deviation over all accepted training cycles is at or above "
          "the near-constant limits (" << num(MocapDatasetOptions{}.min_rotation_rms_deg, 2) << " deg, "
       << num(MocapDatasetOptions{}.min_height_rms_m * 1000.0, 1) << " mm for the root height).\n";
  } else {
    md << "Dropped as near-constant (refilled with their mean in the model):\n\n"
          "| DOF | RMS | value (mean) | reason |\n|---|---:|---:|---|\n";
    for (const DroppedDof& d : r.training.dropped)
      md << "| " << d.name << " | " << num(d.rms, 4) << " | " << num(d.value, 4) << " | " << d.reason << " |\n";
  }
  md << "\nHeld-out cycles are built with no DOF dropped and reduced to the training DOFs.\n";

  md << "\n## Claim: 3 anechoic sources vs PCA with 6\n\n"
        "| data | scaling | measure | anechoic n=3 | PCA n=6 | reached |\n|---|---|---|---:|---:|---|\n";
  for (const SweepCase& c : r.cases)
    for (const ClaimCheck& k : c.claims)
      md << "| " << c.data << " | " << scaling_name(c.unit_variance) << " | " << k.measure << " | "
         << num(k.anechoic_3) << " | " << num(k.pca_6) << " | " << (k.reached ? "**yes**" : "no") << " |\n";

  md << "\n## VAF vs number of sources\n";
  for (const SweepCase& c : r.cases) {
    md << "\n### " << c.data << ", " << scaling_name(c.unit_variance) << "\n\n"
       << c.training_trials << " training cycles in " << c.training_groups << " style(s), "
       << c.held_out_trials << " held-out cycles";
    if (!c.held_out_styles.empty()) {
      md << " (";
      for (std::size_t s = 0; s < c.held_out_styles.size(); ++s) md << (s ? ", " : "") << c.held_out_styles[s];
      md << ")";
    }
    md << ", " << c.dofs << " DOFs. Pooled ceiling: training " << num(c.training_ceiling)
       << ", held-out " << num(c.held_out_ceiling) << ".\n";
    if (!c.unscaled_dofs.empty()) {
      md << "\nNot scaled (training std < " << kUnitVarianceFloor << " x the largest, near-constant in these cycles): ";
      for (std::size_t k = 0; k < c.unscaled_dofs.size(); ++k) {
        const auto i = static_cast<std::size_t>(c.unscaled_dofs[k]);
        md << (k ? ", " : "") << (i < r.training.kept_names.size() ? r.training.kept_names[i] : std::to_string(i));
      }
      md << ".\n";
    }
    scatter_line(md, c, r.training.kept_names);
    vaf_tables(md, c);
  }
  if (!plots.empty()) {
    md << "\n## Plots\n\n";
    for (const std::string& p : plots) md << "![" << p << "](" << p << ")\n\n";
  }
  return md.str();
}

json report_json(const LearningReport& r) {
  json j;
  const LearnerRun& run = r.run;
  j["run"] = {{"config", run.config},
              {"samples_per_cycle", run.samples_per_cycle},
              {"sources", run.sources},
              {"seed", run.seed},
              {"data_seconds", run.data_seconds},
              {"fit_seconds", run.fit_seconds},
              {"sweep_seconds", r.sweep_seconds},
              {"training_vaf", jnum(run.fit.training_vaf)},
              {"iterations", run.fit.iterations},
              {"converged", run.fit.converged},
              {"fit_options", describe(run.fit_options)},
              {"fit_starts_run", run.fit.start_kind}};
  j["sweep_options"] = {{"max_sources", r.options.max_sources},
                        {"anechoic_restarts", r.options.anechoic.restarts},
                        {"anechoic_max_iterations", r.options.anechoic.max_iterations},
                        {"anechoic_pca_start", r.options.anechoic.pca_start},
                        {"anechoic_stagewise_start", r.options.anechoic.stagewise_start},
                        {"refit_max_iterations", r.options.refit.max_iterations},
                        {"fastica_max_iterations", r.options.fastica.max_iterations}};
  for (const auto& [key, rep] : {std::pair<const char*, const MocapDatasetReport*>{"training", &r.training},
                                 {"held_out", &r.held_out}}) {
    json d;
    d["styles"] = json::array();
    for (const StyleReport& s : rep->styles)
      d["styles"].push_back({{"name", s.name}, {"group", s.group}, {"clips", s.clips}, {"cycles", s.cycles},
                             {"mean_duration_s", s.mean_duration_s}, {"mean_speed_mps", s.mean_speed_mps},
                             {"mean_source_speed_mps", s.mean_source_speed_mps},
                             {"mean_curvature_deg", s.mean_curvature_deg},
                             {"mean_abs_curvature_deg", s.mean_abs_curvature_deg}});
    d["clips"] = json::array();
    for (const ClipReport& c : rep->clips)
      d["clips"].push_back({{"path", c.path}, {"style", c.style}, {"map", c.map}, {"frames", c.frames},
                            {"duration_s", c.duration_s}, {"scale", c.scale}, {"cycles_found", c.cycles_found},
                            {"cycles_accepted", c.cycles_accepted}, {"no_cycle_reason", c.no_cycle_reason}});
    d["rejected"] = json::array();
    for (const RejectedCycle& c : rep->rejected)
      d["rejected"].push_back({{"clip", c.clip}, {"cycle", c.cycle}, {"start_frame", c.start_frame},
                               {"end_frame", c.end_frame}, {"reason", c.reason}});
    j["data"][key] = d;
  }
  j["data"]["held_out"]["skipped"] = r.held_out_skipped;
  j["data"]["kept_dofs"] = r.training.kept_names;
  j["data"]["dropped_dofs"] = json::array();
  for (const DroppedDof& d : r.training.dropped)
    j["data"]["dropped_dofs"].push_back({{"name", d.name}, {"dof", d.dof}, {"rms", d.rms}, {"value", d.value},
                                         {"reason", d.reason}});
  j["cases"] = json::array();
  for (const SweepCase& c : r.cases) {
    json jc = {{"data", c.data},
               {"scaling", c.unit_variance ? "unit_variance" : "raw"},
               {"dofs", c.dofs},
               {"training_trials", c.training_trials},
               {"training_groups", c.training_groups},
               {"held_out_trials", c.held_out_trials},
               {"held_out_groups", c.held_out_groups},
               {"held_out_styles", c.held_out_styles},
               {"training_ceiling", jnum(c.training_ceiling)},
               {"held_out_ceiling", jnum(c.held_out_ceiling)},
               {"scale", jvec(c.scale)},
               {"unscaled_dofs", c.unscaled_dofs},
               {"dof_within_sse", jvec(c.dof_within_sse)},
               {"dof_offset_sse", jvec(c.dof_offset_sse)},
               {"dof_sst", jvec(c.dof_sst)},
               {"seconds", c.seconds}};
    for (const MethodSweep& m : c.methods) {
      json rows = json::array();
      for (const SweepRow& row : m.rows)
        rows.push_back({{"n", row.n}, {"training", jpair(row.training)}, {"held_weights", jpair(row.held_weights)},
                        {"held_weights_delays", jpair(row.held_delays)}, {"seconds", row.seconds},
                        {"error", row.error}});
      jc["methods"][method_name(m.method)] = rows;
    }
    jc["claims"] = json::array();
    for (const ClaimCheck& k : c.claims)
      jc["claims"].push_back({{"measure", k.measure}, {"anechoic_3", jnum(k.anechoic_3)}, {"pca_6", jnum(k.pca_6)},
                              {"reached", k.reached}});
    j["cases"].push_back(jc);
  }
  const MixtureModel& m = run.fit.model;
  json model = {{"samples", m.samples}, {"sources", jmat(m.sources)}, {"delays", jmat(m.delays)},
                {"means", jmat(m.means)}};
  for (const Eigen::MatrixXd& w : m.weights) model["weights"].push_back(jmat(w));
  j["model"] = model;
  return j;
}

void write_text_file(const std::filesystem::path& path, const std::string& text) {
  std::filesystem::path tmp = path;
  tmp += ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << text;
    out.flush();
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  std::filesystem::rename(tmp, path);
}

WrittenReport write_learning_report(const LearningReport& report, const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  WrittenReport out;
  const PlotResult plots = write_report_plots(report, dir);
  std::vector<std::string> names;
  for (const std::filesystem::path& p : plots.files) names.push_back(p.filename().string());
  out.warnings = plots.warnings;
  write_text_file(dir / "learning_report.md", report_markdown(report, names));
  write_text_file(dir / "learning_report.json", report_json(report).dump(1) + "\n");
  out.files = {dir / "learning_report.md", dir / "learning_report.json"};
  out.files.insert(out.files.end(), plots.files.begin(), plots.files.end());
  return out;
}

}  // namespace crowdsynth::learn
