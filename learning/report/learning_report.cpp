#include "report/learning_report.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <thread>
#include <cmath>
#include <map>
#include <stdexcept>

#include "base/input_error.h"
#include "demixing/pca.h"
#include "demixing/vaf.h"

namespace crowdsynth::learn {

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

void check_held_out(const TrialSet& training, const TrialSet& held_out) {
  if (held_out.empty()) return;
  validate_trials(held_out);
  if (held_out[0].x.rows() != training[0].x.rows() || held_out[0].x.cols() != training[0].x.cols()) {
    throw std::invalid_argument("learning report: held-out cycles are " +
                                std::to_string(held_out[0].x.rows()) + "x" +
                                std::to_string(held_out[0].x.cols()) + ", training cycles " +
                                std::to_string(training[0].x.rows()) + "x" +
                                std::to_string(training[0].x.cols()));
  }
}

double ceiling(const TrialSet& trials) {
  if (trials.empty()) return kNoValue;
  const GroupMeans gm = group_means(trials);
  return gm.sst > 0.0 ? 1.0 - gm.within_sse / gm.sst : 1.0;
}

// Fits one method with n sources; throws std::invalid_argument when n is out of its range.
MixtureModel fit_method(ReportMethod method, const TrialSet& training, const StackedSvd& svd, int n,
                        const SweepOptions& o) {
  switch (method) {
    case ReportMethod::anechoic: {
      AnechoicOptions a = o.anechoic;
      a.sources = n;
      return fit_anechoic(training, a).model;
    }
    case ReportMethod::pca:
      return pca_model(svd, n);
    case ReportMethod::fastica:
      return fit_fastica(training, n, o.fastica).model;
  }
  throw std::invalid_argument("learning report: unknown method");
}

SweepRow sweep_row(ReportMethod method, const TrialSet& training, const TrialSet& held_out,
                   const StackedSvd& svd, int n, const SweepOptions& o) {
  const auto t0 = Clock::now();
  SweepRow row;
  row.n = n;
  try {
    const MixtureModel model = fit_method(method, training, svd, n, o);
    row.training = model_vafs(model, training);
    if (!held_out.empty()) {
      row.held_weights = model_vafs(refit_weights(model, held_out), held_out);
      if (method == ReportMethod::anechoic) {
        row.held_delays = model_vafs(refit_weights_and_delays(model, held_out, o.refit).model, held_out);
      }
    }
  } catch (const std::invalid_argument& e) {
    row.error = e.what();
  }
  row.seconds = seconds_since(t0);
  return row;
}

const SweepRow* find_row(const SweepCase& c, ReportMethod method, int n) {
  for (const MethodSweep& m : c.methods)
    if (m.method == method)
      for (const SweepRow& r : m.rows)
        if (r.n == n && r.error.empty()) return &r;
  return nullptr;
}

void add_claims(SweepCase& c) {
  const SweepRow* a = find_row(c, ReportMethod::anechoic, 3);
  const SweepRow* p = find_row(c, ReportMethod::pca, 6);
  if (!a || !p) return;
  auto add = [&](const std::string& measure, double av, double pv) {
    if (std::isnan(av) || std::isnan(pv)) return;
    c.claims.push_back({measure, av, pv, av >= pv});
  };
  add("training, pooled cycles", a->training.pooled, p->training.pooled);
  add("training, mean cycles", a->training.means, p->training.means);
  add("held-out, pooled, weights refit", a->held_weights.pooled, p->held_weights.pooled);
  add("held-out, pooled, weights + delays refit", a->held_delays.pooled, p->held_weights.pooled);
  add("held-out, mean cycles, weights refit", a->held_weights.means, p->held_weights.means);
  add("held-out, mean cycles, weights + delays refit", a->held_delays.means, p->held_weights.means);
}

}  // namespace

const char* method_name(ReportMethod method) {
  switch (method) {
    case ReportMethod::anechoic:
      return "anechoic";
    case ReportMethod::pca:
      return "pca";
    case ReportMethod::fastica:
      return "fastica";
  }
  return "?";
}

VafPair model_vafs(const MixtureModel& model, const TrialSet& trials) {
  VafPair out;
  out.pooled = model_vaf(model, trials);
  const GroupMeans gm = group_means(trials);
  double sse = 0.0, sst = 0.0;
  for (int g = 0; g < gm.groups; ++g) {
    const Eigen::MatrixXd y = gm.cycles.middleRows(static_cast<Eigen::Index>(g) * gm.dofs, gm.dofs);
    const Eigen::MatrixXd y_hat = reconstruct(model, g);
    if (y_hat.rows() != y.rows() || y_hat.cols() != y.cols())
      throw std::invalid_argument("learning report: model and trials differ in size");
    sse += gm.trial_count[g] * (y - y_hat).squaredNorm();
    sst += gm.trial_count[g] * (y.colwise() - y.rowwise().mean()).squaredNorm();
  }
  VafSums sums;
  sums.sse = sse;
  sums.sst = sst;
  out.means = sums.vaf();
  return out;
}

