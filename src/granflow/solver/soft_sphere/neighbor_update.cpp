#include "granflow/solver/soft_sphere/neighbor_update.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "granflow/neighbor/ghosts.hpp"
#include "granflow/solver/soft_sphere/threading.hpp"

namespace granflow {

namespace {

// Reorders real grains by the cell of their position, and their wall history with them.
void sort_by_cell(World& w) {
  Particles& p = w.particles;
  w.grid.build(p.pos, neighbor_cutoff(w.particles, w.skin), 2 * p.n_real + 64);
  const auto& cell = w.grid.point_cell();
  std::vector<std::uint32_t> order(p.n_real);
  std::iota(order.begin(), order.end(), 0u);
  std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return cell[a] < cell[b]; });
  p.permute(order);
  const std::size_t nw = w.walls.size();
  std::vector<Vec3> shear(w.wall_shear.size());
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::size_t q = 0; q < nw; ++q) shear[k * nw + q] = w.wall_shear[order[k] * nw + q];
  w.wall_shear.swap(shear);
}

// The list built from the reference positions (the real grains' positions must equal them
// already); ghosts start there too. Every neighbour pass gives each thread the rows of the
// force stage's split (neighbor/row_share.hpp).
void make_ghosts_and_list(World& w) {
  Particles& p = w.particles;
  create_ghosts(p, w.ref_pos, w.domain, neighbor_cutoff(w.particles, w.skin));
  w.list.build(p, w.skin, w.grid, stage_threads(p.n_real), w.scratch.row_split, w.simd);
}

// The same, with the springs of `history` (any order) put back.
void build_list(World& w, const std::vector<HistoryRecord>& history) {
  make_ghosts_and_list(w);
  restore_history(w.list, w.particles, history, stage_threads(w.particles.n_real), w.scratch.row_split);
}

// Wraps the real grains' positions into the periodic cell and takes them as the list's
// reference, each thread its own grains.
void wrap_and_take_reference(World& w) {
  Particles& p = w.particles;
  w.ref_pos.resize(p.n_real);
#pragma omp parallel num_threads(stage_threads(p.n_real))
  {
    const GrainRange g = grain_share(w.scratch, p.n_real, omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t i = g.begin; i < g.end; ++i) {
      p.pos[i].x = w.domain.wrap_x(p.pos[i].x);
      w.ref_pos[i] = p.pos[i];
    }
  }
}

// True when some real grain is farther than sqrt(limit2) from its position in `ref`.
bool moved_beyond(const World& w, const std::vector<Vec3>& ref, double limit2) {
  const Particles& p = w.particles;
  bool moved = false;
#pragma omp parallel reduction(|| : moved) num_threads(stage_threads(p.n_real))
  {
    const GrainRange g = grain_share(w.scratch, p.n_real, omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t i = g.begin; i < g.end && !moved; ++i) moved = norm2(p.pos[i] - ref[i]) > limit2;
  }
  return moved;
}

// The ghosts' kinematics from their owners, each thread its share's owners.
void refresh_ghosts_threaded(World& w) {
  Particles& p = w.particles;
  if (p.size() == p.n_real) return;
#pragma omp parallel num_threads(stage_threads(p.n_real))
  refresh_share_ghosts(w, omp_get_thread_num(), omp_get_num_threads());
}

// Which of the two lists the motion since they were made has outdated.
struct Staleness {
  bool list = false;  // some grain moved more than skin/2 since the list's build
  bool near = false;  // some grain moved more than near_skin/2 since the near list's choice
};

// True when some grain moved more than near_skin/2 since the near list's choice: what the
// last kick found, when it tested (NearList::moved), else a pass over the positions.
bool near_moved(const World& w) {
  if (w.near.moved >= 0) return w.near.moved == 1;
  return moved_beyond(w, w.near.ref_pos, near_moved_limit2(w.near.skin));
}

// One pass over the positions on most steps: while the near list holds, a grain has moved
// at most drift + near_skin/2 since the list's build (near_list.hpp), so the list's own
// pass is needed only when that bound reaches skin/2 or the near list is chosen again. The
// list is rebuilt on exactly the steps a pass of its own would rebuild it.
Staleness staleness(const World& w) {
  const Particles& p = w.particles;
  if (w.ref_pos.size() != p.n_real) return {true, true};
  if (near_outdated(w.near, w.list, w.near_skin) || w.near.ref_pos.size() != p.n_real) return {needs_rebuild(w), true};
  if (near_keeps_all(w.near.skin, w.skin)) return {needs_rebuild(w), false};
  if (near_moved(w)) return {needs_rebuild(w), true};
  // a relative margin of 1e-12 covers the rounding of the bound
  const bool bounded = w.near.drift + 0.5 * w.near.skin <= 0.5 * w.skin * (1.0 - 1e-12);
  return {!bounded && needs_rebuild(w), false};
}
}  // namespace

