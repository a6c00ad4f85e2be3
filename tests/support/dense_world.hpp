#pragma once
// A dense, frictional, sheared packing of 4000 grains between walls, periodic in x: enough
// grains for the threaded path (kMinGrainsForThreads), many lasting contacts, and ghosts
// across the period. The first 200 grains (the bottom layer) are glued.
#include "granflow/core/rng.hpp"
#include "granflow/solver/soft_sphere/time_step.hpp"
#include "world_builder.hpp"

namespace granflow::test {

inline World dense_world() {
  World w = make_world(1.0e5, 0.7, 0.5);
  w.domain.lx = 20.0;
  w.gravity = {0.3, 0.0, -1.0};
  add_wall(w, "base", {0, 0, 1}, 0.0, 0.5);
  add_wall(w, "low", {0, 1, 0}, -5.0, 0.5);
  add_wall(w, "high", {0, -1, 0}, -5.0, 0.5);
  Rng rng(5);
  const double a = 0.97;  // lattice spacing below the largest diameter: contacts from step 0
  for (int k = 0; k < 4000; ++k) {
    const Vec3 at{(k % 20 + 0.5) * 1.0, ((k / 20) % 10 - 4.5) * a, 0.5 + (k / 200) * a};
    const Vec3 v{rng.normal() * 0.3 + 0.05 * at.z, rng.normal() * 0.3, rng.normal() * 0.3};
    add_grain(w, 0.5 * rng.uniform(0.9, 1.0), at, v, {}, k < 200);
  }
  w.dt = shortest_collision_time(w) / 50.0;
  return w;
}

}  // namespace granflow::test
