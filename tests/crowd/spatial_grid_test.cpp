// The uniform grid (crowd/spatial_grid.h): every binned point lies in its cell and every cell
// lists its points in increasing index order (checked point by point against the definition);
// non-finite points are not binned.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "crowd/spatial_grid.h"

namespace crowdsynth {
namespace {

// A crowd partly clustered (many points per cell), with a few non-finite points.
std::vector<glm::vec2> crowd(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  std::vector<glm::vec2> p;
  for (int i = 0; i < n; ++i) {
    const float x = i % 3 == 0 ? 5.0f * u(rng) : -60.0f + 180.0f * u(rng);
    const float z = -30.0f + 90.0f * u(rng);
    p.push_back({x, z});
  }
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  p[17] = {nan, 1.0f};
  p[4000] = {2.0f, inf};
  p[size_t(n - 1)] = {-inf, nan};
  return p;
}

TEST(SpatialGrid, CellsListTheirPointsInIndexOrder) {
  const std::vector<glm::vec2> p = crowd(40000, 3);
  SpatialGrid grid(2.0f);
  grid.build(p);
  const std::span<const int32_t> start = grid.cell_starts(), order = grid.order();
  ASSERT_EQ(start.size(), size_t(grid.columns()) * size_t(grid.rows()) + 1);
  EXPECT_EQ(order.size(), p.size() - 3);
  EXPECT_EQ(grid.cell_of(17), -1);
  EXPECT_EQ(grid.cell_of(4000), -1);
  EXPECT_EQ(grid.cell_of(p.size() - 1), -1);
  std::vector<int> seen(p.size(), 0);
  for (size_t c = 0; c + 1 < start.size(); ++c) {
    ASSERT_LE(start[c], start[c + 1]);
    for (int32_t k = start[c]; k < start[c + 1]; ++k) {
      const int32_t i = order[size_t(k)];
      ++seen[size_t(i)];
      ASSERT_EQ(grid.cell_of(size_t(i)), int32_t(c));
      if (k > start[c]) {
        ASSERT_LT(order[size_t(k) - 1], i) << "cell " << c;
      }
      // The definition: the cell floor((p - origin) / cell), clamped to the grid.
      const glm::vec2 q = (p[size_t(i)] - grid.origin()) * grid.inverse_cell_size();
      const int x = std::min(int(q.x), grid.columns() - 1), z = std::min(int(q.y), grid.rows() - 1);
      ASSERT_EQ(int64_t(z) * grid.columns() + x, int64_t(c)) << "point " << i;
    }
  }
  for (size_t i = 0; i < p.size(); ++i) EXPECT_EQ(seen[i], grid.cell_of(i) >= 0 ? 1 : 0) << i;
}

}  // namespace
}  // namespace crowdsynth
