#pragma once
// The learning report (docs/algorithms.md section 2, "Quality"): anechoic demixing vs PCA vs FastICA, VAF for
// n = 1..max_sources on training and held-out gait cycles, raw and unit-variance DOFs, straight
// walking alone and the multi-style stack; plus what went into the data set and how the learner
// ran. Computation here; markdown/JSON in learning_report_write.h, plots in
// learning_report_plots.h.
//
// Held-out VAF: a method's sources are frozen and the per-style weights and means are refitted to
// the held-out cycles (refit.h), with the delays frozen too (every method) or, for the anechoic
// model only, refitted as well (SweepRow::held_delays), so the numbers measure how well the
// learned temporal components generalise to cycles they were not fitted on.
#include <Eigen/Dense>
#include <limits>
#include <string>
#include <vector>

#include "demixing/anechoic.h"
#include "demixing/fastica.h"
#include "demixing/mixture_model.h"
#include "data/mocap_dataset.h"
#include "demixing/refit.h"
#include "data/trial_set.h"

namespace crowdsynth::learn {

enum class ReportMethod { anechoic, pca, fastica };

// "anechoic", "pca", "fastica".
const char* method_name(ReportMethod method);

inline constexpr double kNoValue = std::numeric_limits<double>::quiet_NaN();

// Two VAFs of one model on one trial set:
//   pooled: vaf.h over every cycle (capped by the cycle-to-cycle scatter, see SweepCase ceiling);
//   means:  the same sums over the per-style mean cycles, each weighted by its style's cycle
//           count (the weighting every learner's least-squares fit uses, trial_set.h), i.e. the
//           VAF of the mean cycles the paper fits.
struct VafPair {
  double pooled = kNoValue;
  double means = kNoValue;
};

// VafPair of a model on trials with the same DOF x T and groups. Throws as reconstruct
// (mixture_model.h).
VafPair model_vafs(const MixtureModel& model, const TrialSet& trials);

// One n of one method.
struct SweepRow {
  int n = 0;
  VafPair training;
  // Held-out, weights and means refitted, sources and delays frozen (refit_weights).
  VafPair held_weights;
  // Held-out, weights, means and delays refitted, sources frozen (refit_weights_and_delays);
  // anechoic only (kNoValue for PCA and FastICA, whose delays are zero by definition).
  VafPair held_delays;
  double seconds = 0.0;  // fit + refits
  std::string error;     // non-empty when this n could not be fitted (e.g. above the data's rank)
};

struct MethodSweep {
  ReportMethod method = ReportMethod::pca;
  std::vector<SweepRow> rows;  // n = 1 .. max_sources
};

// The seed's claim, "3 anechoic sources approximate walking as well as PCA with 6", on one measure.
struct ClaimCheck {
  std::string measure;  // e.g. "training pooled", "held-out mean cycles, weights + delays refit"
  double anechoic_3 = kNoValue;
  double pca_6 = kNoValue;
  bool reached = false;  // anechoic_3 >= pca_6
};

struct SweepCase {
  std::string data;  // "straight" or "all styles"
  bool unit_variance = false;
  int dofs = 0;
  int training_trials = 0;
  int training_groups = 0;
  int held_out_trials = 0;  // 0: no held-out cycles, held-out VAFs are kNoValue
  int held_out_groups = 0;
  std::vector<std::string> held_out_styles;  // the held-out groups' style names, in group order
  // 1 - within_sse / sst (trial_set.h GroupMeans): the best pooled VAF any model with one cycle
  // per style can reach (it reproduces each style's mean cycle exactly; the scatter remains).
  double training_ceiling = kNoValue;
  double held_out_ceiling = kNoValue;
  // Per DOF (training, in the case's scaling): the cycle-to-cycle scatter sum over trials of
  // |x_i - group mean_i|^2, the part of it due to a different cycle mean (posture offset: T x the
  // squared difference of the row means), and the DOF's share of the pooled SST. Sums give
  // GroupMeans::within_sse and sst.
  Eigen::VectorXd dof_within_sse;
  Eigen::VectorXd dof_offset_sse;
  Eigen::VectorXd dof_sst;
  // Unit variance: the divisor of every DOF (its training standard deviation; 1 for the DOFs
  // below kUnitVarianceFloor x the largest, listed in unscaled_dofs). Raw: empty.
  Eigen::VectorXd scale;
  std::vector<int> unscaled_dofs;
  std::vector<MethodSweep> methods;  // anechoic, pca, fastica
  std::vector<ClaimCheck> claims;
  double seconds = 0.0;
};

struct SweepOptions {
  int max_sources = 8;
  // sweep_cases runs the cases on this many threads (results do not depend on it).
  int threads = 2;
  // Used for every n (sources overwritten). default_sweep_options() lightens the model fit's.
  AnechoicOptions anechoic;
  RefitOptions refit;
  FastIcaOptions fastica;
};

// The sweep's anechoic options, lighter than the model fit's (AnechoicOptions defaults: starts
// stagewise, marginal 0, marginal 1, PCA, marginal 2, marginal 3, at most 4 of them run, each by
// at most 300 coarse-band ALS iterations with a delay reseat every 5th, then at most 100
// full-band iterations). The sweep's: restarts 1 and no stagewise start, so two starts, marginal 0
// then PCA (zero delays), both run (max_runs 2); at most 100 coarse-band ALS iterations each, no
// periodic delay reseating (reseat_every 0; the ALS still reseats when it stalls); the better one
// refined by at most 50 full-band iterations; one thread per fit (the cases run in parallel,
// SweepOptions::threads); none of the model fit's grow or random starts or delay multistarts,
// and the 4-harmonic coarse band minimum of learner 0.3 (docs/learner.md). Held-out delay refits run at most 30 alternations (RefitOptions: 200).
// FastICA keeps its defaults. Measured on the default config, 2 shared cores: learner 0.2 (the
// final start selection), the sweep's n = 8 anechoic fits + refits take 1.8-2.6 s (straight) and
// 7-9 s (all styles), the whole sweep 30 s; all-styles n = 3 training VAF 0.2906 with these options
// vs 0.2907 with the model fit's. Learner 0.1: the n = 8 fits took 20-35 s with the model fit's
// options, 3 s (straight) and 14 s (all styles) with these; n = 3 training VAF 0.8424 vs 0.8425
// (straight) and 0.2877 vs 0.2919 (all styles); 30 vs 200 refit alternations changed the held-out
// VAF by < 0.0003.
SweepOptions default_sweep_options();

// DOFs whose training standard deviation is below this fraction of the largest DOF's are not
// scaled to unit variance (divisor 1): dividing an (almost) constant channel by its ~0 spread
// would blow its held-out offset up to ~1e9 and ruin the least squares. Measured on the default
// config, straight walks alone: CMU's constant channels (toes, clavicles, hand twist) have std
// < 1e-4 of the largest (rradius.rx), the least active real channel (knee twist residue) ~1e-2.
inline constexpr double kUnitVarianceFloor = 1e-3;

// Per-DOF standard deviation over every sample of every trial (about the DOF's overall mean).
// Throws as validate_trials.
Eigen::VectorXd dof_std(const TrialSet& trials);

// Every trial's row i divided by scale[i] (rows with scale[i] <= 0 are left as they are).
// Throws std::invalid_argument on a size mismatch.
TrialSet scale_dofs(const TrialSet& trials, const Eigen::VectorXd& scale);

// Runs every method for n = 1..max_sources on `training` and refits on `held_out` (may be empty:
// no held-out VAFs). With unit_variance both sets are divided by dof_std(training) first (see
// kUnitVarianceFloor) and all VAFs are in that space. n above what a method accepts for these data gives a row with `error`
// set (not an exception). Throws std::invalid_argument for an invalid training set or held-out
// trials of another DOF x T.
SweepCase sweep_case(const std::string& name, const TrialSet& training, const TrialSet& held_out,
                     bool unit_variance, const SweepOptions& options = default_sweep_options(),
                     const std::vector<std::string>& held_out_styles = {});

// The held-out data set: each entry built on its own with no DOF dropped, then reduced to the
// training set's kept DOFs (training.kept_dofs, in that order), so held-out trials have exactly the
// training trials' rows. Groups are the held-out styles numbered in order of first appearance
// (report.styles names them). An entry without an accepted cycle is skipped and listed in
// `skipped` with the reason. Throws InputError for unreadable BVH files (mocap_dataset.h).
struct HeldOutDataset {
  MocapDataset data;  // data.report.kept_dofs/kept_names/dropped are the training set's
  std::vector<std::string> skipped;
};
HeldOutDataset build_held_out_dataset(const std::vector<MocapClipEntry>& entries,
                                      const MocapDatasetOptions& options,
                                      const MocapDatasetReport& training);

// Trials of one group, relabelled group 0 (empty when none).
TrialSet select_group(const TrialSet& trials, int group);

// The learner's run that the report describes (filled by the caller).
struct LearnerRun {
  std::string config;
  AnechoicOptions fit_options;  // of the model-file fit
  int samples_per_cycle = 0;
  int sources = 0;
  std::uint64_t seed = 1;
  AnechoicFit fit;  // the model-file fit
  double data_seconds = 0.0;
  double fit_seconds = 0.0;
};

struct LearningReport {
  LearnerRun run;
  MocapDatasetReport training;
  MocapDatasetReport held_out;
  std::vector<std::string> held_out_skipped;
  std::string straight_style;  // the style of the "straight" cases
  SweepOptions options;
  std::vector<SweepCase> cases;  // straight raw, straight unit variance, all raw, all unit variance
  double sweep_seconds = 0.0;
};

// The four sweep cases. The straight cases use the style named `straight_style` (training group
// and, when present, the held-out group of that name); when no such style exists they are left
// out. Throws as sweep_case.
std::vector<SweepCase> sweep_cases(const MocapDataset& training, const MocapDataset& held_out,
                                   const std::string& straight_style,
                                   const SweepOptions& options = default_sweep_options());

}  // namespace crowdsynth::learn