void refresh_share_ghosts(World& w, int me, int team) {
  Particles& p = w.particles;
  const ThreadScratch& s = w.scratch;
  const std::size_t ghosts = p.size() - p.n_real;
  if (ghosts == 0) return;
  const auto t = static_cast<std::size_t>(me);
  const auto ranges = static_cast<std::size_t>(team);
  // split_rows made the lists with the split, for this list's ghosts (force_stage.cpp)
  if (s.split_for(w.rebuilds, ranges, ghosts) && s.row_split.back() == p.n_real) {
    refresh_listed_ghosts(p, w.domain, s.range_ghosts.data() + s.ghost_start[t], s.ghost_start[t + 1] - s.ghost_start[t]);
    return;
  }
  const GrainRange g = grain_share(s, p.n_real, me, team);
  refresh_ghosts(p, w.domain, g.begin, g.end);
}

bool needs_rebuild(const World& w) {
  const Particles& p = w.particles;
  if (w.ref_pos.size() != p.n_real) return true;
  return moved_beyond(w, w.ref_pos, 0.25 * w.skin * w.skin);
}

namespace {

// The near skin of a choice: the configured one, or wider in a fast flow. A near list lasts
// until some grain has moved half its skin, so at a few hundredths of <d> a fast flow (the
// quick chutes at low wall friction, with grains at ~0.025 <d> a step) chose it again every
// step, and a choice, a pass over the whole Verlet list, costs about what checking all of it
// does. So the skin is widened to what the fastest grain of the last step needs to go
// near_lifetime steps. Beyond half the list's skin the near list is the whole list: a near
// list that wide would save few entries, and its displacement test would add a pass over
// the positions to the list's own every step (the bound of staleness() fails). A widened
// list narrows at its next choice, a whole one at the next build. Any near skin gives the
// same results.
// The skin a list needs to last `steps` steps: it is stale once a grain has gone skin/2,
// and the fastest grain of the last step, at its speed, goes that far in that many steps.
double skin_lasting(const World& w, double steps) { return 2.0 * steps * w.max_speed * w.dt; }

double near_skin_for(const World& w) {
  if (near_keeps_all(w.near_skin, w.skin)) return w.near_skin;
  const double travel = skin_lasting(w, w.near_lifetime);
  if (travel > 0.5 * w.skin) return w.skin;
  return std::max(w.near_skin, travel);
}

// The skin of the next list (World::skin_max): one lasting rebuild_steps steps, within bounds.
double next_skin(const World& w) {
  if (!(w.skin_max > w.skin_base)) return w.skin;
  return std::clamp(skin_lasting(w, w.rebuild_steps), w.skin_base, w.skin_max);
}

}  // namespace

void choose_near(World& w) {
  choose_near(w.near, w.list, w.particles, w.ref_pos, near_skin_for(w), w.skin, w.near_skin,
              stage_threads(w.particles.n_real), w.scratch.row_split);
}

void rebuild_neighbors(World& w) {
  Particles& p = w.particles;
  w.scratch.ghosts_refreshed = false;  // the ghosts are made again
  const int threads = stage_threads(p.n_real);
  store_springs(w.near, w.list, threads, w.scratch.row_split);
  const RowHistory history = collect_row_history(w.list, p, threads, w.scratch.row_split);
  w.skin = next_skin(w);
  p.clear_ghosts();
  wrap_and_take_reference(w);
  const bool sorts = w.sort_every > 0 && w.rebuilds % static_cast<std::uint64_t>(w.sort_every) == 0;
  if (sorts) {
    sort_by_cell(w);
    wrap_and_take_reference(w);  // the reference in the new order (the wrap changes nothing now)
  }
  make_ghosts_and_list(w);
  // After a sort the grains have new indices, and only the key table finds their records.
  if (sorts) {
    restore_history(w.list, p, history.records, threads, w.scratch.row_split);
  } else {
    restore_row_history(w.list, p, history, threads, w.scratch.row_split);
  }
  choose_near(w);
  ++w.rebuilds;
}

void rebuild_from_reference(World& w, const std::vector<HistoryRecord>& history) {
  Particles& p = w.particles;
  // `history` is the springs' truth: copies the near list may hold are of another list.
  w.near.springs_ahead = false;
  w.scratch.ghosts_refreshed = false;
  // The fastest grain's speed, as the last step's check found it (it sizes the next skin).
  // At step 0 no step has checked yet, and a fresh run starts from 0.
  double v2 = 0.0;
  if (w.step > 0)
    for (std::size_t i = 0; i < p.n_real; ++i) v2 = std::max(v2, norm2(p.vel[i]));
  w.max_speed = std::sqrt(v2);
  std::vector<Vec3> current(p.pos.begin(), p.pos.begin() + static_cast<std::ptrdiff_t>(p.n_real));
  std::copy(w.ref_pos.begin(), w.ref_pos.end(), p.pos.begin());
  build_list(w, history);
  std::copy(current.begin(), current.end(), p.pos.begin());
  refresh_ghosts(p, w.domain);
  choose_near(w);
}

void update_neighbors(World& w) {
  Staleness stale;
  {
    const StageTimer timer(w.times.neighbor_tests);
    stale = staleness(w);
    w.near.moved = -1;
    const bool ghosts_done = w.scratch.ghosts_refreshed;
    w.scratch.ghosts_refreshed = false;
    if (!stale.list && !ghosts_done) refresh_ghosts_threaded(w);
  }
  if (stale.list) {
    const StageTimer timer(w.times.list_rebuilds);
    rebuild_neighbors(w);
  } else if (stale.near) {
    const StageTimer timer(w.times.near_choices);
    choose_near(w);
    ++w.times.near_choice_count;
  }
}

}  // namespace granflow
