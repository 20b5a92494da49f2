// BVH round trip of a planted walk: the shipped model's 3 sources and delays mixed with its
// "straight" weights (exactly x_i(t) = m_i + sum_j w_ij s_j(t - tau_ij) on the CMU-16 hierarchy),
// written as BVH, learned by the whole `crowdsynth learn --config` run (learn_pipeline.h) with a
// one-style config, and the learned model's VAF at n = 3 read back from the model file.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "io/model_file.h"
#include "learning/pipeline/planted_style_bvh.h"
#include "pipeline/learn_pipeline.h"
#include "primitives/style_fit.h"
#include "support/test_data.h"

namespace crowdsynth::learn {
namespace {

TEST(BvhRoundTrip, PlantedThreeSourceWalkIsLearnedBack) {
  const SynergyModel truth = load_model(test::source_dir() / "assets" / "default_model.csm");
  ASSERT_EQ(truth.sources, 3u);
  const SynergyStyle& straight = truth.styles[size_t(truth.find_style("straight"))];
  testing::PlantedStyleWalk w;
  w.weights = straight.weights;
  w.means = straight.means;
  w.duration_s = 10.0;
  const std::filesystem::path dir = test::scratch_dir("bvh_round_trip");
  std::ofstream(dir / "planted.bvh") << testing::planted_style_bvh(truth, w);
  const std::filesystem::path map =
      test::source_dir() / "learning" / "configs" / "joint_maps" / "cmu16_retargeted.json";
  nlohmann::json config = {
      {"samples_per_cycle", 64},
      {"sources", 3},
      {"styles",
       {{{"name", "planted"}, {"clips", {{{"file", "planted.bvh"}, {"map", map.string()}}}}}}}};
  std::ofstream(dir / "planted.json") << config.dump(1);

  LearnRun run;
  run.config = dir / "planted.json";
  run.mocap = dir;
  run.out = dir / "planted.csm";
  run_learn_pipeline(run);
  const SynergyModel learned = load_model(run.out);
  const double vaf =
      nlohmann::json::parse(learned.provenance_json).at("training_vaf").get<double>();
  std::printf("learned VAF at n = 3: %.6f\n", vaf);
  EXPECT_GE(vaf, 0.999);
}

}  // namespace
}  // namespace crowdsynth::learn
