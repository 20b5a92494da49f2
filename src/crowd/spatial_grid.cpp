#include "crowd/spatial_grid.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace crowdsynth {

SpatialGrid::SpatialGrid(float cell_size, int64_t max_cells)
    : requested_cell_(cell_size), max_cells_(max_cells) {
  if (!(cell_size > 0.0f) || !std::isfinite(cell_size))
    throw std::invalid_argument("grid cell size must be finite and > 0");
  if (max_cells < 1) throw std::invalid_argument("grid needs at least one cell");
}

void SpatialGrid::build(std::span<const glm::vec2> points) {
  glm::vec2 lo(std::numeric_limits<float>::max()), hi(std::numeric_limits<float>::lowest());
  for (const glm::vec2& p : points) {
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) continue;
    lo = glm::min(lo, p);
    hi = glm::max(hi, p);
  }
  cell_of_.resize(points.size());
  if (lo.x > hi.x) {  // nothing finite
    points_ = 0;
    columns_ = rows_ = 1;
    cell_start_.assign(2, 0);
    order_.clear();
    std::fill(cell_of_.begin(), cell_of_.end(), -1);
    return;
  }
  cell_ = requested_cell_;
  const glm::vec2 extent = hi - lo;
  // Enlarge cells until the box fits max_cells (a sparse, very wide crowd).
  for (;;) {
    const double cx = std::floor(double(extent.x) / cell_) + 1.0, cz = std::floor(double(extent.y) / cell_) + 1.0;
    if (cx * cz <= double(max_cells_)) {
      columns_ = int(cx);
      rows_ = int(cz);
      break;
    }
    cell_ *= 2.0f;
  }
  inv_cell_ = 1.0f / cell_;
  origin_ = lo;
  const size_t cells = size_t(columns_) * size_t(rows_);
  cell_start_.assign(cells + 1, 0);
  points_ = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    const glm::vec2 p = points[i];
    if (!std::isfinite(p.x) || !std::isfinite(p.y)) {
      cell_of_[i] = -1;
      continue;
    }
    const int x = clamp_x(int((p.x - origin_.x) * inv_cell_));
    const int z = clamp_z(int((p.y - origin_.y) * inv_cell_));
    const int32_t c = int32_t(int64_t(z) * columns_ + x);
    cell_of_[i] = c;
    ++cell_start_[size_t(c) + 1];
    ++points_;
  }
  for (size_t c = 0; c < cells; ++c) cell_start_[c + 1] += cell_start_[c];
  order_.resize(size_t(points_));
  // Stable scatter: cell_of_ doubles as the cursor source; walk points in index order.
  for (size_t i = 0; i < points.size(); ++i) {
    const int32_t c = cell_of_[i];
    if (c < 0) continue;
    order_[size_t(cell_start_[size_t(c)]++)] = int32_t(i);
  }
  // The scatter advanced every cell start to the next cell's start: shift back.
  for (size_t c = cells; c > 0; --c) cell_start_[c] = cell_start_[c - 1];
  cell_start_[0] = 0;
}

}  // namespace crowdsynth
