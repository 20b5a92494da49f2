// Learning report: VAF tables on synthetic anechoic mixtures (monotone where they must be, full-rank
// PCA exact, held-out close to training for data from the same generator), the JSON and markdown
// outputs, and held-out anechoic VAF on the real straight walks.
#include "report/learning_report.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "pipeline/learn_config.h"
#include "report/learning_report_plots.h"
#include "report/learning_report_write.h"
#include "support/test_data.h"
#include "learning/demixing/synthetic_mixture.h"

namespace crowdsynth::learn {
namespace {

// The first `train` trials of every group for training, the rest held out: the same ground truth,
// independent noise.
struct Split {
  TrialSet training, held_out;
};

Split split_synthetic(const test::SyntheticSpec& spec, int train) {
  const test::Synthetic s = test::make_synthetic(spec);
  Split out;
  std::vector<int> seen(static_cast<std::size_t>(spec.groups), 0);
  for (const Trial& t : s.trials) (seen[static_cast<std::size_t>(t.group)]++ < train ? out.training : out.held_out).push_back(t);
  return out;
}

SweepOptions fast_options(int max_sources) {
  // The model fit's 4 marginal restarts (anechoic.h: enough to find the planted solution in the
  // synthetic tests); the report's single restart stops in a local minimum here (VAF 0.986).
  SweepOptions o = default_sweep_options();
  o.max_sources = max_sources;
  o.anechoic.restarts = 4;
  o.anechoic.max_iterations = 200;
  return o;
}

const MethodSweep& method(const SweepCase& c, ReportMethod m) {
  for (const MethodSweep& s : c.methods)
    if (s.method == m) return s;
  throw std::runtime_error("method missing");
}

test::SyntheticSpec mixture_spec() {
  test::SyntheticSpec spec;
  spec.dofs = 12;
  spec.groups = 2;
  spec.trials_per_group = 6;
  spec.samples = 32;
  spec.sources = 3;
  spec.noise = 0.05;
  spec.seed = 7;
  return spec;
}

TEST(LearningReport, TablesAreMonotoneAndHeldOutMatchesTraining) {
  const Split data = split_synthetic(mixture_spec(), 3);
  for (bool unit : {false, true}) {
    SCOPED_TRACE(unit ? "unit variance" : "raw");
    const SweepCase c = sweep_case("synthetic", data.training, data.held_out, unit, fast_options(6), {"a", "b"});
    ASSERT_EQ(c.methods.size(), 3u);
    EXPECT_EQ(c.training_trials, 6);
    EXPECT_EQ(c.held_out_trials, 6);
    EXPECT_EQ(c.scale.size(), unit ? 12 : 0);
    const MethodSweep& pca = method(c, ReportMethod::pca);
    const MethodSweep& ica = method(c, ReportMethod::fastica);
    const MethodSweep& ane = method(c, ReportMethod::anechoic);
    ASSERT_EQ(pca.rows.size(), 6u);
    for (std::size_t k = 0; k < pca.rows.size(); ++k) {
      SCOPED_TRACE("n = " + std::to_string(k + 1));
      EXPECT_TRUE(pca.rows[k].error.empty()) << pca.rows[k].error;
      // Eckart-Young: PCA's training VAF cannot fall when a component is added.
      if (k > 0) {
        EXPECT_GE(pca.rows[k].training.pooled, pca.rows[k - 1].training.pooled - 1e-12);
        EXPECT_GE(pca.rows[k].training.means, pca.rows[k - 1].training.means - 1e-12);
      }
      // No model beats the scatter ceiling on pooled cycles.
      EXPECT_LE(pca.rows[k].training.pooled, c.training_ceiling + 1e-12);
      EXPECT_LE(ane.rows[k].training.pooled, c.training_ceiling + 1e-12);
      // FastICA spans PCA's subspace: the same training and held-out VAF.
      EXPECT_NEAR(ica.rows[k].training.pooled, pca.rows[k].training.pooled, 1e-9);
      EXPECT_NEAR(ica.rows[k].held_weights.pooled, pca.rows[k].held_weights.pooled, 1e-9);
      // Delays are refitted only for the anechoic model; refitting them never loses VAF.
      EXPECT_TRUE(std::isnan(pca.rows[k].held_delays.pooled));
      EXPECT_GE(ane.rows[k].held_delays.pooled, ane.rows[k].held_weights.pooled - 1e-9);
    }
    // The data are 3 anechoic sources: the anechoic n = 3 model explains nearly all but the noise
    // (measured: mean-cycle VAF 0.987 raw, 0.982 unit variance, with 4 restarts; the fitter's own
    // tests check recovery of the planted solution), and the same sources refitted to fresh cycles
    // of the same generator do as well (noise 0.05 on unit-scale mixtures: measured gap < 0.005).
    const SweepRow& a3 = ane.rows[2];
    EXPECT_GT(a3.training.means, 0.97);
    EXPECT_GT(a3.training.pooled, c.training_ceiling - 0.02);
    EXPECT_NEAR(a3.held_weights.pooled, a3.training.pooled, 0.02);
    EXPECT_NEAR(a3.held_weights.means, a3.training.means, 0.02);
    // ... and beats PCA with the same n (delays matter in these data).
    EXPECT_GT(a3.training.means, pca.rows[2].training.means + 0.05);
    EXPECT_EQ(c.claims.size(), 6u);
  }
}

TEST(LearningReport, FullRankPcaIsExact) {
  test::SyntheticSpec spec;
  spec.dofs = 4;
  spec.groups = 1;
  spec.trials_per_group = 3;
  spec.samples = 16;
  spec.sources = 3;
  spec.noise = 0.1;
  const test::Synthetic s = test::make_synthetic(spec);
  SweepOptions o = fast_options(5);
  const SweepCase c = sweep_case("rank", s.trials, {}, false, o);
  const MethodSweep& pca = method(c, ReportMethod::pca);
  // 4 DOFs in one style: 4 components reproduce the mean cycle exactly (VAF 1) and the pooled VAF
  // reaches the scatter ceiling; n = 5 exceeds the rank: a row with an error, not an exception.
  EXPECT_NEAR(pca.rows[3].training.means, 1.0, 1e-10);
  EXPECT_NEAR(pca.rows[3].training.pooled, c.training_ceiling, 1e-10);
  EXPECT_NEAR(method(c, ReportMethod::fastica).rows[3].training.means, 1.0, 1e-10);
  EXPECT_FALSE(pca.rows[4].error.empty());
  EXPECT_TRUE(std::isnan(pca.rows[4].training.pooled));
  EXPECT_FALSE(method(c, ReportMethod::fastica).rows[4].error.empty());
  EXPECT_TRUE(std::isnan(pca.rows[0].held_weights.pooled));  // no held-out cycles
  EXPECT_TRUE(c.claims.empty() || !std::isnan(c.claims[0].anechoic_3));
}

TEST(LearningReport, ScalingDividesByTrainingStd) {
  const Split data = split_synthetic(mixture_spec(), 3);
  const Eigen::VectorXd sd = dof_std(data.training);
  const TrialSet scaled = scale_dofs(data.training, sd);
  const Eigen::VectorXd unit = dof_std(scaled);
  for (Eigen::Index i = 0; i < unit.size(); ++i) EXPECT_NEAR(unit[i], 1.0, 1e-12);
  EXPECT_THROW(scale_dofs(data.training, Eigen::VectorXd::Ones(3)), std::invalid_argument);
  TrialSet wrong = data.held_out;
  wrong[0].x.conservativeResize(5, Eigen::NoChange);
  for (Trial& t : wrong) t.x.conservativeResize(5, Eigen::NoChange);
  EXPECT_THROW(sweep_case("x", data.training, wrong, false, fast_options(1)), std::invalid_argument);
}

LearningReport synthetic_report() {
  const Split data = split_synthetic(mixture_spec(), 3);
  LearningReport r;
  r.run.config = "synthetic";
  r.run.samples_per_cycle = 32;
  r.run.sources = 3;
  AnechoicOptions a;
  a.sources = 3;
  a.restarts = 1;
  a.max_iterations = 50;
  r.run.fit = fit_anechoic(data.training, a);
  for (int g = 0; g < 2; ++g) {
    StyleReport s;
    s.name = g ? "curved" : "straight";
    s.group = g;
    s.cycles = 3;
    s.clips = {"clip" + std::to_string(g) + ".bvh"};
    r.training.styles.push_back(s);
    r.held_out.styles.push_back(s);
  }
  for (int i = 0; i < 12; ++i) {
    r.training.kept_dofs.push_back(i);
    r.training.kept_names.push_back("dof_" + std::to_string(i));
  }
  r.training.dropped.push_back({12, "ltoes.rx", 1e-9, 0.0, "near-constant"});
  r.training.rejected.push_back({"clip0.bvh", 4, 100, 130, "duration 1.6 x the median"});
  ClipReport standing;
  standing.path = "standing.bvh";
  standing.no_cycle_reason = "no gait cycle detected (0 left heel strikes in 2.00 s)";
  r.training.clips.push_back(standing);
  // Only the tables' shape matters here: the lightest anechoic fit.
  r.options = default_sweep_options();
  r.options.anechoic.max_iterations = 10;
  r.options.anechoic.fine_iterations = 5;
  r.options.anechoic.max_runs = 1;
  r.cases.push_back(sweep_case("straight", select_group(data.training, 0), select_group(data.held_out, 0), false,
                               r.options, {"straight"}));
  r.cases.push_back(sweep_case("all styles", data.training, data.held_out, true, r.options, {"straight", "curved"}));
  return r;
}

TEST(LearningReport, JsonAndMarkdownHoldEveryTable) {
  const LearningReport r = synthetic_report();
  const std::filesystem::path dir = crowdsynth::test::scratch_dir("learning_report_outputs");
  const WrittenReport w = write_learning_report(r, dir);
  std::ifstream in(dir / "learning_report.json");
  ASSERT_TRUE(in);
  const nlohmann::json j = nlohmann::json::parse(in);  // throws (fails the test) if malformed
  ASSERT_TRUE(j.contains("run"));
  // The model fit's options as the run used them (AnechoicOptions defaults here).
  EXPECT_EQ(j["run"]["fit_options"],
            "starts: stagewise, 4 marginal, PCA; at most 4 runs of <= 300 coarse-band ALS iterations "
            "(reseat every 5), <= 100 full-band");
  EXPECT_EQ(j["data"]["kept_dofs"].size(), 12u);
  EXPECT_EQ(j["data"]["dropped_dofs"][0]["name"], "ltoes.rx");
  EXPECT_EQ(j["data"]["training"]["rejected"].size(), 1u);
  EXPECT_EQ(j["data"]["training"]["clips"].back()["no_cycle_reason"],
            "no gait cycle detected (0 left heel strikes in 2.00 s)");
  EXPECT_EQ(j["data"]["training"]["styles"].size(), 2u);
  ASSERT_EQ(j["cases"].size(), 2u);
  for (const auto& c : j["cases"]) {
    for (const char* m : {"anechoic", "pca", "fastica"}) {
      ASSERT_TRUE(c["methods"].contains(m)) << m;
      ASSERT_EQ(c["methods"][m].size(), 8u) << m;
      for (const auto& row : c["methods"][m]) {
        for (const char* k : {"training", "held_weights", "held_weights_delays"}) {
          ASSERT_TRUE(row.contains(k));
          EXPECT_TRUE(row[k].contains("pooled") && row[k].contains("means"));
        }
      }
      EXPECT_TRUE(c["methods"][m][2]["training"]["pooled"].is_number());
    }
    EXPECT_TRUE(c["methods"]["pca"][0]["held_weights_delays"]["pooled"].is_null());  // NaN -> null
    EXPECT_TRUE(c["training_ceiling"].is_number());
    EXPECT_EQ(c["claims"].size(), 6u);
    EXPECT_TRUE(c["claims"][0]["reached"].is_boolean());
  }
  EXPECT_EQ(j["cases"][1]["scale"].size(), 12u);
  EXPECT_EQ(j["model"]["sources"].size(), 3u);
  EXPECT_EQ(j["model"]["weights"].size(), 2u);

  std::ifstream mdin(dir / "learning_report.md");
  std::stringstream md;
  md << mdin.rdbuf();
  for (const char* s : {"## Run", "### Training styles", "### Rejected cycles", "ltoes.rx", "## Claim",
                        "### straight, raw", "### all styles, unit variance", "Mean cycles", "| ceiling |",
                        "- standing.bvh gives no cycle: no gait cycle detected (0 left heel strikes"})
    EXPECT_NE(md.str().find(s), std::string::npos) << s;
  if (gnuplot_available()) {
    EXPECT_TRUE(w.warnings.empty()) << w.warnings[0];
    for (const char* p : {"sources.png", "weights.png", "delays.png", "vaf_pooled_straight.png",
                          "vaf_means_all_styles.png"})
      EXPECT_GT(std::filesystem::file_size(dir / p), 1000u) << p;
  }
}

// Real data: the default config's straight walks (CMU 16_15, 16_16, 16_47 for training, 16_58
// held out). The anechoic n = 3 sources (fitted as in `crowdsynth learn`), weights refitted on the
// held-out cycles.
TEST(LearningReport, RealStraightWalkHeldOutVaf) {
  CROWDSYNTH_REQUIRE_MOCAP(mocap);
  const LearnConfig config =
      load_learn_config(crowdsynth::test::source_dir() / "learning/configs/default.json", mocap);
  MocapDatasetOptions dopt;
  dopt.cycles.samples = config.samples_per_cycle;
  const MocapDataset train = build_mocap_dataset(config.entries(false), dopt);
  const HeldOutDataset held = build_held_out_dataset(config.entries(true), dopt, train.report);
  ASSERT_FALSE(held.data.trials.empty());
  EXPECT_EQ(held.data.trials[0].x.rows(), train.trials[0].x.rows());
  int train_group = -1, held_group = -1;
  for (const StyleReport& s : train.report.styles)
    if (s.name == "straight") train_group = s.group;
  for (const StyleReport& s : held.data.report.styles)
    if (s.name == "straight") held_group = s.group;
  ASSERT_GE(train_group, 0);
  ASSERT_GE(held_group, 0);
  const TrialSet tr = select_group(train.trials, train_group);
  const TrialSet ho = select_group(held.data.trials, held_group);
  AnechoicOptions a;
  a.sources = 3;
  const AnechoicFit fit = fit_anechoic(tr, a);
  const VafPair held_vaf = model_vafs(refit_weights(fit.model, ho), ho);
  const VafPair held_delays = model_vafs(refit_weights_and_delays(fit.model, ho).model, ho);
  // Threshold 0.95, from the measurement: this fit gives 0.976 (the report's lighter sweep fit
  // 0.985), PCA with 3 components 0.928 and anechoic n = 1 0.82 (learning_report.md, straight,
  // raw). 0.95 fails if the sources stop generalising to the held-out walk, e.g. collapse to PCA
  // quality, while leaving room for fitter changes of ~0.02. Caveat: the held-out set is one
  // cycle (16_58), and refitting 4 numbers per DOF to one cycle is a weak test (ceiling 1).
  EXPECT_GT(held_vaf.pooled, 0.95);
  EXPECT_GE(held_delays.pooled, held_vaf.pooled - 1e-9);
  std::printf("straight held-out anechoic n=3: pooled %.4f (W), %.4f (W+tau); mean cycle %.4f (W), %.4f "
              "(W+tau); training %.4f; held-out ceiling %.4f\n",
              held_vaf.pooled, held_delays.pooled, held_vaf.means, held_delays.means, fit.training_vaf,
              1.0 - group_means(ho).within_sse / group_means(ho).sst);
}

}  // namespace
}  // namespace crowdsynth::learn
