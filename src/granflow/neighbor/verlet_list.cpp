#include "granflow/neighbor/verlet_list.hpp"

#include <algorithm>
#include <cassert>

#include <omp.h>

#include "granflow/neighbor/history_index.hpp"
#include "granflow/neighbor/row_share.hpp"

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

// Finds the rows of the list one at a time, with short dependency chains, as a fast flow
// rebuilds every few steps. A row's candidates are gathered first: a cell whose members all
// precede i (they ascend, ghosts last) is passed over whole, one that follows i is taken
// whole, and only a cell that holds i's place in the index order is searched. Their
// distances are then tested independently of each other, and the kept ones written out
// last: one loop that tested and appended had each store wait for the test before it
// (~20 cycles a candidate on Zen 1).
class RowFinder {
 public:
  RowFinder(const Particles& p, double skin, const CellGrid& grid)
      : p_(p), skin_(skin), grid_(grid), candidate_(row_bound(grid)), keep_(candidate_.size()) {}

  // Appends row i, sorted (the same list whatever the cell layout, so forces sum in a fixed order).
  void append(std::uint32_t i, std::vector<std::uint32_t>& out) {
    const std::size_t n = gather(i);
    const bool glued_i = p_.glued[i] != 0;
    const Vec3 x_i = p_.pos[i];
    const double r_i = p_.radius[i];
    for (std::size_t k = 0; k < n; ++k) {
      const std::uint32_t j = candidate_[k];
      const double reach = r_i + p_.radius[j] + skin_;
      keep_[k] = static_cast<std::uint8_t>((norm2(x_i - p_.pos[j]) < reach * reach) & !(glued_i && p_.glued[j] != 0));
    }
    const std::size_t row_begin = out.size();
    std::size_t count = row_begin;
    out.resize(row_begin + n);
    for (std::size_t k = 0; k < n; ++k) {
      out[count] = candidate_[k];
      count += keep_[k];
    }
    out.resize(count);
    std::sort(out.begin() + static_cast<std::ptrdiff_t>(row_begin), out.end());
  }

 private:
  // The grains j > i of the 27 cells around i's, into candidate_; returns how many.
  std::size_t gather(std::uint32_t i) {
    const auto dims = grid_.dims();
    const std::uint32_t* members = grid_.members().data();
    const std::size_t own = grid_.point_cell()[i];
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
          const std::size_t cell = grid_.linear(cx, cy, cz);
          const std::uint32_t* first = members + grid_.start(cell);
          const std::uint32_t* last = members + grid_.start(cell + 1);
          if (first == last || last[-1] <= i) continue;
          if (*first <= i) first = std::upper_bound(first, last, i);  // the partners j > i start here
          n = static_cast<std::size_t>(std::copy(first, last, candidate_.data() + n) - candidate_.data());
        }
      }
    }
    return n;
  }

  const Particles& p_;
  double skin_;
  const CellGrid& grid_;
  std::vector<std::uint32_t> candidate_;
  std::vector<std::uint8_t> keep_;
};

}  // namespace

// Each thread finds its rows (row_share.hpp) into its own part; the parts are then laid
// end to end in row order, so the list is the same on any number of threads. Each thread
// also zeroes its own rows' springs: a serial zeroing by one thread left every spring's line
// in that core's caches, for the other to fetch back (row_share.hpp).
void VerletList::build(const Particles& p, double skin, CellGrid& grid, int threads,
                       std::span<const std::uint32_t> split) {
  grid.build(p.pos, neighbor_cutoff(p, skin), 2 * p.size() + 64);
  const std::size_t rows = p.n_real;
  row_start.resize(rows + 1);
  const int team = std::max(threads, 1);
  std::vector<std::vector<std::uint32_t>> part(static_cast<std::size_t>(team));
  std::vector<std::size_t> part_start(static_cast<std::size_t>(team) + 1, 0);
#pragma omp parallel num_threads(team)
  {
    const int t = omp_get_thread_num();
    const RowShare mine = row_share(split, rows, t, omp_get_num_threads());
    std::vector<std::uint32_t>& out = part[static_cast<std::size_t>(t)];
    out.reserve(8 * (mine.end - mine.begin));
    RowFinder finder(p, skin, grid);
    for (std::size_t i = mine.begin; i < mine.end; ++i) {
      row_start[i] = static_cast<std::uint32_t>(out.size());  // within the part, for now
      finder.append(static_cast<std::uint32_t>(i), out);
    }
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t u = 0; u < part.size(); ++u) part_start[u + 1] = part_start[u] + part[u].size();
      neighbor.resize(part_start[part.size()]);
      // A list no longer than the storage writes nothing here: each thread zeroes its own
      // rows' springs below.
      shear.resize(neighbor.size());
      row_start[rows] = static_cast<std::uint32_t>(neighbor.size());
    }
    const std::size_t offset = part_start[static_cast<std::size_t>(t)];
    for (std::size_t i = mine.begin; i < mine.end; ++i) row_start[i] += static_cast<std::uint32_t>(offset);
    std::copy(out.begin(), out.end(), neighbor.begin() + static_cast<std::ptrdiff_t>(offset));
    std::fill_n(shear.begin() + static_cast<std::ptrdiff_t>(offset), out.size(), Vec3{});
  }
  ++builds;
}

