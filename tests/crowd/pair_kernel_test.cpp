// The navigation pair kernels (crowd/pair_kernel.h): the four- and eight-lane back ends give the
// same bits, also where survivors overflow the kernel's block buffers (dense crowds, and a crowd
// where one character alone has more survivors than a buffer holds), and both agree with the
// all-pairs definition there; a query radius of many cells is served by enlarging the grid cell;
// the kernels' row search gives exactly SpatialGrid::for_each_row_in_disc's rows; their sin/cos
// is within 2e-7 of std::sin/std::cos and the same on both back ends.
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "crowd/navigation.h"
#include "navigation_reference.h"

namespace crowdsynth {
namespace {

struct Crowd {
  std::vector<glm::vec2> p, v;
  std::vector<float> phi, goal;
};

// n characters uniformly in a side x side square, random headings, speeds 0.5-1.5 m/s.
Crowd random_crowd(int n, float side, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Crowd c;
  for (int i = 0; i < n; ++i) {
    const float px = side * u(rng),
                pz = side * u(rng);  // sequenced: the same inputs with any compiler
    c.p.push_back(glm::vec2(px, pz));
    c.phi.push_back(6.2831853f * u(rng) - 3.14159265f);
    const float speed = 0.5f + u(rng);
    c.v.push_back(speed * glm::vec2(std::sin(c.phi.back()), std::cos(c.phi.back())));
    c.goal.push_back(6.2831853f * u(rng) - 3.14159265f);
  }
  return c;
}

bool same_bits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

// Mean number of others within radius (the kernel buffers 512 survivors per stage and block of
// 32 characters).
double neighbours_within(const Crowd& c, float radius) {
  NavigationSystem nav(NavigationParams{});
  return double(nav.count_neighbours(c.p, radius)) / double(c.p.size());
}

TEST(PairKernel, BackEndsGiveTheSameBits) {
  if (!nav::pair_back_end_supported(nav::PairBackEnd::Lanes8))
    GTEST_SKIP() << "this CPU has no AVX2: the eight-lane back end cannot run here";
  NavigationParams no_ramp;
  no_ramp.predict_ramp = 0.0f;
  NavigationParams staggered;
  staggered.predict_every = 3;
  NavigationParams no_avoid_slow;
  no_avoid_slow.slow_distance = 0.0f;
  struct Case {
    const char* name;
    Crowd crowd;
    NavigationParams params;
    NavigationTerms terms;
  };
  NavigationTerms no_avoid;
  no_avoid.avoid = false;
  const Crowd street = random_crowd(2000, 70.0f, 11), packed = random_crowd(1500, 12.0f, 12),
              crammed = random_crowd(1500, 6.5f, 13);
  // The packed crowd fills the avoidance buffer (512) within a few characters of each block;
  // in the crammed one a single character has more avoidance survivors than the buffer holds.
  ASSERT_GT(neighbours_within(packed, 2.7f), 150.0);
  ASSERT_GT(neighbours_within(crammed, 2.7f), 512.0);
  const std::vector<Case> cases = {
      {"street", street, NavigationParams{}, {}},
      {"street, no ramp", street, no_ramp, {}},
      {"street, staggered", street, staggered, {}},
      {"packed", packed, NavigationParams{}, {}},
      {"packed, no ramp", packed, no_ramp, {}},
      {"packed, no avoidance term", packed, no_avoid_slow, no_avoid},
      {"crammed", crammed, NavigationParams{}, {}},
  };
  for (const Case& c : cases) {
    NavigationSystem four(c.params, 2), eight(c.params, 2);
    four.set_pair_back_end(nav::PairBackEnd::Lanes4);
    eight.set_pair_back_end(nav::PairBackEnd::Lanes8);
    Crowd w = c.crowd;
    for (int step = 0; step < 4; ++step) {  // a few steps: the staggered predictive sums are reused
      std::vector<float> r4(w.p.size()), r8(w.p.size()), s4(w.p.size()), s8(w.p.size());
      four.heading_rates({w.p, w.phi, w.v, w.goal, {}}, r4, c.terms, s4);
      eight.heading_rates({w.p, w.phi, w.v, w.goal, {}}, r8, c.terms, s8);
      ASSERT_TRUE(same_bits(r4, r8)) << c.name << ", step " << step << ": heading rates differ";
      ASSERT_TRUE(same_bits(s4, s8)) << c.name << ", step " << step << ": speed factors differ";
      int turning = 0;
      for (float r : r4) turning += std::fabs(r) > 1e-3f;
      EXPECT_GT(turning, int(w.p.size()) / 2) << c.name;
      for (size_t i = 0; i < w.p.size(); ++i) {
        w.phi[i] += r4[i] / 30.0f;
        w.v[i] = glm::length(w.v[i]) * glm::vec2(std::sin(w.phi[i]), std::cos(w.phi[i]));
        w.p[i] += w.v[i] / 30.0f;
      }
    }
  }
}

// Max |rate - reference| with every supported back end (small pair gains, so that the sums of
// hundreds of terms do not saturate at max_turn_rate), and how many rates the pair terms move.
void expect_matches_reference(const Crowd& c, const NavigationParams& params, float tolerance) {
  std::vector<float> ref_speed;
  const std::vector<float> ref = test::reference_rates(params, c.p, c.phi, c.v, c.goal, ref_speed);
  int moved = 0;
  for (size_t i = 0; i < c.p.size(); ++i)
    moved += std::fabs(ref[i] - params.goal_gain * std::sin(c.goal[i] - c.phi[i])) > 0.02f;
  EXPECT_GT(moved, int(c.p.size()) / 2) << "the pair terms should matter for most characters";
  for (nav::PairBackEnd b : {nav::PairBackEnd::Lanes4, nav::PairBackEnd::Lanes8}) {
    if (!nav::pair_back_end_supported(b)) continue;
    NavigationSystem nav(params, 2);
    nav.set_pair_back_end(b);
    std::vector<float> rate(c.p.size()), speed(c.p.size());
    nav.heading_rates({c.p, c.phi, c.v, c.goal, {}}, rate, {}, speed);
    float worst = 0.0f, worst_speed = 0.0f;
    for (size_t i = 0; i < c.p.size(); ++i) {
      worst = std::max(worst, std::fabs(rate[i] - ref[i]));
      worst_speed = std::max(worst_speed, std::fabs(speed[i] - ref_speed[i]));
    }
    EXPECT_LT(worst, tolerance) << nav::pair_back_end_name(b);
    EXPECT_LT(worst_speed, 1e-5f) << nav::pair_back_end_name(b);
  }
}

TEST(PairKernel, OverflowingSurvivorBuffersMatchTheAllPairsDefinition) {
  const Crowd packed = random_crowd(1200, 11.0f, 21);
  ASSERT_GT(neighbours_within(packed, 2.7f), 150.0);
  NavigationParams p;
  p.avoid_gain = 0.02f;
  p.predict_gain = 0.02f;
  // fast_atan2 (1e-5 rad) on ~200 avoidance and ~500 predictive terms, times the gains.
  expect_matches_reference(packed, p, 1e-4f);
  NavigationParams a = p, b = p;  // each pair term alone, too
  a.predict_gain = 0.0f;
  b.avoid_gain = 0.0f;
  expect_matches_reference(packed, a, 1e-4f);
  expect_matches_reference(packed, b, 1e-4f);
  // One character's survivors alone overflow a buffer: ~550 avoidance terms at gain 0.005.
  const Crowd crammed = random_crowd(1500, 6.5f, 22);
  ASSERT_GT(neighbours_within(crammed, 2.7f), 512.0);
  NavigationParams q = p;
  q.avoid_gain = 0.005f;
  q.predict_gain = 0.005f;
  expect_matches_reference(crammed, q, 1e-4f);
}

// The rows SpatialGrid::for_each_row_in_disc hands out for a query.
std::vector<nav::RowRange> grid_rows(const SpatialGrid& grid, glm::vec2 p, float radius) {
  std::vector<nav::RowRange> rows;
  grid.for_each_row_in_disc(p, radius, [&](int32_t b, int32_t e) { rows.push_back({b, e}); });
  return rows;
}

TEST(PairKernel, RowSearchGivesTheGridsRows) {
  // Queries inside, on the edges of and outside a crowd's grid, of radii from a fraction of a
  // cell to 30 cells, centred on cell corners too (where rounding decides).
  std::mt19937 rng(41);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<glm::vec2> points;
  for (int i = 0; i < 3000; ++i) points.push_back({-20.0f + 75.0f * u(rng), 5.0f + 48.0f * u(rng)});
  SpatialGrid grid(2.0f);
  grid.build(points);
  const nav::GridLayout layout{grid.cell_starts().data(), grid.columns(), grid.rows(), grid.origin().x,
                               grid.origin().y, grid.inverse_cell_size()};
  int queries = 0, rows_seen = 0, empty = 0;
  for (nav::PairBackEnd b : {nav::PairBackEnd::Lanes4, nav::PairBackEnd::Lanes8}) {
    if (!nav::pair_back_end_supported(b)) continue;
    const nav::DiscRows search = nav::pair_lanes(b).rows;
    for (int k = 0; k < 4000; ++k) {
      glm::vec2 p(-40.0f + 115.0f * u(rng), -15.0f + 88.0f * u(rng));
      if (k % 4 == 0) p = grid.origin() + 2.0f * glm::floor((p - grid.origin()) / 2.0f);  // a corner
      const float radius = k % 5 == 0 ? 59.9f * u(rng) : 0.3f + 8.0f * u(rng);
      const std::vector<nav::RowRange> want = grid_rows(grid, p, radius);
      nav::RowRange got[nav::kMaxQueryRows];
      const int n = search(layout, p.x, p.y, radius, got);
      ASSERT_EQ(size_t(n), want.size()) << nav::pair_back_end_name(b) << " at " << p.x << ", " << p.y
                                        << " radius " << radius;
      for (int r = 0; r < n; ++r) {
        ASSERT_EQ(got[r].begin, want[size_t(r)].begin) << nav::pair_back_end_name(b) << " row " << r;
        ASSERT_EQ(got[r].end, want[size_t(r)].end) << nav::pair_back_end_name(b) << " row " << r;
      }
      ++queries;
      rows_seen += n;
      empty += n == 0;
    }
  }
  EXPECT_GT(rows_seen, queries * 3);  // most queries have rows ...
  EXPECT_GT(empty, 20);               // ... and those wholly outside the grid have none
}

TEST(PairKernel, SinCosMatchesTheCLibraryOnEveryBackEnd) {
  std::vector<float> x;
  for (int k = -200000; k <= 200000; ++k) x.push_back(float(k) * 6.5e-5f);  // [-13, 13] rad
  for (int k = -4000; k <= 4000; ++k) x.push_back(float(k) * 2.047f);         // to +-8188 rad
  for (int k = -64; k <= 64; ++k) x.push_back(float(k) * 1.57079637f);         // near n pi / 2
  const float inf = std::numeric_limits<float>::infinity();
  const size_t exact_range = x.size();
  // Outside the polynomial's range: the C library's values.
  for (float big : {8192.5f, -9000.25f, 1e6f, -3.4e38f, inf, -inf, std::nanf("")}) x.push_back(big);
  std::vector<std::vector<float>> sines, cosines;
  for (nav::PairBackEnd b : {nav::PairBackEnd::Lanes4, nav::PairBackEnd::Lanes8}) {
    if (!nav::pair_back_end_supported(b)) continue;
    std::vector<float> s(x.size()), c(x.size());
    // In odd-sized pieces, as NavigationSystem's partial blocks.
    for (size_t at = 0; at < x.size(); at += 29) {
      const int n = int(std::min<size_t>(29, x.size() - at));
      nav::pair_lanes(b).sin_cos(x.data() + at, s.data() + at, c.data() + at, n);
    }
    float worst = 0.0f;
    for (size_t i = 0; i < x.size(); ++i) {
      const double ws = std::sin(double(x[i])), wc = std::cos(double(x[i]));
      if (i < exact_range) {
        worst = std::max(worst, float(std::max(std::fabs(s[i] - ws), std::fabs(c[i] - wc))));
      } else {
        EXPECT_TRUE(same_bits({s[i], c[i]}, {sinf(x[i]), cosf(x[i])})) << x[i];
      }
    }
    EXPECT_LT(worst, 2e-7f) << nav::pair_back_end_name(b);
    sines.push_back(s);
    cosines.push_back(c);
  }
  if (sines.size() == 2) {
    EXPECT_TRUE(same_bits(sines[0], sines[1]));
    EXPECT_TRUE(same_bits(cosines[0], cosines[1]));
  }
}

TEST(PairKernel, QueryRadiusOfManyCellsEnlargesTheGridCell) {
  // 90 m over 0.5 m cells would be 361 rows of cells; the grid takes 3 m cells (30 per radius).
  const Crowd wide = random_crowd(600, 150.0f, 31);
  NavigationParams p;
  p.cell_size = 0.5f;
  p.predict_radius = 90.0f;
  p.horizon = 60.0f;
  p.avoid_gain = 0.5f;
  p.predict_gain = 0.05f;
  expect_matches_reference(wide, p, 2e-4f);
}

}  // namespace
}  // namespace crowdsynth
