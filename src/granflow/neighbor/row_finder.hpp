#pragma once
// The rows of the Verlet list (verlet_list.hpp), found one at a time as a list build needs
// them: row i holds the grains j > i of the 27 cells around i's cell with
//   |x_i - x_j|² < ((r_i + r_j) + skin)²,
// less the pairs of two glued grains, sorted (the same row whatever the cell layout, so
// forces sum in a fixed order). A fast flow rebuilds every few steps, so this is a hot loop.
//
// Three versions find the same rows, bit for bit (the same subtractions, |d|² = (dx dx +
// dy dy) + dz dz, no FMA: core/simd_level.hpp):
// - scalar: a row's candidates are gathered first, cell by cell: a cell whose members all
//   precede i (they ascend, ghosts last) is passed over whole, one that follows i is taken
//   whole, and only a cell that holds i's place in the index order is searched. Their
//   distances are then tested independently of each other, and the kept ones written out
//   last: one loop that tested and appended had each store wait for the test before it
//   (~20 cycles a candidate on Zen 1).
// - avx512: the three cells of a grid row along x are consecutive in the members' order, so
//   the 27 cells are 9 runs of members, read 8 at a time from the members' columns
//   (MemberColumns: positions and radii in the members' order, contiguous), one compare of
//   the 8 into a lane mask with j > i in it, and the kept lanes compressed into the row. The
//   scalar version's choice per cell saves tests, but in 8 lanes a run costs what one of its
//   cells does; the loop ran ~35 instructions per candidate in scalar (docs/performance.md,
//   "The list build in 8 lanes").
// - avx2: the same in 4 lanes, the kept lanes moved to the front by a table shuffle (AVX2
//   has no compress: core/avx2_compress.hpp); for the CPUs without AVX-512.
#include <algorithm>
#include <array>
#include <cstdint>
#include <vector>

#include "granflow/core/simd_level.hpp"
#include "granflow/neighbor/cell_grid.hpp"
#include "granflow/state/particles.hpp"

namespace granflow {

// The grid's members in its order (CellGrid::members), as the vector row finder reads them:
// positions, and radii negated for glued grains. This needs every radius > 0 (the sign is
// the flag; a radius of -0 or below would read as another flag and reach): every input
// checks it (io/checkpoint.cpp, io/lammps_data.cpp, d_min > 0 in run/validate_spec.cpp),
// and fill_part asserts it.
struct MemberColumns {
  std::vector<double> x, y, z, signed_radius;

  // Sizes the columns for `grid`; then fill_part writes them.
  void resize(const CellGrid& grid);
  // Members [begin, end) of `grid` from `p` (threads fill disjoint parts).
  void fill_part(const Particles& p, const CellGrid& grid, std::size_t begin, std::size_t end);
  std::size_t heap_bytes() const {
    return (x.capacity() + y.capacity() + z.capacity() + signed_radius.capacity()) * sizeof(double);
  }
};

// A thread's rows as they are found: entries [0, size) of `data`. A row takes room for all
// its candidates (and the vector store's slack) before the test and counts only the kept
// ones, so `data` is resized only when it grows: a std::vector resized per row zeroed its
// ~50 candidates' slots every row. Kept across builds, it allocates only when it grows, by
// a quarter (doubling left up to twice the list's length held per thread, for good).
struct RowBuffer {
  std::vector<std::uint32_t> data;
  std::size_t size = 0;

  // Room for n more entries after the first `size`; returns where they start.
  std::uint32_t* room(std::size_t n) {
    if (data.size() < size + n) data.resize(std::max(data.size() + data.size() / 4, size + n));
    return data.data() + size;
  }
};

// Whether the row finder takes its vector version at `level` on this CPU; the list build
// fills the member columns exactly then.
bool row_finder_vectorised(SimdLevel level);

class RowFinder {
 public:
  // `columns` must be filled for `grid` when row_finder_vectorised(level) (it is not read
  // otherwise).
  RowFinder(const Particles& p, double skin, const CellGrid& grid, const MemberColumns& columns, SimdLevel level);

  // Appends row i to `out`.
  void append(std::uint32_t i, RowBuffer& out);

 private:
  std::array<int, 3> cell_coords(std::uint32_t i) const;
  std::size_t gather(std::uint32_t i);
  void append_scalar(std::uint32_t i, RowBuffer& out);

  const Particles& p_;
  double skin_;
  const CellGrid& grid_;
  const MemberColumns& columns_;
  SimdLevel vector_;  // the level of the vector version taken, or scalar
  std::vector<std::uint32_t> candidate_;
  std::vector<std::uint8_t> keep_;
};

}  // namespace granflow
