#include "granflow/solver/soft_sphere/step.hpp"

#include <cmath>

#include "granflow/core/error.hpp"
#include "granflow/solver/soft_sphere/force_stage.hpp"
#include "granflow/solver/soft_sphere/integrator.hpp"
#include "granflow/solver/soft_sphere/loaded_body_motion.hpp"
#include "granflow/solver/soft_sphere/neighbor_update.hpp"

namespace granflow {

void prepare(World& w) {
  w.wall_shear.resize(w.particles.n_real * w.walls.size());
  rebuild_neighbors(w);
  // F(t = 0) is evaluated with dt = 0: a contact present at the start has no elastic
  // tangential displacement yet, and the first step must not advance it twice (LAMMPS's
  // setup does the same).
  const double dt = w.dt;
  w.dt = 0.0;
  compute_forces(w);
  sum_body_forces(w);
  w.dt = dt;
}

namespace {

// The step's stages after the first half-kick and drift; `fuse`: end with the next step's
// first half-kick and drift as well.
void finish_step(World& w, const SafetyLimits& limits, bool fuse) {
  update_neighbors(w);
  KinematicsCheck kin;
  if (fuse) {
    kin = step_forces_and_kick(w);
  } else {
    step_forces(w);
    sum_body_forces(w);
    kin = half_kick(w);
  }
  w.max_speed = std::sqrt(kin.max_speed2);
  ++w.step;
  w.time += w.dt;
  if (auto problem = find_blowup(w, kin, limits)) throw BlowUpError(*problem);
}

}  // namespace

void step(World& w, const SafetyLimits& limits) { steps(w, 1, limits); }

// The step loop keeps the near entries' springs beside the near list; whatever reads the
// Verlet list's after a run of steps finds them written back (neighbor/near_list.hpp).
// On a blow-up too: the checkpoint of the guard reads them.
void steps(World& w, std::uint64_t n, const SafetyLimits& limits) {
  if (n == 0) return;
  const bool fuse = w.bodies.empty();
  half_kick_and_drift(w);
  try {
    for (std::uint64_t k = 1; k < n; ++k) {
      finish_step(w, limits, fuse);
      if (!fuse) half_kick_and_drift(w);
    }
    finish_step(w, limits, false);
  } catch (...) {
    store_springs(w.near, w.list);
    w.scratch.ghosts_refreshed = false;  // whatever comes next moves grains without the kick
    throw;
  }
  store_springs(w.near, w.list);
}

}  // namespace granflow
