#pragma once
// Grain state as structure-of-arrays, double precision.
//
// Hot arrays (touched every step by the force loop and the integrator) are kept apart
// from bookkeeping (id, glued flag), so a loop streams only what it reads. Arrays are
// indexed by a plain integer; the order is the cell-sorted order of the last sort, and
// `id` is the grain's permanent name across sorts, restarts and output.
//
// Grains [0, n_real) are the simulated grains; [n_real, size()) are ghost grains,
// periodic images refreshed from their owner every step (see neighbor/ghosts.hpp).
// Glued grains have inv_mass = inv_inertia = 0: no force moves them and they count as
// infinite mass in a contact (m_eff = moving grain's mass), as SPEC.md §3 asks. They keep
// their velocity: zero for an immobile bumpy wall, imposed for a velocity-driven one.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "granflow/core/vec3.hpp"

namespace granflow {

struct Particles {
  // hot: kinematics and the forces on them
  std::vector<Vec3> pos;          // centre, <d>
  std::vector<Vec3> vel;          // sqrt(g<d>)
  std::vector<Vec3> omega;        // angular velocity, sqrt(g/<d>)
  std::vector<Vec3> force;        // m g
  std::vector<Vec3> torque;       // m g <d>
  std::vector<double> radius;     // <d>
  std::vector<double> inv_mass;   // 1/m, 0 for glued grains
  std::vector<double> inv_inertia;  // 1/I with I = (2/5) m r^2, 0 for glued grains
  // bookkeeping
  std::vector<double> mass;       // m (kept for glued grains too, for output)
  std::vector<std::uint32_t> id;  // permanent grain id
  std::vector<std::uint8_t> glued;  // 0 free, 1 glued to a wall, 2 + b member of World::bodies[b] (state/loaded_body.hpp)
  std::vector<std::uint32_t> ghost_owner;  // for ghost k: index of its owner, size() - n_real entries
  std::size_t n_real = 0;

  std::size_t size() const { return pos.size(); }

  // Appends a real grain at rest (must be called before any ghost exists).
  void add(std::uint32_t grain_id, const Vec3& p, double r, double density, bool is_glued);
  // Drops ghosts: the arrays hold exactly the real grains afterwards.
  void clear_ghosts();
  // Keeps the real grains whose keep[i] is true, in order (ghosts must be cleared).
  void keep_only(const std::vector<bool>& keep);
  // Reorders the real grains: new index k holds old grain order[k] (ghosts must be cleared).
  void permute(const std::vector<std::uint32_t>& order);
  // Resizes all per-grain arrays (used by the checkpoint reader before filling them).
  void resize(std::size_t n);
};

// Mass of a sphere of diameter d at the density rho = 6 m / (pi <d>^3): m = rho pi d^3 / 6.
double sphere_mass(double radius, double density);
// Reference density of the reduced units: a grain of diameter <d> has mass m.
double reduced_density();

}  // namespace granflow
