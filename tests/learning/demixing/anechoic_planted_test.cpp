// The anechoic global search on planted mixtures of the real problem's size
// (tests/learning/demixing/planted_walk.h: 58 DOFs, 32 moving, walking-like spectra, integer and
// fractional delays). The planted solution (VAF >= 0.9995, every source correlating >= 0.99 with
// its true one up to order, sign, scale and shift) is found, with the whitened coarse search
// (anechoic.h: AnechoicOptions::whiten), in 9 of seeds 1-10 with one style and 10 of 10 with
// four styles sharing the sources; without whitening in 0 and 3 of 10 (docs/learner.md,
// "Planted solutions").
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

#include "demixing/anechoic.h"
#include "learning/demixing/planted_walk.h"
#include "learning/demixing/synthetic_mixture.h"

namespace crowdsynth::learn {
namespace {

struct PlantedCase {
  int sources;
  int styles;
  int seeds;
};

// The sanitizer build runs 2 seeds a case (tests/CMakeLists.txt sets CROWDSYNTH_PLANTED_SEEDS:
// a fit takes ~10x longer there).
int seed_count(int release_seeds) {
  if (const char* env = std::getenv("CROWDSYNTH_PLANTED_SEEDS"); env && *env)
    return std::min(release_seeds, std::atoi(env));
  return release_seeds;
}

// The VAF every fit must reach: `release` (what the GCC Release build reaches), or
// CROWDSYNTH_PLANTED_MIN_VAF where tests/CMakeLists.txt sets it: the clang sanitizer build rounds
// differently and lands in other local minima (measured: 0.9931 on seed 2 of four styles, which
// the Release build fits to 0.999998), and checks memory and undefined behaviour there.
double min_vaf(double release) {
  if (const char* env = std::getenv("CROWDSYNTH_PLANTED_MIN_VAF"); env && *env) return std::atof(env);
  return release;
}

// Fits every seed; returns how many found the planted solution. Every fit must reach `min_vaf`.
int planted_found(const PlantedCase& c, double min_vaf) {
  const int seeds = seed_count(c.seeds);
  int found = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    test::PlantedWalkSpec spec;
    spec.sources = c.sources;
    spec.styles = c.styles;
    spec.seed = static_cast<std::uint64_t>(seed);
    const test::PlantedWalk w = test::make_planted_walk(spec);
    AnechoicOptions o;
    o.sources = c.sources;
    const AnechoicFit fit = fit_anechoic(w.trials, o);
    const test::SourceMatch match = test::match_sources(fit.model.sources, w.truth.sources);
    const bool ok = fit.training_vaf >= 0.9995 && match.min_correlation >= 0.99;
    found += ok ? 1 : 0;
    std::printf(
        "  n=%d styles=%d seed %d: VAF %.6f (coarse band %.6f), min source correlation %.4f, "
        "best start %s%s\n",
        c.sources, c.styles, seed, fit.training_vaf, fit.coarse_vaf, match.min_correlation,
        fit.start_kind[static_cast<std::size_t>(fit.best_start)].c_str(), ok ? ", planted" : "");
    EXPECT_GE(fit.training_vaf, min_vaf) << "seed " << seed;
  }
  return found;
}

TEST(AnechoicPlanted, OneStyleFindsThePlantedSolutionInNineOfTenSeeds) {
  // Measured: seeds 1-8 and 10 planted (VAF 1.000000), seed 9 at 0.997154 (min correlation 0.92).
  const int found = planted_found({3, 1, 10}, min_vaf(0.997));
  if (seed_count(10) >= 10) {
    EXPECT_GE(found, 9);
  }
}

TEST(AnechoicPlanted, FourStylesSharingSourcesFindThePlantedSolutionInEverySeed) {
  // Measured: seeds 1-10 planted (VAF 1.000000); without whitening 3 of 10.
  const int seeds = seed_count(6);
  const int found = planted_found({3, 4, 6}, min_vaf(0.9995));
  if (seeds >= 6) {
    EXPECT_EQ(found, seeds);
  }
}

}  // namespace
}  // namespace crowdsynth::learn
