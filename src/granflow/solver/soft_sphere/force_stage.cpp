#include "granflow/solver/soft_sphere/force_stage.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <thread>

#include <omp.h>

#include "granflow/solver/soft_sphere/integrator.hpp"
#include "granflow/solver/soft_sphere/neighbor_update.hpp"
#include "granflow/solver/soft_sphere/overlap_check.hpp"
#include "granflow/solver/soft_sphere/pair_damping.hpp"
#include "granflow/solver/soft_sphere/pair_batch.hpp"
#include "granflow/solver/soft_sphere/threading.hpp"

namespace granflow {

namespace {

// Tracks the largest overlap seen in this evaluation (for the thermo log and the guard).
void note_overlap(ContactStats& s, double delta, std::uint32_t grain_id, std::uint32_t index) {
  ++s.contacts;
  if (delta > s.max_overlap) {
    s.max_overlap = delta;
    s.max_overlap_grain = grain_id;
    s.max_overlap_index = index;
  }
}

// Merges per-thread statistics in thread order (ties go to the lower thread: deterministic).
void merge(ContactStats& into, const ContactStats& s) {
  into.contacts += s.contacts;
  if (s.max_overlap > into.max_overlap) {
    into.max_overlap = s.max_overlap;
    into.max_overlap_grain = s.max_overlap_grain;
    into.max_overlap_index = s.max_overlap_index;
  }
}

// One thread range of list rows and where its reactions on other grains go.
struct RowRange {
  std::uint32_t begin;   // first row
  std::uint32_t end;     // one past the last row: grains [begin, end) are written directly
  std::uint32_t window;  // spill slots of real grains [end, end + window); ghosts follow
};

// Gravity on the grains of a range (the first force the stage writes on them).
void apply_gravity(World& w, const RowRange& r) {
  Particles& p = w.particles;
  for (std::uint32_t i = r.begin; i < r.end; ++i) {
    p.force[i] = p.mass[i] * w.gravity;
    p.torque[i] = {};
  }
}

// Where range r adds the reaction on grain j: its own slot when r owns j, else its spill
// slot (real grains past the range's rows, then the ghosts).
struct ReactionSink {
  Vec3* force;
  Vec3* torque;
  Vec3* spill_force;
  Vec3* spill_torque;
  RowRange r;
  std::uint32_t n_real;

