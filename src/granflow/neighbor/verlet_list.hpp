#pragma once
// Half Verlet list in compressed rows, with the contact history stored beside it.
//
// Row i (a real grain) lists the grains j within r_i + r_j + skin at build time, with
// j > i for real j, and every ghost j (ghosts have no row: see ghosts.hpp), so each pair
// appears once. Pairs of two glued grains are left out: their force never moves anything.
// shear[k] is the elastic tangential displacement xi of entry k (contact/tangential_spring.hpp),
// oriented as the displacement of i relative to j; zero when the pair is not in contact.
//
// The list is valid while no grain has moved more than skin/2 since the build
// (two grains then close by at most `skin`), so it is rebuilt only then.
#include <cstdint>
#include <span>
#include <vector>

#include "granflow/core/simd_level.hpp"
#include "granflow/core/vec3.hpp"
#include "granflow/neighbor/cell_grid.hpp"
#include "granflow/neighbor/row_finder.hpp"
#include "granflow/state/particles.hpp"

namespace granflow {

// Reach of the neighbour search, 2 r_max + skin over the real grains: the list's cell
// edge and the depth of the ghost layer. Ghosts copy real radii, so they change nothing.
double neighbor_cutoff(const Particles& p, double skin);
// Whether a period lx keeps every grain's periodic images beyond its neighbour reach at
// `skin` on both sides (lx > 2 neighbor_cutoff), so that no grain meets its own image.
inline bool period_clears_reach(const Particles& p, double lx, double skin) {
  return lx > 2.0 * neighbor_cutoff(p, skin);
}

struct VerletList {
  std::vector<std::uint32_t> row_start;  // size n_real + 1
  std::vector<std::uint32_t> neighbor;   // index into Particles (real or ghost)
  std::vector<Vec3> shear;               // contact history of each entry
  std::uint64_t builds = 0;              // times built: tells a near list (near_list.hpp) it is stale
  MemberColumns member_columns;          // scratch of the vector row finder (row_finder.hpp)
  std::vector<RowBuffer> parts;          // scratch of build: each thread's rows (row_finder.hpp)

  std::size_t num_entries() const { return neighbor.size(); }
  std::size_t num_rows() const { return row_start.empty() ? 0 : row_start.size() - 1; }

  // Builds the rows from the particles' current positions (ghosts included); history is
  // zeroed. The same list on any number of threads and at any SIMD level (the row finder's,
  // row_finder.hpp); `split`: which rows each thread takes (row_share.hpp).
  void build(const Particles& p, double skin, CellGrid& grid, int threads = 1,
             std::span<const std::uint32_t> split = {}, SimdLevel level = SimdLevel::scalar);
};

// One active contact's history, keyed by the permanent ids of its grains so it survives
// rebuilds, cell sorting and restarts: key = (min id, max id), xi stored for min id.
struct HistoryRecord {
  std::uint64_t key;
  Vec3 xi;
};

std::uint64_t pair_key(std::uint32_t id_a, std::uint32_t id_b);
// The nonzero history of a list, sorted by key (for files: a canonical order), or in list
// order (enough for restore_history, which looks keys up).
enum class HistoryOrder { by_key, list };
// `split`: which rows each thread takes (row_share.hpp); the same records on any.
std::vector<HistoryRecord> collect_history(const VerletList& list, const Particles& p,
                                           HistoryOrder order = HistoryOrder::by_key, int threads = 1,
                                           std::span<const std::uint32_t> split = {});
// Puts the records' history back onto the matching entries of a freshly built list.
void restore_history(VerletList& list, const Particles& p, const std::vector<HistoryRecord>& records,
                     int threads = 1, std::span<const std::uint32_t> split = {});

// The nonzero history of a list in list order, with where each row's records start: a
// pair's record sits in the row of one of its two grains (the lower index for a direct
// pair, the row's own grain for a pair through a ghost).
struct RowHistory {
  std::vector<HistoryRecord> records;
  std::vector<std::uint32_t> row_start;  // size rows + 1: row i's records are [row_start[i], row_start[i+1])
};
RowHistory collect_row_history(const VerletList& list, const Particles& p, int threads = 1,
                               std::span<const std::uint32_t> split = {});
// restore_history for a list built from the same grains at the same indices (no reordering
// since the collection): each entry (i, j) looks for its pair among the records of row i
// and of row j's grain (its owner, for a ghost). Those are the only rows that can hold it,
// so it finds what the key table would, with no table to build (no list holds a pair
// twice: the period clears two neighbour reaches, run/validate_spec.cpp). A history of
// another number of rows (the first build, grains added) is restored by the key table.
void restore_row_history(VerletList& list, const Particles& p, const RowHistory& history, int threads = 1,
                         std::span<const std::uint32_t> split = {});

}  // namespace granflow
