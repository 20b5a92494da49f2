// BodySeparation (crowd/body_separation.h): checked against an all-pairs count of overlaps, on
// single contacts with a known answer, dense random piles, obstacles and degenerate inputs.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "crowd/body_separation.h"

namespace crowdsynth {
namespace {

// The largest overlap r_i + r_j - |p_i - p_j| over all pairs (all-pairs, independent of the grid).
float worst_overlap(const std::vector<glm::vec2>& p, const std::vector<float>& r) {
  float worst = -1e30f;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) worst = std::max(worst, r[i] + r[j] - glm::distance(p[i], p[j]));
  return worst;
}

TEST(BodySeparation, ATouchingPairIsLeftAloneAndAnOverlapSplitsEvenly) {
  BodySeparation sep;
  std::vector<float> r = {0.25f, 0.25f};
  std::vector<glm::vec2> apart = {{0.0f, 0.0f}, {0.6f, 0.0f}};
  const std::vector<glm::vec2> before = apart;
  const SeparationStats none = sep.separate(apart, r);
  EXPECT_EQ(apart, before);
  EXPECT_EQ(none.iterations, 0);
  EXPECT_EQ(none.moved, 0);

  // 0.2 m overlap along a diagonal: each moves 0.1 m (+ half the tolerance) away from the other.
  const glm::vec2 u = glm::normalize(glm::vec2(1.0f, 2.0f));
  std::vector<glm::vec2> p = {glm::vec2(3.0f, -1.0f), glm::vec2(3.0f, -1.0f) + 0.3f * u};
  const SeparationStats st = sep.separate(p, r);
  EXPECT_NEAR(st.max_overlap, 0.2f, 1e-5f);
  EXPECT_EQ(st.moved, 2);
  EXPECT_EQ(st.residual, 0.0f);
  const float shift = 0.1f + 0.5f * sep.params().tolerance;
  EXPECT_NEAR(glm::distance(p[0], glm::vec2(3.0f, -1.0f) - shift * u), 0.0f, 1e-5f);
  EXPECT_NEAR(glm::distance(p[1], glm::vec2(3.0f, -1.0f) + (0.3f + shift) * u), 0.0f, 1e-5f);
  EXPECT_GE(glm::distance(p[0], p[1]), 0.5f);
}

// Random piles of mixed sizes dropped with no regard for each other, the discs covering 30, 45
// and 55 % of the ground (0.55 with radius 0.3 m is ~2 people per m^2, a crush; a walking crowd
// of the scenes has under 0.3, and a step starts from separated bodies): afterwards no pair
// overlaps, by an all-pairs check.
TEST(BodySeparation, DenseRandomPilesEndWithNoOverlap) {
  BodySeparation sep;
  for (const float cover : {0.3f, 0.45f, 0.55f}) {
    const uint64_t seed = uint64_t(cover * 100.0f);
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const int n = 300;
    const float mean_area = 3.14159265f * (0.275f * 0.275f + 0.15f * 0.15f / 12.0f);
    const float side = std::sqrt(float(n) * mean_area / cover);
    std::vector<glm::vec2> p;
    std::vector<float> r;
    for (int i = 0; i < n; ++i) {
      p.push_back(side * glm::vec2(unit(rng), unit(rng)));
      r.push_back(0.2f + 0.15f * unit(rng));
    }
    ASSERT_GT(worst_overlap(p, r), 0.2f);
    const SeparationStats st = sep.separate(p, r);
    EXPECT_LE(worst_overlap(p, r), 0.0f) << "seed " << seed << ", " << st.iterations << " iterations";
    EXPECT_EQ(st.residual, 0.0f);
    EXPECT_LE(st.iterations, sep.params().max_iterations);
    std::printf("cover %.2f: %d iterations, largest overlap %.3f m\n", cover, st.iterations, st.max_overlap);
  }
}

// A candidate margin far smaller than the pushes: the characters of a dense pile move more than
// half the margin in the first iterations, so the candidate pairs must be found again and again
// within one call (rounds). The call ends only with no overlap left among all pairs, however many
// rounds that takes, within the iteration budget.
TEST(BodySeparation, ManyCandidateRoundsStillEndWithNoOverlap) {
  SeparationParams params;
  params.margin = 0.01f;
  BodySeparation sep(params);
  int most_rounds = 0;
  for (const float cover : {0.3f, 0.45f}) {
    std::mt19937_64 rng(uint64_t(cover * 1000.0f));
    std::uniform_real_distribution<float> unit(0.0f, 1.0f);
    const int n = 300;
    const float side = std::sqrt(float(n) * 3.14159265f * 0.25f * 0.25f / cover);
    std::vector<glm::vec2> p;
    std::vector<float> r(size_t(n), 0.25f);
    for (int i = 0; i < n; ++i) p.push_back(side * glm::vec2(unit(rng), unit(rng)));
    const SeparationStats st = sep.separate(p, r);
    std::printf("margin 0.01 m, cover %.2f: %d candidate rounds, %d iterations\n", cover, st.rebuilds, st.iterations);
    most_rounds = std::max(most_rounds, st.rebuilds);
    EXPECT_LE(worst_overlap(p, r), 0.0f) << "cover " << cover << ", " << st.rebuilds << " rounds";
    EXPECT_EQ(st.residual, 0.0f);
  }
  EXPECT_GT(most_rounds, 4);  // more rounds than one call once allowed (4), which left overlaps
}

// A block pressed together: a 40 x 40 lattice of 0.295 m bodies at 0.56, 0.55 and 0.54 m spacing
// (every neighbour overlapping by 3 to 5 cm, the pile too wide for pushes from its edge to reach
// its middle). The averaged Jacobi step stalls there (pushes from opposite sides cancel): alone it still
// overlaps after 2,000 iterations. The Gauss-Seidel sweeps that follow jacobi_iterations separate it
// within the default budget, by an all-pairs check.
TEST(BodySeparation, ACompressedBlockSeparatesWhereJacobiStalls) {
  const auto block = [](float spacing) {
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<float> jitter(-0.01f, 0.01f);
    std::vector<glm::vec2> p;
    for (int i = 0; i < 40; ++i)
      for (int j = 0; j < 40; ++j) p.push_back({float(i) * spacing + jitter(rng), float(j) * spacing + jitter(rng)});
    return p;
  };
  const std::vector<float> r(1600, 0.295f);
  for (const float spacing : {0.56f, 0.55f, 0.54f}) {
    SeparationParams jacobi_only;
    jacobi_only.jacobi_iterations = jacobi_only.max_iterations;
    std::vector<glm::vec2> stalled = block(spacing);
    const SeparationStats js = BodySeparation(jacobi_only).separate(stalled, r);
    EXPECT_GT(worst_overlap(stalled, r), 0.0003f) << "spacing " << spacing;
    EXPECT_GT(js.residual, 0.0f);

    std::vector<glm::vec2> p = block(spacing);
    BodySeparation sep;
    const SeparationStats st = sep.separate(p, r);
    std::printf("spacing %.2f: Jacobi alone %d iterations, overlap left %.4f m; with sweeps %d iterations, %d rounds\n",
                spacing, js.iterations, js.residual, st.iterations, st.rebuilds);
    EXPECT_LE(worst_overlap(p, r), 0.0f) << "spacing " << spacing << ", " << st.iterations << " iterations";
    EXPECT_EQ(st.residual, 0.0f);
    EXPECT_GT(st.iterations, sep.params().jacobi_iterations);  // the sweeps were needed
  }
}

TEST(BodySeparation, ObstaclesPushCharactersOutAndAreNotMoved) {
  BodySeparation sep;
  sep.set_obstacles({CircleObstacle{{0.0f, 0.0f}, 1.0f}}, {SegmentObstacle{{5.0f, -2.0f}, {5.0f, 2.0f}}});
  std::vector<glm::vec2> p = {{0.8f, 0.0f}, {4.9f, 0.5f}, {5.2f, -2.1f}, {0.0f, 0.0f}};
  std::vector<float> r(p.size(), 0.3f);
  sep.separate(p, r);
  EXPECT_GE(glm::length(p[0]), 1.3f - 1e-5f);
  EXPECT_NEAR(p[0].y, 0.0f, 1e-6f);  // straight out along the radius
  EXPECT_LE(p[1].x, 4.7f + 1e-5f);    // off the wall, on its own side
  EXPECT_NEAR(p[1].y, 0.5f, 1e-6f);
  // Past the wall's end: pushed away from the end point.
  EXPECT_GE(glm::distance(p[2], glm::vec2(5.0f, -2.0f)), 0.3f - 1e-5f);
  // Exactly on the circle's centre: out along a fixed direction, deterministically.
  EXPECT_GE(glm::length(p[3]), 1.3f - 1e-5f);
}

// Same input, same bits; non-finite positions are left alone and do not spoil the others.
TEST(BodySeparation, DeterministicAndNonFiniteSafe) {
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<float> unit(0.0f, 1.0f);
  std::vector<glm::vec2> p;
  for (int i = 0; i < 200; ++i) p.push_back(14.0f * glm::vec2(unit(rng), unit(rng)));
  p[7] = glm::vec2(std::nanf(""), 1.0f);
  std::vector<float> r(p.size(), 0.3f);
  std::vector<glm::vec2> a = p, b = p;
  BodySeparation s1, s2;
  s1.separate(a, r);
  s2.separate(b, r);
  for (size_t i = 0; i < p.size(); ++i) {
    if (i == 7) {
      EXPECT_TRUE(std::isnan(a[i].x));
      continue;
    }
    EXPECT_EQ(a[i], b[i]);
  }
  a.erase(a.begin() + 7);
  r.erase(r.begin() + 7);
  EXPECT_LE(worst_overlap(a, r), 0.0f);
}

// The candidate list is kept over calls while nobody has moved half the margin: a dense lattice
// walking in random directions (2 cm a call, the step of a 1.2 m/s walker at 60 Hz) never
// overlaps after a call, by the all-pairs check, although the list is built at only some of the
// calls; a crowd put down elsewhere builds it again.
TEST(BodySeparation, KeptCandidateListsStillSeparateAWalkingCrowd) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const int side = 20;
  std::vector<glm::vec2> p, v;
  for (int i = 0; i < side * side; ++i) {
    p.emplace_back(float(i % side) + 0.3f * u(rng), float(i / side) + 0.3f * u(rng));
    const float h = 6.2831853f * u(rng);
    v.emplace_back(0.02f * std::sin(h), 0.02f * std::cos(h));
  }
  const std::vector<float> r(p.size(), 0.295f);
  BodySeparation sep;
  int rebuilds = 0;
  const int calls = 120;
  for (int k = 0; k < calls; ++k) {
    for (size_t i = 0; i < p.size(); ++i) p[i] += v[i];
    const SeparationStats st = sep.separate(p, r);
    rebuilds += st.rebuilds;
    ASSERT_LE(worst_overlap(p, r), 1e-5f) << "call " << k;
  }
  std::printf("%d candidate lists in %d calls\n", rebuilds, calls);
  EXPECT_LT(rebuilds, calls / 2);
  EXPECT_GT(rebuilds, 1);
  for (glm::vec2& q : p) q = glm::vec2(q.y, q.x) * 0.8f;  // elsewhere, and squeezed together
  const SeparationStats moved = sep.separate(p, r);
  EXPECT_GE(moved.rebuilds, 1);
  EXPECT_LE(worst_overlap(p, r), 1e-5f);
}

TEST(BodySeparation, RefusesBadParametersAndSizes) {
  EXPECT_THROW(BodySeparation(SeparationParams{0.0f, 0.05f, 10}), std::invalid_argument);
  EXPECT_THROW(BodySeparation(SeparationParams{0.001f, -1.0f, 10}), std::invalid_argument);
  EXPECT_THROW(BodySeparation(SeparationParams{0.001f, 0.05f, 0}), std::invalid_argument);
  EXPECT_THROW(BodySeparation(SeparationParams{0.001f, 0.05f, 10, 0}), std::invalid_argument);
  BodySeparation sep;
  std::vector<glm::vec2> p(3);
  std::vector<float> r(2, 0.3f);
  EXPECT_THROW(sep.separate(p, r), std::invalid_argument);
}

}  // namespace
}  // namespace crowdsynth