  void add(std::uint32_t j, const Vec3& f, const Vec3& t) const {
    const bool direct = j < r.end;
    const std::uint32_t slot = direct ? j : (j < n_real ? j - r.end : j - n_real + r.window);
    (direct ? force : spill_force)[slot] += f;
    (direct ? torque : spill_torque)[slot] += t;
  }
};

// Evaluates the batch and adds its forces in the order its contacts were found (the order
// of a contact-by-contact loop, so the sums round alike), then empties it.
void flush(PairBatch& b, const World& w, const ReactionSink& sink, Vec3* shear, ContactStats& stats) {
  apply_contact_law(b, w.contact, w.dt);
  for (std::size_t m = 0; m < b.count; ++m) {
    const std::uint32_t i = b.i[m];
    const Vec3 f{b.fx[m], b.fy[m], b.fz[m]};
    sink.force[i] += f;
    sink.torque[i] -= Vec3{b.tix[m], b.tiy[m], b.tiz[m]};
    sink.add(b.j[m], -f, -Vec3{b.tjx[m], b.tjy[m], b.tjz[m]});
    shear[b.entry[m]] = {b.xix[m], b.xiy[m], b.xiz[m]};
    note_overlap(stats, b.delta[m], w.particles.id[i], i);
  }
  b.count = 0;
}

// Grain–grain contacts of the rows of range r: forces on grains [r.begin, r.end) summed
// straight into the particle arrays, on other real grains and on ghosts into the spill.
// Only the near entries of the rows are checked (neighbor/near_list.hpp), in chunks of up
// to kCheckChunk consecutive entries across rows (overlap_check.hpp); the contact law runs
// on batches of contacts (pair_batch.hpp).
void pair_rows(World& w, const RowRange& r, ThreadSpill& spill, ContactStats& stats_out) {
  ContactStats stats;  // on the stack: adjacent per-thread slots would share a cache line
  PairBatch batch;     // on the stack, ~16.6 KB: nothing allocated per step
  const Particles& p = w.particles;
  NearList& near = w.near;
  const ListColumns list{near.first.data(), near.neighbor.data(), near.touched.data(), near.shear.data(),
                         near.gamma_n.data()};
  const ReactionSink sink{w.particles.force.data(), w.particles.torque.data(), spill.force.data(),
                          spill.torque.data(), r, static_cast<std::uint32_t>(p.n_real)};
  const std::uint32_t end = near.row_start[r.end];
  for (std::uint32_t k = near.row_start[r.begin]; k < end; k += kCheckChunk) {
    if (batch.count > PairBatch::kSlots - kCheckChunk) flush(batch, w, sink, list.shear, stats);
    check_chunk(w.simd, batch, p, list, k, std::min(kCheckChunk, end - k));
  }
  flush(batch, w, sink, list.shear, stats);
  merge(stats_out, stats);
}

// Splits the list rows into contiguous thread ranges of about equal cost; redone only
// after a list rebuild. An entry in contact costs the contact law, a near one out of
// contact only a distance check, one beyond the near reach nothing (the loop does not see
// it): weights 5, 1 and 0, roughly their measured ratio. A row itself costs 4 (its grain's
// state, gravity, the chunk and batch bookkeeping): without it the dilute top's range took
// 19 % longer than the dense bottom's on the bench state, with it the two are within 1 %
// (docs/performance.md, "Two threads on Zen 1"); and 3 more for the grain's kick and wall
// contacts, since the split-phase stage overlaps those with the other range's rows (7
// against 4: +0.8 % on two threads, 2 and 10 slower; "A split-phase force stage"; the
// rounding of every run on 2 or more ranges changed with it). The near reach of the weights is
// fixed at the default near skin, not read from World::near_skin: the split fixes how
// forces are grouped into the spill buffers, hence their rounding, and the near skin must
// not change results. (Grains are sorted by
// cell, z slowest, so the dense bottom and the dilute top would otherwise land on
// different threads.) Contact is judged at the reference positions of the build, so a
// restarted run, which rebuilds the same list from them, makes the same split: the split
// fixes how forces are grouped into the spill buffers, hence their rounding.
constexpr double kCostReach = 0.02;  // <d>
constexpr double kContactCost = 5.0;
constexpr double kNearCost = 1.0;
constexpr double kRowCost = 7.0;

// The ghosts of each range's grains (ThreadScratch::range_ghosts), each range's ascending.
void group_ghosts_by_range(World& w) {
  ThreadScratch& s = w.scratch;
  const Particles& p = w.particles;
  const std::size_t ranges = s.row_split.size() - 1;
  const std::size_t ghosts = p.size() - p.n_real;
  const auto range_of_grain = [&s](std::uint32_t o) {
    return static_cast<std::size_t>(std::upper_bound(s.row_split.begin(), s.row_split.end(), o) - s.row_split.begin()) - 1;
  };
  s.ghost_start.assign(ranges + 1, 0);
  for (std::size_t g = 0; g < ghosts; ++g) ++s.ghost_start[range_of_grain(p.ghost_owner[g]) + 1];
  for (std::size_t t = 0; t < ranges; ++t) s.ghost_start[t + 1] += s.ghost_start[t];
  s.range_ghosts.resize(ghosts);
  std::vector<std::uint32_t> next(s.ghost_start.begin(), s.ghost_start.end() - 1);
  for (std::size_t g = 0; g < ghosts; ++g) s.range_ghosts[next[range_of_grain(p.ghost_owner[g])]++] = static_cast<std::uint32_t>(g);
}

// The grains of each range whose forces take another range's rows, for the split-phase
// stage (ThreadScratch::waits): those in a lower range's spill window (which that range's
// rows also read), and the owners of ghosts that another range's rows reach.
void mark_waits(World& w) {
  ThreadScratch& s = w.scratch;
  const Particles& p = w.particles;
  const VerletList& list = w.list;
  const std::size_t ranges = s.row_split.size() - 1;
  s.waits.assign(ranges, RangeWaits{});
  if (ranges < 2) return;
  const auto n_real = static_cast<std::uint32_t>(p.n_real);
  std::vector<std::uint8_t> waits(n_real, 0);
  std::uint32_t reach = 0;  // the end of the lower ranges' windows
  for (std::size_t t = 0; t < ranges; ++t) {
    for (std::uint32_t i = s.row_split[t]; i < std::min(reach, s.row_split[t + 1]); ++i) waits[i] = 1;
    reach = std::max(reach, s.spill_end[t]);
  }
  const auto range_of_grain = [&s](std::uint32_t o) {
    return static_cast<std::size_t>(std::upper_bound(s.row_split.begin(), s.row_split.end(), o) - s.row_split.begin()) - 1;
  };
  for (std::size_t t = 0; t < ranges; ++t)
    for (std::uint32_t k = list.row_start[s.row_split[t]]; k < list.row_start[s.row_split[t + 1]]; ++k) {
      const std::uint32_t j = list.neighbor[k];
      if (j < n_real) continue;
      const std::uint32_t owner = p.ghost_owner[j - n_real];
      if (range_of_grain(owner) != t) waits[owner] = 1;
    }
  for (std::size_t t = 0; t < ranges; ++t) {
    RangeWaits& rw = s.waits[t];
    for (std::uint32_t i = s.row_split[t]; i < s.row_split[t + 1]; ++i)
      if (waits[i]) rw.grains.push_back(i);
    for (std::uint32_t q = s.ghost_start[t]; q < s.ghost_start[t + 1]; ++q) {
      const std::uint32_t g = s.range_ghosts[q];
      (waits[p.ghost_owner[g]] ? rw.waiting_ghosts : rw.ready_ghosts).push_back(g);
    }
  }
}

void split_rows(World& w, std::size_t ranges) {
  ThreadScratch& s = w.scratch;
  const Particles& p = w.particles;
  if (s.split_for(w.rebuilds, ranges, p.size() - p.n_real)) return;
  const VerletList& list = w.list;
  const Vec3 period{w.domain.lx, 0.0, 0.0};
  const auto ref_of = [&](std::uint32_t j) {
    return j < p.n_real ? w.ref_pos[j] : w.ref_pos[p.ghost_owner[j - p.n_real]] - period;
  };
  const auto rows = static_cast<std::uint32_t>(p.n_real);
  std::vector<double> cost(rows + 1, 0.0);  // each row's cost, then the cumulative cost before each row
  if (ranges > 1) {
    // Rows on the threads (a fast flow rebuilds every few steps), each its rows of the last
    // split (row_share.hpp), summed in order after.
#pragma omp parallel num_threads(static_cast<int>(ranges))
    {
      const GrainRange g = grain_share(s, rows, omp_get_thread_num(), omp_get_num_threads());
      for (auto i = static_cast<std::uint32_t>(g.begin); i < g.end; ++i) {
        double c = kRowCost;
        for (std::uint32_t k = list.row_start[i]; k < list.row_start[i + 1]; ++k) {
          const std::uint32_t j = list.neighbor[k];
          const double rsum = p.radius[i] + p.radius[j];
          const double d2 = norm2(w.ref_pos[i] - ref_of(j));
          const double reach = rsum + kCostReach;
          c += d2 < rsum * rsum ? kContactCost : (d2 < reach * reach ? kNearCost : 0.0);
        }
        cost[i + 1] = c;
      }
    }
    for (std::uint32_t i = 0; i < rows; ++i) cost[i + 1] += cost[i];
  }
  s.row_split.assign(ranges + 1, rows);
  s.row_split[0] = 0;
  std::uint32_t row = 0;
  for (std::size_t t = 1; t < ranges; ++t) {
    const double target = cost[rows] * static_cast<double>(t) / static_cast<double>(ranges);
    while (row < rows && cost[row] < target) ++row;
    s.row_split[t] = row;
  }
  // The real grains each range reaches beyond its rows: the width of its spill window.
  s.spill_end.assign(ranges, 0);
  for (std::size_t t = 0; t < ranges; ++t) {
    std::uint32_t end = s.row_split[t + 1];
    for (std::uint32_t k = list.row_start[s.row_split[t]]; k < list.row_start[s.row_split[t + 1]]; ++k)
      if (list.neighbor[k] < rows) end = std::max(end, list.neighbor[k] + 1);
    s.spill_end[t] = end;
  }
  group_ghosts_by_range(w);
  mark_waits(w);
  s.split_rebuild = w.rebuilds;
  s.split_ghosts = p.size() - p.n_real;
}

RowRange range_of(const ThreadScratch& s, std::size_t t) {
  return {s.row_split[t], s.row_split[t + 1], s.spill_end[t] - s.row_split[t + 1]};
}

// Adds the spill buffers to the grains of range `into`: range by range in order, each
// range's window and then the slots of `ghosts` (ghosts of `into`'s grains, in
// range_ghosts' order), whose slot goes to the ghost's owner. A grain gets its additions in
// the order of one pass over all ranges (fixed rounding), and the thread of range `into`
// writes only its own grains.
void fold_spills(World& w, std::size_t into_range, const std::uint32_t* ghosts, std::size_t n_ghosts) {
  Particles& p = w.particles;
  ThreadScratch& s = w.scratch;
  const RowRange into = range_of(s, into_range);
  for (std::size_t t = 0; t < s.spill.size(); ++t) {
    const RowRange r = range_of(s, t);
    const ThreadSpill& sp = s.spill[t];
    const std::uint32_t begin = std::max(r.end, into.begin);
    const std::uint32_t end = std::min(r.end + r.window, into.end);
    for (std::uint32_t j = begin; j < end; ++j) {
      p.force[j] += sp.force[j - r.end];
      p.torque[j] += sp.torque[j - r.end];
    }
    for (std::size_t q = 0; q < n_ghosts; ++q) {
      const std::uint32_t g = ghosts[q];
      const std::uint32_t o = p.ghost_owner[g];
      p.force[o] += sp.force[r.window + g];
      p.torque[o] += sp.torque[r.window + g];
    }
  }
}

void fold_spills(World& w, std::size_t into_range) {
  const ThreadScratch& s = w.scratch;
  fold_spills(w, into_range, s.range_ghosts.data() + s.ghost_start[into_range],
              s.ghost_start[into_range + 1] - s.ghost_start[into_range]);
}

// fold_spills for the ghosts whose owner no other range adds to (RangeWaits::ready_ghosts),
// from the range's own spill alone: every other range's slot of such a ghost is +0.0, so
// adding +0.0 in its place, in the same order, gives the same bits without reading a
// buffer another thread may still be writing.
void fold_own_ghost_spills(World& w, std::size_t into_range, const std::vector<std::uint32_t>& ghosts) {
  Particles& p = w.particles;
  const ThreadScratch& s = w.scratch;
  const RowRange r = range_of(s, into_range);
  const ThreadSpill& sp = s.spill[into_range];
  for (std::size_t t = 0; t < s.spill.size(); ++t)
    for (const std::uint32_t g : ghosts) {
      const std::uint32_t o = p.ghost_owner[g];
      p.force[o] += t == into_range ? sp.force[r.window + g] : Vec3{};
      p.torque[o] += t == into_range ? sp.torque[r.window + g] : Vec3{};
    }
}

// Grain–wall contacts of one grain: each wall is a grain of infinite mass and radius
// (m_eff = m_i), the contact point again at lever arm a_i = r_i - f delta.
// Inlined into both callers: as a call it took ~5 % more instructions over the wall pass (callgrind).
[[gnu::always_inline]] inline void wall_contacts_of(World& w, std::uint32_t i, Vec3* wall_force, ContactStats& stats) {
  Particles& p = w.particles;
  const ContactModel& law = w.contact;
  const std::size_t nw = w.walls.size();
  for (std::size_t q = 0; q < nw; ++q) {
    const PlaneWall& wall = w.walls[q];
    Vec3& xi = w.wall_shear[i * nw + q];
    Vec3& on_grain = w.wall_contact_force[i * nw + q];
    const double delta = p.radius[i] - wall.gap(p.pos[i]);
    if (delta <= 0.0) {
      xi = {};
      on_grain = {};
      continue;
    }
    const Vec3& n = wall.normal;
    const double arm = p.radius[i] - law.lever_overlap_fraction * delta;
    const Vec3 v_rel = p.vel[i] - wall.velocity - cross(arm * p.omega[i], n);
    const ContactForce f = contact_force(law, n, delta, v_rel, law.normal.damping(p.mass[i]), wall.mu, w.dt, xi);
    p.force[i] += f.total;
    p.torque[i] -= arm * cross(n, f.tangential);
    wall_force[q] -= f.total;
    on_grain = f.total;
    note_overlap(stats, delta, p.id[i], i);
  }
}

// Chooses the wall candidates again when the list or a wall moved; the grains left out
// have no wall contact until then, so their wall history and wall force are zero.
void refresh_wall_candidates(World& w) {
  const Particles& p = w.particles;
  const std::size_t nw = w.walls.size();
  WallCandidates& c = w.scratch.wall;
  if (c.valid(w.rebuilds, p.n_real, w.walls, w.skin) && w.wall_contact_force.size() == p.n_real * nw) return;
  c.choose(p, w.ref_pos.size() == p.n_real ? w.ref_pos : p.pos, w.walls, w.skin, w.rebuilds);
  w.wall_shear.resize(p.n_real * nw);
  w.wall_contact_force.assign(p.n_real * nw, Vec3{});
  std::size_t next = 0;  // index into the ascending candidate list
  for (std::uint32_t i = 0; i < p.n_real; ++i) {
    if (next < c.grain.size() && c.grain[next] == i) {
      ++next;
      continue;
    }
    std::fill_n(w.wall_shear.begin() + static_cast<std::ptrdiff_t>(i * nw), nw, Vec3{});
  }
}

// Per-thread wall totals sit this many Vec3 apart: more than a cache line between the
// blocks of two threads, so summing them shares no line.
std::size_t wall_stride(std::size_t walls) { return walls + 4; }

// The wall contacts of the candidates among the grains of range r (its thread's grains).
void wall_contacts_of_range(World& w, const RowRange& r, Vec3* wall_force, ContactStats& stats) {
  const std::vector<std::uint32_t>& g = w.scratch.wall.grain;
  for (auto c = std::lower_bound(g.begin(), g.end(), r.begin); c != g.end() && *c < r.end; ++c)
    wall_contacts_of(w, *c, wall_force, stats);
}

// Everything of the stage before its parallel region: the near list and the damping
// brought up to date, the split, the wall candidates and the per-range buffers.
void prepare_ranges(World& w, int threads) {
  if (near_outdated(w.near, w.list, w.near_skin)) choose_near(w);
  if (refresh_pair_damping(w) || w.near.gamma_choice != w.near.choices)
    gather_damping(w.near, w.pair_damping.gamma_n, threads, w.scratch.row_split);
  w.near.springs_ahead = true;
  ThreadScratch& s = w.scratch;
  const auto ranges = static_cast<std::size_t>(threads);
  split_rows(w, ranges);
  refresh_wall_candidates(w);
  s.spill.resize(ranges);
  s.pair_stats.assign(ranges, ContactStats{});
  s.wall_stats.assign(ranges, ContactStats{});
  s.wall_partial.assign(ranges * wall_stride(w.walls.size()), Vec3{});
}

// One thread's part of the stage, inside its parallel region: each of its ranges its
// gravity and pair rows; a barrier; then into its grains the spills in order and their
// wall contacts. A thread touches the forces of its own grains only (threading.hpp,
// grain_share), so after this its grains' forces are final.
void forces_of_thread(World& w, std::size_t me, std::size_t team) {
  ThreadScratch& s = w.scratch;
  const Particles& p = w.particles;
  const std::size_t ranges = s.spill.size();
  const std::size_t ghosts = p.size() - p.n_real;
  // Range t is done by thread t mod team size: OpenMP may grant a smaller team
  // (OMP_THREAD_LIMIT, OMP_DYNAMIC), and every range must still be computed.
  for (std::size_t t = me; t < ranges; t += team) {
    const RowRange r = range_of(s, t);
    s.spill[t].force.assign(r.window + ghosts, Vec3{});
    s.spill[t].torque.assign(r.window + ghosts, Vec3{});
    apply_gravity(w, r);
    pair_rows(w, r, s.spill[t], s.pair_stats[t]);
  }
#pragma omp barrier
  ContactStats wall_stats;
  Vec3* wall_force = s.wall_partial.data() + me * wall_stride(w.walls.size());
  for (std::size_t t = me; t < ranges; t += team) {
    const RowRange r = range_of(s, t);
    fold_spills(w, t);
    wall_contacts_of_range(w, r, wall_force, wall_stats);
  }
  s.wall_stats[me] = wall_stats;
}

// A pause in a spin-wait: lets the other hyperthread of a core on, and saves power.
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#endif
}

// Waits until every other range has finished its rows of this stage. It spins, as an
// OpenMP barrier does, then yields: with more threads than free cores (tests run side by
// side) a spinning thread would hold the core the thread it waits for needs.
void wait_for_other_rows(const ThreadScratch& s, std::size_t me) {
  const std::uint64_t stage = s.stage_count;
  for (std::size_t t = 0; t < s.rows_done.size(); ++t) {
    if (t == me) continue;
    for (int spins = 0; s.rows_done[t].stage.load(std::memory_order_acquire) < stage; ++spins) {
      if (spins < 4096) {
        cpu_relax();
      } else {
        std::this_thread::yield();
      }
    }
  }
}

// The wall contacts of range r's candidates that are (`waiting` false: are not) in the
// ascending list `waiting`; their forces on the walls go to a scratch total, which
// sum_wall_forces overwrites.
void wall_contacts_split(World& w, const RowRange& r, const std::vector<std::uint32_t>& waiting, bool of_waiting,
                         Vec3* wall_force, ContactStats& stats) {
  const std::vector<std::uint32_t>& g = w.scratch.wall.grain;
  auto next = waiting.begin();
  for (auto c = std::lower_bound(g.begin(), g.end(), r.begin); c != g.end() && *c < r.end; ++c) {
    while (next != waiting.end() && *next < *c) ++next;
    const bool waits = next != waiting.end() && *next == *c;
    if (waits == of_waiting) wall_contacts_of(w, *c, wall_force, stats);
  }
}

// The range's total force on each wall, summed over its candidates in ascending order, as
// wall_contacts_of_range sums it (a grain out of contact adds -(+0.0): no change), so that
// the order the split-phase stage took them in does not show in the totals' rounding.
void sum_wall_forces(const World& w, const RowRange& r, Vec3* wall_force) {
  const std::size_t nw = w.walls.size();
  std::fill(wall_force, wall_force + nw, Vec3{});
  const std::vector<std::uint32_t>& g = w.scratch.wall.grain;
  for (auto c = std::lower_bound(g.begin(), g.end(), r.begin); c != g.end() && *c < r.end; ++c)
    for (std::size_t q = 0; q < nw; ++q) wall_force[q] -= w.wall_contact_force[*c * nw + q];
}

// Kicks the grains of range r that are (`waiting` false: are not) in `waiting`, in runs.
void kick_split(World& w, const RowRange& r, const std::vector<std::uint32_t>& waiting, bool of_waiting,
                const NextDriftTest& test, KinematicsCheck& check) {
  if (of_waiting) {
    for (std::size_t k = 0; k < waiting.size();) {
      std::size_t e = k + 1;
      while (e < waiting.size() && waiting[e] == waiting[e - 1] + 1) ++e;
      kick_and_next_drift(w.particles, w.dt, test, waiting[k], waiting[e - 1] + 1, check);
      k = e;
    }
    return;
  }
  std::uint32_t from = r.begin;
  for (const std::uint32_t x : waiting) {
    kick_and_next_drift(w.particles, w.dt, test, from, x, check);
    from = x + 1;
  }
  kick_and_next_drift(w.particles, w.dt, test, from, r.end, check);
}

// The force stage and fused kick of thread `me` when its share is its range (a team of as
// many threads as ranges, more than one), split in two phases around a wait instead of a
// barrier. It sums gravity and its pair rows and flags them done; then, without waiting,
// folds, takes the wall contacts of and kicks its grains to which no other range adds (most
// of them); then waits for the other ranges' flags, and does the same for the rest
// (RangeWaits). With the barrier after the rows the faster thread idled while the slower
// finished its rows, and the slower at the region's end while the other kicked. Each grain
// gets its additions in the order forces_of_thread gives them, the ghosts are refreshed
// only after the wait (the other ranges' rows read them), and the two passes' checks and
// wall statistics are merged by grain index, so that a tie names the grain one pass would:
// the same bits.
KinematicsCheck forces_and_kick_split_phase(World& w, std::size_t me, const NextDriftTest& test) {
  const auto start = std::chrono::steady_clock::now();
  ThreadScratch& s = w.scratch;
  const Particles& p = w.particles;
  const std::size_t ghosts = p.size() - p.n_real;
  const RowRange r = range_of(s, me);
  s.spill[me].force.assign(r.window + ghosts, Vec3{});
  s.spill[me].torque.assign(r.window + ghosts, Vec3{});
  apply_gravity(w, r);
  pair_rows(w, r, s.spill[me], s.pair_stats[me]);
  s.rows_done[me].stage.store(s.stage_count, std::memory_order_release);

  const RangeWaits& waits = s.waits[me];
  ContactStats ready_walls, waiting_walls;
  Vec3* wall_force = s.wall_partial.data() + me * wall_stride(w.walls.size());
  KinematicsCheck ready_check, waiting_check;
  fold_own_ghost_spills(w, me, waits.ready_ghosts);
  wall_contacts_split(w, r, waits.grains, false, wall_force, ready_walls);
  kick_split(w, r, waits.grains, false, test, ready_check);

  const auto wait_from = std::chrono::steady_clock::now();
  wait_for_other_rows(s, me);
  const auto wait_to = std::chrono::steady_clock::now();
  fold_spills(w, me, waits.waiting_ghosts.data(), waits.waiting_ghosts.size());
  wall_contacts_split(w, r, waits.grains, true, wall_force, waiting_walls);
  kick_split(w, r, waits.grains, true, test, waiting_check);
  sum_wall_forces(w, r, wall_force);
  s.wall_stats[me] = merged_in_index_order(ready_walls, waiting_walls);
  const auto team = static_cast<int>(s.spill.size());
  refresh_share_ghosts(w, static_cast<int>(me), team);
  ThreadTiming& timing = s.timing[me];
  timing.in_stage += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  timing.waiting += std::chrono::duration<double>(wait_to - wait_from).count();
  return merged_in_index_order(ready_check, waiting_check);
}

// The fused stage's part of thread `me` otherwise (one thread, or a team smaller than the
// force ranges): forces_of_thread, then the kick of its share.
void fused_forces_and_kick_of_thread(World& w, int me, int team, const NextDriftTest& test,
                                     std::vector<KinematicsCheck>& slots) {
  forces_of_thread(w, static_cast<std::size_t>(me), static_cast<std::size_t>(team));
  // A smaller team than ranges (OMP_THREAD_LIMIT, OMP_DYNAMIC) kicks even shares, not
  // the ranges it summed: those grains' forces are final only once every thread is done.
  if (!shares_are_ranges(w.scratch, w.particles.n_real, team)) {
#pragma omp barrier
  }
  slots[static_cast<std::size_t>(me)] = kick_share_and_next_drift(w, test, me, team);
}

// The threads' statistics and wall forces, merged in thread order.
void merge_ranges(World& w) {
  const ThreadScratch& s = w.scratch;
  const std::size_t nw = w.walls.size();
  w.stats = {};
  for (const ContactStats& st : s.pair_stats) merge(w.stats, st);
  w.wall_force.assign(nw, Vec3{});
  for (std::size_t t = 0; t < s.wall_stats.size(); ++t) {
    for (std::size_t q = 0; q < nw; ++q) w.wall_force[q] += s.wall_partial[t * wall_stride(nw) + q];
    merge(w.stats, s.wall_stats[t]);
  }
}

}  // namespace

