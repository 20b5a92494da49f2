#pragma once
// Uniform grid over the ground plane for neighbour queries (docs/algorithms.md section 4: "neighbours
// from a uniform grid, so a step costs O(N), not O(N^2)").
//
// build() bins N points into square cells by a counting sort (O(N + cells)): `order` lists the
// point indices cell by cell (row-major cells, points of one cell in increasing index order) and
// `cell_start[c] .. cell_start[c+1])` is cell c's range in `order`. Because cells are row-major, the
// cells of one row of a query box are one contiguous range of `order`, which is what
// for_each_row() hands out. The grid covers the points' bounding box (recomputed each build), so
// it needs no world size; the cell count is capped (max_cells) by enlarging cells when the crowd
// is sparse and wide. Memory is kept between builds: after the first builds of a crowd a build
// allocates nothing.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

namespace crowdsynth {

class SpatialGrid {
 public:
  // cell_size: edge of a cell, metres (> 0). max_cells bounds the cells of a build (memory).
  explicit SpatialGrid(float cell_size, int64_t max_cells = int64_t(1) << 22);

  // Bins the points (x, z). Non-finite points are not binned (they have no neighbours).
  void build(std::span<const glm::vec2> points);

  // Calls row(begin, end) for every row of cells overlapping the square [p - radius, p + radius]:
  // order()[begin, end) holds every binned point of those cells (a superset of the points within
  // radius; callers test the distance).
  template <typename RowFn>
  void for_each_row(glm::vec2 p, float radius, RowFn&& row) const {
    if (points_ == 0) return;
    const int x0 = clamp_x(floor_index((p.x - radius - origin_.x) * inv_cell_));
    const int x1 = clamp_x(floor_index((p.x + radius - origin_.x) * inv_cell_));
    const int z0 = clamp_z(floor_index((p.y - radius - origin_.y) * inv_cell_));
    const int z1 = clamp_z(floor_index((p.y + radius - origin_.y) * inv_cell_));
    if (x0 > x1 || z0 > z1) return;
    for (int z = z0; z <= z1; ++z) {
      const int64_t first = int64_t(z) * columns_ + x0, last = int64_t(z) * columns_ + x1;
      const int32_t begin = cell_start_[size_t(first)], end = cell_start_[size_t(last) + 1];
      if (begin < end) row(begin, end);
    }
  }

  // As for_each_row, with each row's cells trimmed to those overlapping the disc of `radius`
  // around p (widened by 1/1000 of a cell against rounding): the same points within radius and in
  // the same order, fewer candidates outside it (a disc covers pi/4 of its square).
  template <typename RowFn>
  void for_each_row_in_disc(glm::vec2 p, float radius, RowFn&& row) const {
    if (points_ == 0) return;
    const float qx = (p.x - origin_.x) * inv_cell_, qz = (p.y - origin_.y) * inv_cell_;
    const float rc = radius * inv_cell_ + 1e-3f;
    const int z0 = clamp_z(floor_index(qz - rc)), z1 = clamp_z(floor_index(qz + rc));
    if (floor_index(qz + rc) < 0 || floor_index(qz - rc) >= rows_) return;
    for (int z = z0; z <= z1; ++z) {
      const float dz = qz < float(z) ? float(z) - qz : (qz > float(z + 1) ? qz - float(z + 1) : 0.0f);
      if (dz > rc) continue;
      const float half = std::sqrt(rc * rc - dz * dz);
      const int fx0 = floor_index(qx - half), fx1 = floor_index(qx + half);
      if (fx1 < 0 || fx0 >= columns_) continue;
      const int64_t first = int64_t(z) * columns_ + clamp_x(fx0), last = int64_t(z) * columns_ + clamp_x(fx1);
      const int32_t begin = cell_start_[size_t(first)], end = cell_start_[size_t(last) + 1];
      if (begin < end) row(begin, end);
    }
  }
  // The cell of input point i in the last build, -1 when it was not binned (not finite).
  int32_t cell_of(size_t i) const { return cell_of_[i]; }

  std::span<const int32_t> order() const { return order_; }
  // Cell (x, z) is cell z * columns() + x, its points order()[cell_starts()[c], cell_starts()[c + 1]);
  // a point p lies in cell floor((p - origin()) / cell_size()).
  std::span<const int32_t> cell_starts() const { return cell_start_; }
  glm::vec2 origin() const { return origin_; }
  float inverse_cell_size() const { return inv_cell_; }
  float cell_size() const { return cell_; }
  int columns() const { return columns_; }
  int rows() const { return rows_; }

 private:
  // floor(x) as an int, x clamped to +-1e9 first (NaN to -1e9): casting a NaN or out-of-range
  // float to int, as static_cast<int>(std::floor(x)) did, is undefined.
  static int floor_index(float x) {
    x = x > -1e9f ? x : -1e9f;
    x = x < 1e9f ? x : 1e9f;
    const int i = static_cast<int>(x);
    return i - (static_cast<float>(i) > x);
  }
  int clamp_x(int x) const { return std::clamp(x, 0, columns_ - 1); }
  int clamp_z(int z) const { return std::clamp(z, 0, rows_ - 1); }

  float requested_cell_;
  int64_t max_cells_;
  float cell_ = 1.0f, inv_cell_ = 1.0f;
  glm::vec2 origin_{0.0f};
  int columns_ = 1, rows_ = 1;
  int32_t points_ = 0;
  std::vector<int32_t> cell_start_;  // cells + 1
  std::vector<int32_t> cell_of_;     // per input point, -1 = not binned
  std::vector<int32_t> order_;
};

}  // namespace crowdsynth
