// `crowdsynth learn --add-style` in-process: a style planted as a mixture of the shipped model's
// own sources (written as BVH, retargeted, cut into cycles) is recovered by the fit against the
// frozen sources, the model's own styles and maps stay as they were, and bad input is refused with
// the model unchanged.
#include "pipeline/add_style.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "base/input_error.h"
#include "demixing/seeded_random.h"
#include "io/model_file.h"
#include "learning/pipeline/planted_style_bvh.h"
#include "support/test_data.h"

namespace crowdsynth::learn {
namespace {

SynergyModel shipped_model() {
  return load_model(test::source_dir() / "assets" / "default_model.csm");
}

AddStyleRun run_for(const std::string& name, const std::filesystem::path& bvh) {
  AddStyleRun run;
  run.name = name;
  run.bvh = bvh;
  run.joint_maps = test::source_dir() / "learning" / "configs" / "joint_maps";
  run.model_name = "default_model.csm";
  return run;
}

// 0.7 veer_left + 0.3 rushed, each weight then scaled by 1 + U(-0.15, 0.15): a style the model
// does not hold, made of its own sources and delays.
testing::PlantedStyleWalk planted_walk(const SynergyModel& m) {
  const SynergyStyle& a = m.styles[size_t(m.find_style("veer_left"))];
  const SynergyStyle& b = m.styles[size_t(m.find_style("rushed"))];
  SeededRandom rng(7, 1);
  testing::PlantedStyleWalk w;
  for (size_t k = 0; k < a.weights.size(); ++k)
    w.weights.push_back(
        float((0.7 * a.weights[k] + 0.3 * b.weights[k]) * (0.85 + 0.3 * rng.uniform())));
  for (size_t k = 0; k < a.means.size(); ++k)
    w.means.push_back(0.7f * a.means[k] + 0.3f * b.means[k]);
  return w;
}

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const std::filesystem::path p = test::scratch_dir("add_style_" + name) / (name + ".bvh");
  std::ofstream(p) << text;
  return p;
}

TEST(AddStyle, PlantedStyleOfTheModelsSourcesIsRecovered) {
  const SynergyModel base = shipped_model();
  const testing::PlantedStyleWalk w = planted_walk(base);
  const std::filesystem::path bvh = write_file("planted", testing::planted_style_bvh(base, w));
  SynergyModel m = base;
  const AddedStyle a = add_style(m, run_for("planted", bvh));
  EXPECT_EQ(a.map, "cmu16_retargeted");
  EXPECT_TRUE(a.map_detected);
  EXPECT_GE(a.cycles, 7);
  EXPECT_GE(a.fit.vaf, 0.999);
  ASSERT_EQ(m.styles.size(), base.styles.size() + 1);
  const SynergyStyle& s = m.styles.back();
  EXPECT_EQ(s.name, "planted");
  // The fitted weights are the planted ones (the shift absorbs where the heel strike fell).
  double err = 0.0, norm = 0.0;
  for (size_t k = 0; k < w.weights.size(); ++k) {
    err += std::pow(double(s.weights[k]) - w.weights[k], 2);
    norm += std::pow(double(w.weights[k]), 2);
  }
  EXPECT_LT(std::sqrt(err / norm), 0.02) << "relative weight error";
  EXPECT_NEAR(s.cycle_duration, w.cycle_s, 0.01);
  EXPECT_NEAR(s.speed, w.speed_mps, 0.05);
  // Everything else is the model's, bit for bit: its styles, sources, delays and baked maps.
  for (size_t k = 0; k < base.styles.size(); ++k) {
    EXPECT_EQ(m.styles[k].weights, base.styles[k].weights);
    EXPECT_EQ(m.styles[k].means, base.styles[k].means);
  }
  EXPECT_EQ(m.source_samples, base.source_samples);
  EXPECT_EQ(m.delays, base.delays);
  EXPECT_EQ(m.lut.data, base.lut.data);
  // The written model reads back with the style.
  const std::filesystem::path out = bvh.parent_path() / "with_planted.csm";
  save_model(out, m);
  EXPECT_GE(load_model(out).find_style("planted"), 0);
}

// Each refusal names what is wrong and leaves the model as it was.
void expect_refused(const AddStyleRun& run, const std::string& text) {
  const SynergyModel base = shipped_model();
  SynergyModel m = base;
  try {
    add_style(m, run);
    ADD_FAILURE() << "accepted " << run.name << "=" << run.bvh;
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
  EXPECT_EQ(m.styles.size(), base.styles.size());
}

TEST(AddStyle, BadInputIsRefusedAndTheModelUnchanged) {
  const std::filesystem::path bad = test::source_dir() / "tests" / "bad_inputs" / "learn";
  const std::filesystem::path walk = bad / "walk_in_place.bvh";
  expect_refused(run_for("angry", walk), "already has a style 'angry'");
  expect_refused(run_for("a,b", walk), "style name 'a,b' may only contain");
  expect_refused(run_for("x", bad / "no_such.bvh"), "no_such.bvh");
  expect_refused(run_for("x", bad / "not_a_bvh.bvh"), "not_a_bvh.bvh:");
  expect_refused(run_for("x", bad / "legs_only.bvh"), "unknown skeleton");
  expect_refused(run_for("x", bad / "standing.bvh"), "no usable gait cycle");
  expect_refused(run_for("x", walk), "no usable gait cycle");
  AddStyleRun map = run_for("x", walk);
  map.joint_map = "no_such_map";
  expect_refused(map, "--joint-map: joint map");
}

}  // namespace
}  // namespace crowdsynth::learn
