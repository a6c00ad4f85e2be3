#include "granflow/neighbor/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace granflow {

void CellGrid::build(const std::vector<Vec3>& points, double cutoff, std::size_t max_cells) {
  const double inf = std::numeric_limits<double>::infinity();
  Vec3 lo{inf, inf, inf};
  Vec3 hi{-inf, -inf, -inf};
  for (const Vec3& p : points) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  if (points.empty()) lo = hi = {};
  lo_ = lo;
  // Each axis: as many cells of edge `cutoff` as fit, capped so that the total stays
  // near max_cells; the cap falls on z first (the open direction), by clamping.
  const double ext[3] = {hi.x - lo.x, hi.y - lo.y, hi.z - lo.z};
  const std::size_t cap = std::max<std::size_t>(max_cells, 1);
  for (int a = 0; a < 3; ++a) {
    const double n = std::floor(ext[a] / cutoff);
    dims_[a] = static_cast<int>(std::clamp(n, 1.0, 1024.0));
    inv_edge_[a] = 1.0 / cutoff;
  }
  // Shrink z first, then y, then x, until the total fits the cap (clamping keeps adjacency).
  for (int a : {2, 1, 0}) {
    const std::size_t others = num_cells() / static_cast<std::size_t>(dims_[a]);
    dims_[a] = static_cast<int>(std::clamp<std::size_t>(cap / others, 1, static_cast<std::size_t>(dims_[a])));
  }

  const std::size_t nc = num_cells();
  point_cell_.resize(points.size());
  cell_start_.assign(nc + 1, 0);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto c = cell_of(points[i]);
    point_cell_[i] = static_cast<std::uint32_t>(linear(c[0], c[1], c[2]));
    ++cell_start_[point_cell_[i] + 1];
  }
  for (std::size_t c = 0; c < nc; ++c) cell_start_[c + 1] += cell_start_[c];
  members_.resize(points.size());
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < points.size(); ++i) members_[fill[point_cell_[i]]++] = static_cast<std::uint32_t>(i);
}

}  // namespace granflow