std::uint64_t pair_key(std::uint32_t id_a, std::uint32_t id_b) {
  const std::uint64_t lo = std::min(id_a, id_b);
  const std::uint64_t hi = std::max(id_a, id_b);
  return (lo << 32) | hi;
}

// The records of collect_row_history (list order on any number of threads), sorted by key
// for files.
std::vector<HistoryRecord> collect_history(const VerletList& list, const Particles& p, HistoryOrder order,
                                           int threads, std::span<const std::uint32_t> split) {
  std::vector<HistoryRecord> out = collect_row_history(list, p, threads, split).records;
  if (order == HistoryOrder::by_key)
    std::sort(out.begin(), out.end(), [](const HistoryRecord& l, const HistoryRecord& r) { return l.key < r.key; });
  return out;
}

void restore_history(VerletList& list, const Particles& p, const std::vector<HistoryRecord>& records, int threads,
                     std::span<const std::uint32_t> split) {
  if (records.empty()) return;
  const HistoryIndex index(records);
  const std::size_t rows = list.num_rows();
#pragma omp parallel num_threads(std::max(threads, 1))
  {
    const RowShare mine = row_share(split, rows, omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t i = mine.begin; i < mine.end; ++i) {
      const std::uint32_t a = p.id[i];
      for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
        const std::uint32_t b = p.id[list.neighbor[k]];
        const std::size_t r = index.find(pair_key(a, b));
        if (r != HistoryIndex::kNotFound) list.shear[k] = a < b ? records[r].xi : -records[r].xi;
      }
    }
  }
}

// Two passes, each thread its rows: the records of each row counted, then, at the offsets
// their counts give, written. No per-thread parts to join on one thread afterwards.
RowHistory collect_row_history(const VerletList& list, const Particles& p, int threads,
                               std::span<const std::uint32_t> split) {
  const std::size_t rows = list.num_rows();
  RowHistory h;
  h.row_start.assign(rows + 1, 0);
  const int team = std::max(threads, 1);
#pragma omp parallel num_threads(team)
  {
    const RowShare mine = row_share(split, rows, omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t i = mine.begin; i < mine.end; ++i) {
      std::uint32_t n = 0;
      for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) n += list.shear[k] == Vec3{} ? 0 : 1;
      h.row_start[i + 1] = n;
    }
  }
  for (std::size_t i = 0; i < rows; ++i) h.row_start[i + 1] += h.row_start[i];
  h.records.resize(h.row_start[rows]);
#pragma omp parallel num_threads(team)
  {
    const RowShare mine = row_share(split, rows, omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t i = mine.begin; i < mine.end; ++i) {
      std::uint32_t r = h.row_start[i];
      const std::uint32_t a = p.id[i];
      for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
        const Vec3& xi = list.shear[k];
        if (xi == Vec3{}) continue;
        const std::uint32_t b = p.id[list.neighbor[k]];
        h.records[r++] = {pair_key(a, b), a < b ? xi : -xi};
      }
    }
  }
  return h;
}

namespace {

// The record of `key` among records [first, last), or nullptr.
const HistoryRecord* find_in(const std::vector<HistoryRecord>& records, std::uint32_t first, std::uint32_t last,
                             std::uint64_t key) {
  for (std::uint32_t r = first; r < last; ++r)
    if (records[r].key == key) return &records[r];
  return nullptr;
}

}  // namespace

void restore_row_history(VerletList& list, const Particles& p, const RowHistory& history, int threads,
                         std::span<const std::uint32_t> split) {
  const std::size_t rows = list.num_rows();
  assert(rows == p.n_real);
  if (history.records.empty()) return;
  if (history.row_start.size() != rows + 1) {  // collected from a list of other rows
    restore_history(list, p, history.records, threads, split);
    return;
  }
  const std::vector<std::uint32_t>& at = history.row_start;
#pragma omp parallel num_threads(std::max(threads, 1))
  {
    const RowShare mine = row_share(split, rows, omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t i = mine.begin; i < mine.end; ++i) {
      const std::uint32_t a = p.id[i];
      for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
        const std::uint32_t j = list.neighbor[k];
        const std::uint32_t o = j < p.n_real ? j : p.ghost_owner[j - p.n_real];
        const std::uint32_t b = p.id[j];
        const std::uint64_t key = pair_key(a, b);
        const HistoryRecord* rec = find_in(history.records, at[i], at[i + 1], key);
        if (rec == nullptr) rec = find_in(history.records, at[o], at[o + 1], key);
        if (rec != nullptr) list.shear[k] = a < b ? rec->xi : -rec->xi;
      }
    }
  }
}

}  // namespace granflow