SweepOptions default_sweep_options() {
  SweepOptions o;
  o.anechoic.restarts = 1;
  o.anechoic.stagewise_start = false;
  o.anechoic.reseat_every = 0;
  o.anechoic.max_iterations = 100;
  o.anechoic.max_runs = 2;
  o.anechoic.fine_iterations = 50;
  // Without the model fit's wider global search (grow and random starts, full-band delay
  // multistarts, a 6-harmonic whitened coarse band): 16 fits per case would take several times
  // as long.
  o.anechoic.grow_start = false;
  o.anechoic.random_starts = 0;
  o.anechoic.delay_multistarts = 0;
  o.anechoic.coarse_harmonics = 4;
  o.anechoic.whiten = 0.0;
  o.anechoic.threads = 1;  // the cases run in parallel instead (SweepOptions::threads)
  o.refit.max_iterations = 30;
  return o;
}

Eigen::VectorXd dof_std(const TrialSet& trials) {
  validate_trials(trials);
  const Eigen::Index d = trials[0].x.rows();
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(d), sq = Eigen::VectorXd::Zero(d);
  double count = 0.0;
  for (const Trial& t : trials) {
    sum += t.x.rowwise().sum();
    count += static_cast<double>(t.x.cols());
  }
  const Eigen::VectorXd mean = sum / count;
  for (const Trial& t : trials) sq += (t.x.colwise() - mean).rowwise().squaredNorm();
  return (sq / count).cwiseSqrt();
}

TrialSet scale_dofs(const TrialSet& trials, const Eigen::VectorXd& scale) {
  TrialSet out = trials;
  for (Trial& t : out) {
    if (t.x.rows() != scale.size())
      throw std::invalid_argument("scale_dofs: " + std::to_string(scale.size()) + " scales for " +
                                  std::to_string(t.x.rows()) + " DOFs");
    for (Eigen::Index i = 0; i < scale.size(); ++i)
      if (scale[i] > 0.0) t.x.row(i) /= scale[i];
  }
  return out;
}

SweepCase sweep_case(const std::string& name, const TrialSet& training_in, const TrialSet& held_in,
                     bool unit_variance, const SweepOptions& options,
                     const std::vector<std::string>& held_out_styles) {
  const auto t0 = Clock::now();
  validate_trials(training_in);
  check_held_out(training_in, held_in);
  SweepCase c;
  c.data = name;
  c.unit_variance = unit_variance;
  TrialSet training = training_in, held_out = held_in;
  if (unit_variance) {
    c.scale = dof_std(training_in);
    const double floor = kUnitVarianceFloor * c.scale.maxCoeff();
    for (Eigen::Index i = 0; i < c.scale.size(); ++i) {
      if (c.scale[i] < floor) {
        c.scale[i] = 1.0;
        c.unscaled_dofs.push_back(static_cast<int>(i));
      }
    }
    training = scale_dofs(training_in, c.scale);
    if (!held_in.empty()) held_out = scale_dofs(held_in, c.scale);
  }
  c.dofs = static_cast<int>(training[0].x.rows());
  c.training_trials = static_cast<int>(training.size());
  c.training_groups = group_count(training);
  c.held_out_trials = static_cast<int>(held_out.size());
  c.held_out_groups = held_out.empty() ? 0 : group_count(held_out);
  c.held_out_styles = held_out_styles;
  c.training_ceiling = ceiling(training);
  c.held_out_ceiling = ceiling(held_out);
  {
    const GroupMeans gm = group_means(training);
    c.dof_within_sse = c.dof_offset_sse = c.dof_sst = Eigen::VectorXd::Zero(c.dofs);
    for (const Trial& t : training) {
      const Eigen::MatrixXd m = gm.cycles.middleRows(static_cast<Eigen::Index>(t.group) * c.dofs, c.dofs);
      c.dof_within_sse += (t.x - m).rowwise().squaredNorm();
      c.dof_offset_sse += (t.x.rowwise().mean() - m.rowwise().mean()).array().square().matrix() *
                          static_cast<double>(t.x.cols());
      c.dof_sst += (t.x.colwise() - t.x.rowwise().mean()).rowwise().squaredNorm();
    }
  }

  const StackedSvd svd = stacked_svd(training);
  for (ReportMethod m : {ReportMethod::anechoic, ReportMethod::pca, ReportMethod::fastica}) {
    MethodSweep sweep;
    sweep.method = m;
    for (int n = 1; n <= options.max_sources; ++n)
      sweep.rows.push_back(sweep_row(m, training, held_out, svd, n, options));
    c.methods.push_back(std::move(sweep));
  }
  add_claims(c);
  c.seconds = seconds_since(t0);
  return c;
}

