#pragma once
// The near list: the entries of the Verlet list whose two grains were within
// r_i + r_j + near_skin when it was chosen, row by row and in list order.
//
// Why: the Verlet list must last for hundreds of steps, so its skin (0.2 <d>) holds about
// three entries per grain for each one in contact, and the pair loop checked them all every
// step. A near skin of a few hundredths keeps only the entries that can touch soon; the list
// is re-chosen from the Verlet list, a pass over its entries that costs a fraction of a
// step, whenever some grain has moved more than near_skin/2 since (then no two grains have
// closed by more than near_skin, so a pair left out cannot touch yet), and after every build.
//
// The pair loop reads only these entries, as one flat list of pairs (i, j) that it checks
// eight at a time across rows (one row holds ~2.5 near entries, so a chunk per row would
// leave most of its lanes empty). It finds the same contacts in the same order as over the
// whole list, so every force, sum and spring is the same bit for bit. A pair left out is
// apart when chosen; its spring is zeroed then, as the check would have zeroed it.
//
// The near entries' springs and dashpot coefficients are copied beside them at the choice,
// and the pair loop reads and writes these copies: the Verlet list holds 1.7 entries for
// each near one, so its arrays, read through `entry`, brought ~1.7 times the bytes per
// grain into cache, and beyond the last-level cache they come from memory every step
// (docs/performance.md, "On Zen 5, twelfth session"). While the loop runs the
// copies are ahead of VerletList::shear; store_springs writes them back, which the step
// loop does before a list build or a new choice and at the end of each run of steps, so
// whatever reads VerletList::shear outside the loop (checkpoints, the history of a
// rebuild) finds it current.
//
// `touched` flags each near entry whose spring may be nonzero: it was in contact at the
// last check (or had a spring when chosen). The check zeroes a spring only when a flagged
// entry is found apart, instead of storing zeros for every entry apart every step.
//
// near_skin <= 0 or >= the list's skin keeps every entry (the near list is the whole list).
#include <cstdint>
#include <span>
#include <vector>

#include "granflow/core/vec3.hpp"
#include "granflow/neighbor/verlet_list.hpp"
#include "granflow/state/particles.hpp"

namespace granflow {

struct NearList {
  std::vector<std::uint32_t> row_start;  // size n_real + 1: row i's near entries start here
  std::vector<std::uint32_t> first;      // grain i of each near entry (its row)
  std::vector<std::uint32_t> neighbor;   // grain j of each near entry (list.neighbor[entry])
  std::vector<std::uint32_t> entry;      // its index in the Verlet list, where its spring is
  std::vector<std::uint8_t> touched;     // 1: its spring may be nonzero (see above)
  std::vector<Vec3> shear;               // its spring (a copy of VerletList::shear[entry], see above)
  std::vector<double> gamma_n;           // its pair's dashpot coefficient (PairDamping::gamma_n[entry])
  bool springs_ahead = false;            // shear holds newer springs than VerletList::shear
  std::uint64_t gamma_choice = ~std::uint64_t{0};  // `choices` when gamma_n was gathered
  std::vector<std::uint8_t> keep;        // scratch of the choice, per Verlet-list entry: 1 if kept
  std::vector<Vec3> ref_pos;             // real grains' positions when it was chosen
  // largest distance of a grain's ref_pos from its position at the list's build, <d>: while
  // no grain has moved near_skin/2 since the choice, none has moved more than
  // drift + near_skin/2 since the build (so the list needs no check while that is < skin/2)
  double drift = 0;
  std::uint64_t list_build = ~std::uint64_t{0};  // VerletList::builds it was chosen from
  double skin = 0;                       // the near skin it was chosen with
  double requested = 0;                  // the configured near skin at the choice (World::near_skin)
  std::uint64_t choices = 0;             // times chosen (a performance counter, not state)
  // Whether some real grain is farther than near_moved_limit2 from ref_pos, as the fused
  // kick and drift found for the positions it wrote (solver/soft_sphere/integrator.cpp):
  // 1 or 0, -1 unknown. The next displacement test reads it instead of a pass over the
  // positions of its own, and forgets it; a choice or any other motion leaves it -1.
  int moved = -1;

  std::size_t num_entries() const { return neighbor.size(); }
};

// The squared distance from ref_pos beyond which a grain has outdated a near list of skin
// near_skin: (near_skin/2)², less a relative margin of 1e-12 for the rounding of distances.
inline double near_moved_limit2(double near_skin) { return 0.25 * near_skin * near_skin * (1.0 - 1e-12); }

// True when `near_skin` keeps every entry of a list of skin `list_skin`.
inline bool near_keeps_all(double near_skin, double list_skin) { return near_skin <= 0.0 || near_skin >= list_skin; }

// True when near was not chosen from this build of the list, or for another configured
// near skin.
bool near_outdated(const NearList& near, const VerletList& list, double near_skin);

// Chooses the near entries of `list` at the particles' current positions (ghosts included)
// with near skin `near_skin`, and zeroes the springs of the entries left out. list_ref: the
// real grains' positions at the list's build (for `drift`); requested: the configured near
// skin it stands for (near_skin >= requested: the pair loop widens it in fast flows,
// solver/soft_sphere/neighbor_update.cpp).
// `split`: which rows each thread takes (row_share.hpp); the same near list on any. The list
// has a row per real grain of p (as built from them).
void choose_near(NearList& near, VerletList& list, const Particles& p, const std::vector<Vec3>& list_ref,
                 double near_skin, double list_skin, double requested, int threads = 1,
                 std::span<const std::uint32_t> split = {});

// Writes the near entries' springs back into list.shear if they are ahead of it, each
// thread those of its rows (row_share.hpp).
void store_springs(NearList& near, VerletList& list, int threads = 1, std::span<const std::uint32_t> split = {});

// Copies the near entries' dashpot coefficients from the Verlet list's (PairDamping::gamma_n).
void gather_damping(NearList& near, const std::vector<double>& gamma_n, int threads = 1,
                    std::span<const std::uint32_t> split = {});

}  // namespace granflow
