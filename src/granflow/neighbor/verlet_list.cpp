#include "granflow/neighbor/verlet_list.hpp"

#include <algorithm>
#include <cassert>

#include <omp.h>

#include "granflow/neighbor/history_index.hpp"
#include "granflow/neighbor/row_finder.hpp"
#include "granflow/neighbor/row_share.hpp"

namespace granflow {

double neighbor_cutoff(const Particles& p, double skin) {
  double r_max = 0.0;
  for (std::size_t i = 0; i < p.n_real; ++i) r_max = std::max(r_max, p.radius[i]);
  return 2.0 * r_max + skin;
}

// Each thread finds its rows (row_share.hpp) into its own part; the parts are then laid
// end to end in row order, so the list is the same on any number of threads. Each thread
// also zeroes its own rows' springs: a serial zeroing by one thread left every spring's line
// in that core's caches, for the other to fetch back (row_share.hpp).
void VerletList::build(const Particles& p, double skin, CellGrid& grid, int threads,
                       std::span<const std::uint32_t> split, SimdLevel level) {
  grid.build(p.pos, neighbor_cutoff(p, skin), 2 * p.size() + 64);
  const bool columns = row_finder_vectorised(level);
  if (columns) member_columns.resize(grid);
  const std::size_t rows = p.n_real;
  row_start.resize(rows + 1);
  const int team = std::max(threads, 1);
  parts.resize(static_cast<std::size_t>(team));
  for (RowBuffer& b : parts) b.size = 0;  // also those of threads the runtime may not start
  std::vector<std::size_t> part_start(static_cast<std::size_t>(team) + 1, 0);
#pragma omp parallel num_threads(team)
  {
    const int t = omp_get_thread_num();
    const RowShare mine = row_share(split, rows, t, omp_get_num_threads());
    RowBuffer& out = parts[static_cast<std::size_t>(t)];
    if (columns) {  // every thread takes this branch, so all reach the barrier
      // even shares of the members (a cell's grains are anyone's rows), all written before
      // any row reads them
      const RowShare part_of_members = row_share({}, grid.members().size(), t, omp_get_num_threads());
      member_columns.fill_part(p, grid, part_of_members.begin, part_of_members.end);
#pragma omp barrier
    }
    RowFinder finder(p, skin, grid, member_columns, level);
    for (std::size_t i = mine.begin; i < mine.end; ++i) {
      row_start[i] = static_cast<std::uint32_t>(out.size);  // within the part, for now
      finder.append(static_cast<std::uint32_t>(i), out);
    }
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t u = 0; u < static_cast<std::size_t>(team); ++u) part_start[u + 1] = part_start[u] + parts[u].size;
      neighbor.resize(part_start[static_cast<std::size_t>(team)]);
      // A list no longer than the storage writes nothing here: each thread zeroes its own
      // rows' springs below.
      shear.resize(neighbor.size());
      row_start[rows] = static_cast<std::uint32_t>(neighbor.size());
    }
    const std::size_t offset = part_start[static_cast<std::size_t>(t)];
    for (std::size_t i = mine.begin; i < mine.end; ++i) row_start[i] += static_cast<std::uint32_t>(offset);
    std::copy_n(out.data.begin(), out.size, neighbor.begin() + static_cast<std::ptrdiff_t>(offset));
    std::fill_n(shear.begin() + static_cast<std::ptrdiff_t>(offset), out.size, Vec3{});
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