HeldOutDataset build_held_out_dataset(const std::vector<MocapClipEntry>& entries,
                                      const MocapDatasetOptions& options,
                                      const MocapDatasetReport& training) {
  HeldOutDataset out;
  MocapDatasetReport& rep = out.data.report;
  MocapDatasetOptions keep_all = options;
  // Limit 0: nothing is below it, so every DOF is kept and the training selection can be applied.
  keep_all.min_rotation_rms_deg = 0.0;
  keep_all.min_height_rms_m = 0.0;
  std::map<std::string, int> style_index;
  for (std::size_t e = 0; e < entries.size(); ++e) {
    MocapDataset one;
    try {
      one = build_mocap_dataset({entries[e]}, keep_all);
    } catch (const StyleWithoutCycles& err) {
      // No accepted cycle in this clip: reported, not fatal (held-out cycles are optional).
      // Other errors (unreadable or invalid files) propagate, as for the training set.
      out.skipped.push_back(err.what());
      continue;
    }
    auto [it, inserted] = style_index.try_emplace(entries[e].style, static_cast<int>(rep.styles.size()));
    if (inserted) {
      StyleReport s = one.report.styles[0];
      s.group = it->second;
      rep.styles.push_back(s);
    } else {
      // Combine the style's statistics, weighted by cycles.
      StyleReport& s = rep.styles[static_cast<std::size_t>(it->second)];
      const StyleReport& o = one.report.styles[0];
      const double a = s.cycles, b = o.cycles, n = a + b;
      s.mean_duration_s = (a * s.mean_duration_s + b * o.mean_duration_s) / n;
      s.mean_speed_mps = (a * s.mean_speed_mps + b * o.mean_speed_mps) / n;
      s.mean_source_speed_mps = (a * s.mean_source_speed_mps + b * o.mean_source_speed_mps) / n;
      s.mean_curvature_deg = (a * s.mean_curvature_deg + b * o.mean_curvature_deg) / n;
      s.mean_abs_curvature_deg = (a * s.mean_abs_curvature_deg + b * o.mean_abs_curvature_deg) / n;
      s.cycles += o.cycles;
      s.clips.insert(s.clips.end(), o.clips.begin(), o.clips.end());
    }
    const int clip_index = static_cast<int>(rep.clips.size());
    for (ClipReport& cr : one.report.clips) rep.clips.push_back(std::move(cr));
    for (RejectedCycle& r : one.report.rejected) rep.rejected.push_back(std::move(r));
    for (std::size_t t = 0; t < one.trials.size(); ++t) {
      Trial trial;
      trial.group = it->second;
      trial.x.resize(static_cast<Eigen::Index>(training.kept_dofs.size()), one.trials[t].x.cols());
      for (std::size_t r = 0; r < training.kept_dofs.size(); ++r)
        trial.x.row(static_cast<Eigen::Index>(r)) = one.trials[t].x.row(training.kept_dofs[r]);
      out.data.trials.push_back(std::move(trial));
      out.data.origins.push_back({clip_index, one.origins[t].cycle});
    }
  }
  rep.kept_dofs = training.kept_dofs;
  rep.kept_names = training.kept_names;
  rep.dropped = training.dropped;
  rep.full_dof_count = training.full_dof_count;
  return out;
}

TrialSet select_group(const TrialSet& trials, int group) {
  TrialSet out;
  for (const Trial& t : trials)
    if (t.group == group) out.push_back(Trial{t.x, 0});
  return out;
}

std::vector<SweepCase> sweep_cases(const MocapDataset& training, const MocapDataset& held_out,
                                   const std::string& straight_style, const SweepOptions& options) {
  std::vector<std::string> held_styles;
  for (const StyleReport& s : held_out.report.styles) held_styles.push_back(s.name);
  int train_group = -1, held_group = -1;
  for (const StyleReport& s : training.report.styles)
    if (s.name == straight_style) train_group = s.group;
  for (const StyleReport& s : held_out.report.styles)
    if (s.name == straight_style) held_group = s.group;
  struct Job {
    std::string name;
    TrialSet train, held;
    bool unit = false;
    std::vector<std::string> held_names;
  };
  std::vector<Job> jobs;
  if (train_group >= 0) {
    const TrialSet train = select_group(training.trials, train_group);
    const TrialSet held = held_group >= 0 ? select_group(held_out.trials, held_group) : TrialSet{};
    const std::vector<std::string> names =
        held.empty() ? std::vector<std::string>{} : std::vector<std::string>{straight_style};
    for (bool unit : {false, true}) jobs.push_back({straight_style, train, held, unit, names});
  }
  for (bool unit : {false, true}) jobs.push_back({"all styles", training.trials, held_out.trials, unit, held_styles});

  // The most expensive cases (most trials x groups) first, so the threads finish together.
  std::vector<std::size_t> order(jobs.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = jobs.size() - 1 - k;
  std::vector<SweepCase> out(jobs.size());
  std::vector<std::exception_ptr> errors(jobs.size());
  std::atomic<std::size_t> next{0};
  auto work = [&] {
    for (std::size_t k; (k = next++) < order.size();) {
      const Job& j = jobs[order[k]];
      try {
        out[order[k]] = sweep_case(j.name, j.train, j.held, j.unit, options, j.held_names);
      } catch (...) {
        errors[order[k]] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  const int threads = std::max(1, std::min(options.threads, static_cast<int>(jobs.size())));
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
  return out;
}

}  // namespace crowdsynth::learn
