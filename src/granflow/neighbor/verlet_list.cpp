#include "granflow/neighbor/verlet_list.hpp"

#include <algorithm>

namespace granflow {

double neighbor_cutoff(const Particles& p, double skin) {
  double r_max = 0.0;
  for (std::size_t i = 0; i < p.n_real; ++i) r_max = std::max(r_max, p.radius[i]);
  return 2.0 * r_max + skin;
}

void VerletList::build(const Particles& p, double skin, CellGrid& grid) {
  grid.build(p.pos, neighbor_cutoff(p, skin), 2 * p.size() + 64);
  const auto dims = grid.dims();
  const auto& members = grid.members();

  row_start.assign(p.n_real + 1, 0);
  neighbor.clear();
  for (std::uint32_t i = 0; i < p.n_real; ++i) {
    row_start[i] = static_cast<std::uint32_t>(neighbor.size());
    const auto c = grid.cell_of(p.pos[i]);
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
          for (std::uint32_t m = grid.start(cell); m < grid.start(cell + 1); ++m) {
            const std::uint32_t j = members[m];
            if (j < p.n_real && j <= i) continue;
            if (p.glued[i] && p.glued[j]) continue;
            const double reach = p.radius[i] + p.radius[j] + skin;
            if (norm2(p.pos[i] - p.pos[j]) < reach * reach) neighbor.push_back(j);
          }
        }
      }
    }
    // Sorted rows: the same list whatever the cell layout, so forces sum in a fixed order.
    std::sort(neighbor.begin() + row_start[i], neighbor.end());
  }
  row_start[p.n_real] = static_cast<std::uint32_t>(neighbor.size());
  shear.assign(neighbor.size(), Vec3{});
  ++builds;
}

std::uint64_t pair_key(std::uint32_t id_a, std::uint32_t id_b) {
  const std::uint64_t lo = std::min(id_a, id_b);
  const std::uint64_t hi = std::max(id_a, id_b);
  return (lo << 32) | hi;
}

std::vector<HistoryRecord> collect_history(const VerletList& list, const Particles& p) {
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
  std::sort(out.begin(), out.end(), [](const HistoryRecord& l, const HistoryRecord& r) { return l.key < r.key; });
  return out;
}

void restore_history(VerletList& list, const Particles& p, const std::vector<HistoryRecord>& records) {
  if (records.empty()) return;
  for (std::uint32_t i = 0; i + 1 < list.row_start.size(); ++i) {
    for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
      const std::uint32_t a = p.id[i];
      const std::uint32_t b = p.id[list.neighbor[k]];
      const std::uint64_t key = pair_key(a, b);
      const auto it = std::lower_bound(records.begin(), records.end(), key,
                                       [](const HistoryRecord& r, std::uint64_t v) { return r.key < v; });
      if (it != records.end() && it->key == key) list.shear[k] = a < b ? it->xi : -it->xi;
    }
  }
}

}  // namespace granflow
