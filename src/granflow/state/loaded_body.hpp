#pragma once
// A rigid body made of glued grains that is free to translate along one axis only, under
// an applied force: the loaded top wall of the shear cell (SPEC.md §2–§3). Its member
// grains are the real grains with Particles::glued == body_flag(b) for body b of
// World::bodies; they move with the body and neither rotate nor move across the axis.
//
// Equation of motion along the axis a (unit): M dV/dt = F_applied + a . sum_k F_k, where
// F_k is the contact force of the flowing grains on member grain k. For the shear cell's
// top, a = e_z and F_applied = M g . e_z = -M g (its weight).
//
// In a soft-sphere contact a member grain counts as infinite mass (1/m = 0, like every
// glued grain): the damping sees m_eff = the flowing grain's mass, M >> m. The contact
// dynamics solver instead couples all the body's contacts through 1/M along the axis.
#include <cstdint>
#include <string>

#include "granflow/core/vec3.hpp"

namespace granflow {

struct LoadedBody {
  std::string name = "top";   // used in logs, output and checkpoints
  Vec3 axis{0.0, 0.0, 1.0};   // the one free direction, unit
  double mass = 0;            // M, m
  double applied_force = 0;   // external force along the axis (the weight: M g . axis), m g
  double velocity = 0;        // along the axis, sqrt(g<d>)
  double displacement = 0;    // along the axis since the body was built, <d>
  double contact_force = 0;   // grains' force on it along the axis, last evaluation, m g
};

// Particles::glued values: 0 a free grain, 1 a grain glued to an immobile or
// velocity-driven wall, body_flag(b) a member grain of LoadedBody b.
inline constexpr std::uint8_t kFreeGrain = 0;
inline constexpr std::uint8_t kGluedGrain = 1;
inline constexpr std::uint8_t body_flag(std::size_t b) { return static_cast<std::uint8_t>(2 + b); }
// The body a glued flag belongs to, or -1 when it is not a body member.
inline constexpr int body_of_flag(std::uint8_t flag) { return flag >= 2 ? static_cast<int>(flag) - 2 : -1; }

}  // namespace granflow
