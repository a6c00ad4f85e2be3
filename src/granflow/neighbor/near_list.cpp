#include "granflow/neighbor/near_list.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>

#include <omp.h>

#include "granflow/neighbor/row_share.hpp"

namespace granflow {

namespace {
constexpr Vec3 kZero{};

// The near entries [begin, end) of thread me's rows.
RowShare entry_share(const NearList& near, std::span<const std::uint32_t> split, int me, int team) {
  if (near.row_start.size() < 2) return me == 0 ? RowShare{0, near.num_entries()} : RowShare{};
  const RowShare rows = row_share(split, near.row_start.size() - 1, me, team);
  return {near.row_start[rows.begin], near.row_start[rows.end]};
}

}  // namespace

bool near_outdated(const NearList& near, const VerletList& list, double near_skin) {
  return near.list_build != list.builds || near.requested != near_skin ||
         near.row_start.size() != list.row_start.size();
}

// Two passes over the rows, each thread its rows (row_share.hpp): which entries stay, then,
// at the offsets their counts give, the kept entries written out and the springs of the
// others zeroed. The same near list on any number of threads.
void choose_near(NearList& near, VerletList& list, const Particles& p, const std::vector<Vec3>& list_ref,
                 double near_skin, double list_skin, double requested, int threads,
                 std::span<const std::uint32_t> split) {
  assert(list.num_rows() == p.n_real);  // a row per real grain: its reference and drift are taken by row
  store_springs(near, list, threads, split);
  const bool all = near_keeps_all(near_skin, list_skin);
  const std::size_t rows = list.num_rows();
  const int team = std::max(threads, 1);
  near.row_start.resize(rows + 1);
  near.row_start[0] = 0;
  near.keep.resize(list.num_entries());
#pragma omp parallel num_threads(team)
  {
    const RowShare mine = row_share(split, rows, omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t i = mine.begin; i < mine.end; ++i) {
      const Vec3 x_i = p.pos[i];
      std::uint32_t kept = 0;
      for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
        const std::uint32_t j = list.neighbor[k];
        const double reach = p.radius[i] + p.radius[j] + near_skin;
        // Not (|d|² >= reach²): a NaN distance is kept, as the check counts it as touching.
        const bool keep = all || !(norm2(x_i - p.pos[j]) >= reach * reach);
        near.keep[k] = static_cast<std::uint8_t>(keep);
        kept += keep ? 1u : 0u;
      }
      near.row_start[i + 1] = kept;
    }
  }
  for (std::size_t i = 0; i < rows; ++i) near.row_start[i + 1] += near.row_start[i];
  // room for every entry (reserved): a choice between two builds never allocates
  const std::size_t total = near.row_start[rows];
  for (auto* v : {&near.first, &near.neighbor, &near.entry}) {
    v->reserve(list.num_entries());
    v->resize(total);
  }
  near.touched.reserve(list.num_entries());
  near.touched.resize(total);
  near.shear.reserve(list.num_entries());
  near.shear.resize(total);
  near.ref_pos.resize(p.n_real);
  // largest squared motion since the list's build; a reference of another size: unknown
  const bool ref_known = list_ref.size() == p.n_real;
  double drift2 = ref_known ? 0.0 : INFINITY;
#pragma omp parallel num_threads(team) reduction(max : drift2)
  {
    const RowShare mine = row_share(split, rows, omp_get_thread_num(), omp_get_num_threads());
    // Every entry is written at the next slot, and only a kept one advances it, so that no
    // branch waits on the test (an entry left out is overwritten by the next kept one). The
    // slot past this share's last is the next share's: an entry left out at the end of the
    // share is not written there.
    const std::uint32_t q_end = near.row_start[mine.end];
    for (std::size_t i = mine.begin; i < mine.end; ++i) {
      std::uint32_t q = near.row_start[i];
      for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
        const bool keep = near.keep[k] != 0;
        const Vec3 xi = list.shear[k];
        if (q < q_end) {
          near.first[q] = static_cast<std::uint32_t>(i);
          near.neighbor[q] = list.neighbor[k];
          near.entry[q] = k;
          // by the bits: a spring of -0 components is flagged too, so it is zeroed as before
          near.touched[q] = std::memcmp(&xi, &kZero, sizeof(Vec3)) == 0 ? 0 : 1;
          near.shear[q] = xi;
        }
        list.shear[k] = keep ? xi : kZero;  // an entry left out forgets its spring
        q += keep ? 1u : 0u;
      }
      near.ref_pos[i] = p.pos[i];
      if (ref_known) drift2 = std::max(drift2, norm2(p.pos[i] - list_ref[i]));
    }
  }
  near.drift = std::sqrt(drift2);
  near.list_build = list.builds;
  near.skin = near_skin;
  near.requested = requested;
  near.moved = -1;
  ++near.choices;
}

void store_springs(NearList& near, VerletList& list, int threads, std::span<const std::uint32_t> split) {
  if (!near.springs_ahead) return;
#pragma omp parallel num_threads(std::max(threads, 1))
  {
    const RowShare mine = entry_share(near, split, omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t q = mine.begin; q < mine.end; ++q) list.shear[near.entry[q]] = near.shear[q];
  }
  near.springs_ahead = false;
}

void gather_damping(NearList& near, const std::vector<double>& gamma_n, int threads,
                    std::span<const std::uint32_t> split) {
  near.gamma_n.reserve(near.entry.capacity());
  near.gamma_n.resize(near.num_entries());
#pragma omp parallel num_threads(std::max(threads, 1))
  {
    const RowShare mine = entry_share(near, split, omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t q = mine.begin; q < mine.end; ++q) near.gamma_n[q] = gamma_n[near.entry[q]];
  }
  near.gamma_choice = near.choices;
}

}  // namespace granflow
