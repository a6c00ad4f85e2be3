#pragma once
// A uniform cell grid over the bounding box of a set of points, cell edge >= a cutoff,
// so that any two points closer than the cutoff lie in the same or adjacent cells.
//
// The open top (SPEC.md §1: grains may be thrown far up) must not make memory grow with
// height: the number of cells along each axis is capped, and points beyond the last
// cell are clamped into it. Clamping is monotone and moves no two points' indices
// further apart, so adjacency (|Δindex| <= 1 for points within the cutoff) still holds;
// only the top cell gets fuller.
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "granflow/core/vec3.hpp"

namespace granflow {

class CellGrid {
 public:
  // Bins points [0, points.size()) into cells of edge >= cutoff; at most max(max_cells, 1) cells
  // (the cap shrinks z first: the open direction).
  void build(const std::vector<Vec3>& points, double cutoff, std::size_t max_cells);

  std::array<int, 3> dims() const { return dims_; }
  // Inline: the list build's row finder takes every row's cell from it.
  std::array<int, 3> cell_of(const Vec3& p) const {
    return {clamp_index((p.x - lo_.x) * inv_edge_[0], dims_[0]), clamp_index((p.y - lo_.y) * inv_edge_[1], dims_[1]),
            clamp_index((p.z - lo_.z) * inv_edge_[2], dims_[2])};
  }
  std::size_t linear(int cx, int cy, int cz) const {
    return (static_cast<std::size_t>(cz) * dims_[1] + cy) * dims_[0] + cx;
  }
  std::size_t num_cells() const { return static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2]; }
  // Points of cell c: members()[start(c) .. start(c+1)).
  std::uint32_t start(std::size_t c) const { return cell_start_[c]; }
  const std::vector<std::uint32_t>& members() const { return members_; }
  // Cell of each point, as built.
  const std::vector<std::uint32_t>& point_cell() const { return point_cell_; }
  // Heap bytes held (capacities), for the memory report.
  std::size_t heap_bytes() const {
    return (cell_start_.capacity() + members_.capacity() + point_cell_.capacity()) * sizeof(std::uint32_t);
  }

 private:
  // The cell of coordinate u (in cells) along an axis of n cells: points beyond the grid
  // are clamped into its end cells, and a NaN goes to cell 0.
  static int clamp_index(double u, int n) {
    if (!(u > 0.0)) return 0;
    if (u >= static_cast<double>(n)) return n - 1;
    return static_cast<int>(u);
  }

  Vec3 lo_;
  std::array<double, 3> inv_edge_{};
  std::array<int, 3> dims_{1, 1, 1};
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> members_;
  std::vector<std::uint32_t> point_cell_;
};

}  // namespace granflow
