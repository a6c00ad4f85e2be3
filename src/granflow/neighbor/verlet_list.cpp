#include "granflow/neighbor/verlet_list.hpp"

#include <algorithm>

#include "granflow/neighbor/history_index.hpp"

namespace granflow {

double neighbor_cutoff(const Particles& p, double skin) {
  double r_max = 0.0;
  for (std::size_t i = 0; i < p.n_real; ++i) r_max = std::max(r_max, p.radius[i]);
  return 2.0 * r_max + skin;
}

namespace {

// The most grains a row can meet: 27 cells of the fullest cell's count.
std::size_t row_bound(const CellGrid& grid) {
  std::uint32_t fullest = 0;
  for (std::size_t c = 0; c < grid.num_cells(); ++c) fullest = std::max(fullest, grid.start(c + 1) - grid.start(c));
  return 27 * std::size_t{fullest};
}

}  // namespace

// Short dependency chains, as a fast flow rebuilds every few steps. A row's candidates are
// gathered first: a cell whose members all precede i (they ascend, ghosts last) is passed
// over whole, one that follows i is taken whole, and only a cell that holds i's place in
// the index order is searched. Their distances are then tested independently of each other,
// and the kept ones written out last: one loop that tested and appended had each store wait
// for the test before it (~20 cycles a candidate on Zen 1).
void VerletList::build(const Particles& p, double skin, CellGrid& grid) {
  grid.build(p.pos, neighbor_cutoff(p, skin), 2 * p.size() + 64);
  const auto dims = grid.dims();
  const std::uint32_t* members = grid.members().data();
  const auto& point_cell = grid.point_cell();
  const std::size_t bound = row_bound(grid);
  std::vector<std::uint32_t> candidate(bound);
  std::vector<std::uint8_t> keep(bound);

  row_start.assign(p.n_real + 1, 0);
  std::size_t count = 0;
  for (std::uint32_t i = 0; i < p.n_real; ++i) {
    row_start[i] = static_cast<std::uint32_t>(count);
    const std::size_t own = point_cell[i];
    const auto nx = static_cast<std::size_t>(dims[0]);
    const auto ny = static_cast<std::size_t>(dims[1]);
    const int c[3] = {static_cast<int>(own % nx), static_cast<int>(own / nx % ny), static_cast<int>(own / (nx * ny))};
    std::size_t n = 0;
    for (int dz = -1; dz <= 1; ++dz) {
      const int cz = c[2] + dz;
      if (cz < 0 || cz >= dims[2]) continue;
      for (int dy = -1; dy <= 1; ++dy) {
        const int cy = c[1] + dy;
        if (cy < 0 || cy >= dims[1]) continue;
        for (int dx = -1; dx <= 1; ++dx) {
          const int cx = c[0] + dx;
          if (cx < 0 || cx >= dims[0]) continue;
          const std::size_t cell = grid.linear(cx, cy, cz);
          const std::uint32_t* first = members + grid.start(cell);
          const std::uint32_t* last = members + grid.start(cell + 1);
          if (first == last || last[-1] <= i) continue;
          if (*first <= i) first = std::upper_bound(first, last, i);  // the partners j > i start here
          n = static_cast<std::size_t>(std::copy(first, last, candidate.data() + n) - candidate.data());
        }
      }
    }
    const bool glued_i = p.glued[i] != 0;
    const Vec3 x_i = p.pos[i];
    const double r_i = p.radius[i];
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t j = candidate[k];
      const double reach = r_i + p.radius[j] + skin;
      keep[k] = static_cast<std::uint8_t>((norm2(x_i - p.pos[j]) < reach * reach) & !(glued_i && p.glued[j] != 0));
    }
    if (neighbor.size() < count + n) neighbor.resize(2 * (count + bound));
    std::uint32_t* out = neighbor.data();
    for (std::size_t k = 0; k < n; ++k) {
      out[count] = candidate[k];
      count += keep[k];
    }
    // Sorted rows: the same list whatever the cell layout, so forces sum in a fixed order.
    std::sort(neighbor.begin() + row_start[i], neighbor.begin() + static_cast<std::ptrdiff_t>(count));
  }
  neighbor.resize(count);
  row_start[p.n_real] = static_cast<std::uint32_t>(count);
  shear.assign(neighbor.size(), Vec3{});
  ++builds;
}

std::uint64_t pair_key(std::uint32_t id_a, std::uint32_t id_b) {
  const std::uint64_t lo = std::min(id_a, id_b);
  const std::uint64_t hi = std::max(id_a, id_b);
  return (lo << 32) | hi;
}

std::vector<HistoryRecord> collect_history(const VerletList& list, const Particles& p, HistoryOrder order) {
  std::vector<HistoryRecord> out;
  for (std::uint32_t i = 0; i + 1 < list.row_start.size(); ++i) {
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const Vec3& xi = list.shear[k];
      if (xi == Vec3{}) continue;
      const std::uint32_t a = p.id[i];
      const std::uint32_t b = p.id[list.neighbor[k]];
      out.push_back({pair_key(a, b), a < b ? xi : -xi});
    }
  }
  if (order == HistoryOrder::by_key)
    std::sort(out.begin(), out.end(), [](const HistoryRecord& l, const HistoryRecord& r) { return l.key < r.key; });
  return out;
}

void restore_history(VerletList& list, const Particles& p, const std::vector<HistoryRecord>& records) {
  if (records.empty()) return;
  const HistoryIndex index(records);
  for (std::uint32_t i = 0; i + 1 < list.row_start.size(); ++i) {
    const std::uint32_t a = p.id[i];
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const std::uint32_t b = p.id[list.neighbor[k]];
      const std::size_t r = index.find(pair_key(a, b));
      if (r != HistoryIndex::kNotFound) list.shear[k] = a < b ? records[r].xi : -records[r].xi;
    }
  }
}

}  // namespace granflow
