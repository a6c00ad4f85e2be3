#pragma once
// Small contact-dynamics scenes shared by the tests: a frictional square pyramid of equal
// spheres in a box (an FCC stack, every neighbour exactly touching), random dense clusters.
#include <cmath>
#include <cstdint>
#include <vector>

#include "../support/world_builder.hpp"
#include "granflow/core/rng.hpp"
#include "granflow/solver/contact_dynamics/cd_step.hpp"

namespace granflow::test {

// World with the CD defaults the tests use (the contact model only supplies mu_pp).
inline World cd_world(double mu_pp) {
  World w = make_world(1.0e4, 0.5, mu_pp);
  w.domain.lx = 1000.0;  // far away: no periodic images unless a test asks
  w.skin = 0.2;
  return w;
}

// Square pyramid of unit-diameter spheres, base n0 x n0 on the floor z = 0, layer k of
// (n0-k)^2 grains at height 0.5 + k/sqrt(2) in the hollows of layer k-1 (FCC (100) stack:
// each grain touches 4 below, 4 beside, 4 above). Box walls touch the base layer.
// Returns the number of grains.
inline std::size_t add_pyramid(World& w, int n0, int layers, double mu_floor, double mu_side) {
  add_wall(w, "floor", {0, 0, 1}, 0.0, mu_floor);
  add_wall(w, "x_low", {1, 0, 0}, 0.0, mu_side);
  add_wall(w, "x_high", {-1, 0, 0}, -static_cast<double>(n0), mu_side);
  add_wall(w, "y_low", {0, 1, 0}, 0.0, mu_side);
  add_wall(w, "y_high", {0, -1, 0}, -static_cast<double>(n0), mu_side);
  std::size_t count = 0;
  for (int k = 0; k < layers && k < n0; ++k) {
    const int n = n0 - k;
    const double z = 0.5 + k / std::sqrt(2.0);
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b) {
        add_grain(w, 0.5, {a + 0.5 + 0.5 * k, b + 0.5 + 0.5 * k, z});
        ++count;
      }
  }
  return count;
}

// Marks grain `id` as a member of body b (glued: no own mass in the solve).
inline void make_member(World& w, std::uint32_t id, std::size_t b) {
  Particles& p = w.particles;
  const std::size_t i = index_of(p, id);
  p.glued[i] = body_flag(b);
  p.inv_mass[i] = 0.0;
  p.inv_inertia[i] = 0.0;
}

// A periodic box (L_x = 7.5 for 7 columns) of random grains settling on a floor between
// sidewalls.
inline World periodic_heap(std::uint64_t seed, int columns = 7, int layers = 6) {
  World w = cd_world(0.5);
  w.domain.lx = 7.5 * columns / 7.0;
  add_wall(w, "floor", {0, 0, 1}, 0.0, 0.5);
  add_wall(w, "y_low", {0, 1, 0}, 0.0, 0.5);
  add_wall(w, "y_high", {0, -1, 0}, -4.0, 0.5);
  Rng rng(seed);
  for (int k = 0; k < layers; ++k)
    for (int a = 0; a < columns; ++a)
      for (int b = 0; b < 4; ++b) {
        const double r = 0.5 * rng.uniform(0.9, 1.1);
        add_grain(w, r, {a * 1.07 + 0.5, b + 0.5, 0.56 + 1.02 * k}, {0.3 * rng.normal(), 0.3 * rng.normal(), 0.0});
      }
  return w;
}

// A heap (periodic_heap(5, 14, 8)) after a few steps of the given order: its last step's
// contact set, lanes and solver velocities, to sweep from.
inline ContactDynamicsState settled_heap(CdOrder order, int steps = 6) {
  World w = periodic_heap(5, 14, 8);
  ContactDynamicsState st;
  cd_prepare(w, st);
  ContactDynamicsSettings s;
  s.order = order;
  s.max_iterations = 200;
  for (int k = 0; k < steps; ++k) cd_step(w, st, s);
  return st;
}

inline Vec3 total_momentum(const Particles& p) {
  Vec3 m;
  for (std::size_t i = 0; i < p.n_real; ++i) m += p.mass[i] * p.vel[i];
  return m;
}

}  // namespace granflow::test
