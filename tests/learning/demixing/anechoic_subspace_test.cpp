// The subspace start (demixing/anechoic_subspace.h) on planted walks of four styles sharing 4
// sources (tests/learning/demixing/planted_walk.h), where the alternating starts end in local
// minima (docs/learner.md, "Planted solutions").
#include <gtest/gtest.h>

#include <stdexcept>

#include "demixing/anechoic_subspace.h"
#include "demixing/spectral_problem.h"
#include "learning/demixing/planted_walk.h"
#include "learning/demixing/synthetic_mixture.h"

namespace crowdsynth::learn {
namespace {

test::PlantedWalk four_styles(int sources, std::uint64_t seed) {
  test::PlantedWalkSpec spec;
  spec.sources = sources;
  spec.styles = 4;
  spec.seed = seed;
  return test::make_planted_walk(spec);
}

TEST(AnechoicSubspace, FindsEveryPlantedSourceWithItsDelaysAndPhase) {
  for (std::uint64_t seed : {1u, 3u}) {
    const test::PlantedWalk w = four_styles(4, seed);
    const SpectralProblem p = spectral_problem(group_means(w.trials), 8);
    const SubspaceStart start = start_subspace(p, 4, 64, 1);
    ASSERT_EQ(start.score.size(), 4u);
    // J = 1 at a true source of noise-free data (less the delay grid's and Newton's error).
    for (double s : start.score) EXPECT_GT(s, 0.9999) << "seed " << seed;
    const test::SourceMatch match =
        test::match_sources(to_mixture_model(p, start.state).sources, w.truth.sources);
    EXPECT_GT(match.min_correlation, 0.999) << "seed " << seed;
    // Delays and the global phases right too: the least-squares weights fit the data (a source
    // with a wrong phase, i.e. its Hilbert-rotated shape, does not).
    EXPECT_GT(1.0 - spectral_sse(p, start.state) / p.sst, 0.999) << "seed " << seed;
  }
}

TEST(AnechoicSubspace, IsDeterministic) {
  const test::PlantedWalk w = four_styles(3, 3);
  const SpectralProblem p = spectral_problem(group_means(w.trials), 8);
  const SubspaceStart a = start_subspace(p, 3, 8, 5);
  const SubspaceStart b = start_subspace(p, 3, 8, 5);
  EXPECT_EQ(a.state.s, b.state.s);
  EXPECT_EQ(a.state.tau, b.state.tau);
  EXPECT_EQ(a.state.w, b.state.w);
}

TEST(AnechoicSubspace, NeedsAsManyGroupsAsSources) {
  const test::PlantedWalk w = four_styles(4, 1);
  const SpectralProblem p = spectral_problem(group_means(w.trials), 8);
  EXPECT_THROW(start_subspace(p, 5, 16, 1), std::invalid_argument);
  EXPECT_THROW(start_subspace(p, 0, 16, 1), std::invalid_argument);
  EXPECT_THROW(start_subspace(p, 4, 0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth::learn
