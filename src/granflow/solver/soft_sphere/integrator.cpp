#include "granflow/solver/soft_sphere/integrator.hpp"

#include <algorithm>
#include <cmath>

#include <omp.h>

#include "granflow/solver/soft_sphere/loaded_body_motion.hpp"
#include "granflow/solver/soft_sphere/neighbor_update.hpp"
#include "granflow/solver/soft_sphere/threading.hpp"

namespace granflow {

namespace {
// Folds grain i's state (position x, velocity v, spin w) into a check. One probe carries
// both tests: v² plus zero times the other components is v² when all are finite and NaN
// when any is not (inf × 0 = NaN), so the common grain costs one comparison.
// Inlined: as a call, the values it takes went through the stack as 8-byte stores read
// back 16 bytes at a time, which the store buffer cannot forward (the fused kick pass,
// kick_share_and_next_drift, ran at half speed).
[[gnu::always_inline]] inline void inspect(KinematicsCheck& c, const Particles& p, std::size_t i, const Vec3& x,
                                           const Vec3& v, const Vec3& w) {
  c.min_radius = std::min(c.min_radius, p.radius[i]);
  const double v2 = norm2(v);
  const double probe = v2 + (norm2(w) + x.x + x.y + x.z) * 0.0;
  if (probe <= c.max_speed2) return;  // finite and not the fastest so far
  if (!std::isfinite(probe)) {
    if (c.finite) {
      c.fastest_grain = p.id[i];
      c.fastest_index = static_cast<std::uint32_t>(i);
    }
    c.finite = false;
    return;
  }
  c.max_speed2 = v2;
  if (c.finite) {
    c.fastest_grain = p.id[i];
    c.fastest_index = static_cast<std::uint32_t>(i);
  }
}

[[gnu::always_inline]] inline void inspect(KinematicsCheck& c, const Particles& p, std::size_t i) {
  inspect(c, p, i, p.pos[i], p.vel[i], p.omega[i]);
}

// Merges per-thread checks in thread order: the first non-finite grain wins, else the fastest.
void merge(KinematicsCheck& into, const KinematicsCheck& c) {
  into.min_radius = std::min(into.min_radius, c.min_radius);
  if (!into.finite) return;
  if (!c.finite) {
    const double r = into.min_radius;
    into = c;
    into.min_radius = std::min(r, c.min_radius);
    return;
  }
  if (c.max_speed2 > into.max_speed2) {
    into.max_speed2 = c.max_speed2;
    into.fastest_grain = c.fastest_grain;
    into.fastest_index = c.fastest_index;
  }
}

KinematicsCheck merged(const std::vector<KinematicsCheck>& slots) {
  KinematicsCheck all;
  bool moved = false;
  for (const KinematicsCheck& c : slots) {
    merge(all, c);
    moved = moved || c.moved_near;
  }
  all.moved_near = moved;
  return all;
}
}  // namespace

// The threads' checks of a kick, merged in thread order after its region: deterministic,
// and the shares are contiguous and in order, so the merge names the grain a single pass
// would (the first of the fastest; the split-phase stage of force_stage.cpp merges a
// thread's two passes by index, merged_in_index_order). A slot per thread in the scratch
// instead of an ordered merge inside the region: on Zen 5 that merge and its barrier made
// the kick pass on two threads of 15 194 grains 1.2x faster than on one, not 2x
// (docs/performance.md).
std::vector<KinematicsCheck>& kick_check_slots(World& w, int threads) {
  w.scratch.kick_checks.assign(static_cast<std::size_t>(threads), KinematicsCheck{});
  return w.scratch.kick_checks;
}

void half_kick_and_drift(World& w) {
  Particles& p = w.particles;
  const double h = 0.5 * w.dt;
  kick_bodies(w, h);
#pragma omp parallel num_threads(stage_threads(p.n_real))
  {
    const GrainRange g = grain_share(w.scratch, p.n_real, omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t i = g.begin; i < g.end; ++i) {
      p.vel[i] += (h * p.inv_mass[i]) * p.force[i];
      p.omega[i] += (h * p.inv_inertia[i]) * p.torque[i];
      p.pos[i] += w.dt * p.vel[i];
    }
  }
  w.near.moved = -1;  // moved without the near list's test
  w.scratch.ghosts_refreshed = false;
  drift_bodies(w);
}

KinematicsCheck half_kick(World& w) {
  Particles& p = w.particles;
  const double h = 0.5 * w.dt;
  kick_bodies(w, h);
  w.scratch.ghosts_refreshed = false;
  const int threads = stage_threads(p.n_real);
  std::vector<KinematicsCheck>& slots = kick_check_slots(w, threads);
#pragma omp parallel num_threads(threads)
  {
    KinematicsCheck c;  // thread-local: adjacent slots would share a cache line
    const GrainRange g = grain_share(w.scratch, p.n_real, omp_get_thread_num(), omp_get_num_threads());
    for (std::size_t i = g.begin; i < g.end; ++i) {
      p.vel[i] += (h * p.inv_mass[i]) * p.force[i];
      p.omega[i] += (h * p.inv_inertia[i]) * p.torque[i];
      inspect(c, p, i);
    }
    slots[static_cast<std::size_t>(omp_get_thread_num())] = c;
  }
  return merged(slots);
}

NextDriftTest next_drift_test(const World& w) {
  const NearList& near = w.near;
  NextDriftTest t;
  t.on = near.ref_pos.size() == w.particles.n_real && !near_keeps_all(near.skin, w.skin);
  t.ref = near.ref_pos.data();
  t.limit2 = near_moved_limit2(near.skin);
  return t;
}

void kick_and_next_drift(Particles& p, double dt, const NextDriftTest& test, std::size_t begin, std::size_t end,
                         KinematicsCheck& check) {
  const double h = 0.5 * dt;
  KinematicsCheck c = check;  // a local: through the reference, every store to p might alias it
  bool moved = false;
  for (std::size_t i = begin; i < end; ++i) {
    const Vec3 dv = (h * p.inv_mass[i]) * p.force[i];       // (dt/2) F(t)/m
    const Vec3 dw = (h * p.inv_inertia[i]) * p.torque[i];  // (dt/2) T(t)/I
    // the step's end: v(t) = v(t - dt/2) + (dt/2) F(t)/m
    Vec3 v = p.vel[i] + dv;
    Vec3 w_i = p.omega[i] + dw;
    Vec3 x = p.pos[i];
    inspect(c, p, i, x, v, w_i);
    // the next step's start: v(t + dt/2) = v(t) + (dt/2) F(t)/m, x(t + dt) = x(t) + dt v(t + dt/2)
    v += dv;
    w_i += dw;
    x += dt * v;
    p.vel[i] = v;
    p.omega[i] = w_i;
    p.pos[i] = x;
    if (test.on) moved |= norm2(x - test.ref[i]) > test.limit2;
  }
  c.moved_near = c.moved_near || moved;
  check = c;
}

KinematicsCheck kick_share_and_next_drift(World& w, const NextDriftTest& test, int me, int team) {
  KinematicsCheck c;  // thread-local: adjacent slots would share a cache line
  const GrainRange g = grain_share(w.scratch, w.particles.n_real, me, team);
  kick_and_next_drift(w.particles, w.dt, test, g.begin, g.end, c);
  // the ghosts of the grains just moved, while their lines are this core's: spares the
  // next step's neighbour update a pass and a parallel region
  refresh_share_ghosts(w, me, team);
  return c;
}

KinematicsCheck finish_next_drift(World& w, const NextDriftTest& test, const std::vector<KinematicsCheck>& slots) {
  const KinematicsCheck all = merged(slots);
  w.near.moved = test.on ? static_cast<int>(all.moved_near) : -1;
  w.scratch.ghosts_refreshed = true;
  return all;
}

}  // namespace granflow