void step_forces(World& w) {
  const int threads = stage_threads(w.particles.n_real);
  prepare_ranges(w, threads);
#pragma omp parallel num_threads(threads)
  forces_of_thread(w, static_cast<std::size_t>(omp_get_thread_num()), static_cast<std::size_t>(omp_get_num_threads()));
  merge_ranges(w);
}

KinematicsCheck step_forces_and_kick(World& w) {
  assert(w.bodies.empty());
  const StageTimer timer(w.times.force_stage);
  const int threads = stage_threads(w.particles.n_real);
  prepare_ranges(w, threads);
  const NextDriftTest test = next_drift_test(w);
  std::vector<KinematicsCheck>& slots = kick_check_slots(w, threads);
  ThreadScratch& s = w.scratch;
  s.rows_done.resize(s.spill.size());
  s.timing.resize(s.spill.size());
  ++s.stage_count;
#pragma omp parallel num_threads(threads)
  {
    const int me = omp_get_thread_num();
    const int team = omp_get_num_threads();
    if (team > 1 && static_cast<std::size_t>(team) == s.spill.size()) {
      slots[static_cast<std::size_t>(me)] = forces_and_kick_split_phase(w, static_cast<std::size_t>(me), test);
    } else {
      fused_forces_and_kick_of_thread(w, me, team, test, slots);
    }
  }
  merge_ranges(w);
  return finish_next_drift(w, test, slots);
}

void compute_forces(World& w) {
  step_forces(w);
  store_springs(w.near, w.list);
}

}  // namespace granflow
