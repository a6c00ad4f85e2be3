#pragma once
// The loaded bodies of a world (state/loaded_body.hpp) under soft-sphere MD: the same
// velocity Verlet as the grains (integrator.hpp), along the body's one free axis a:
//
//   V(t+dt/2) = V(t) + (dt/2) F(t)/M,   Z(t+dt) = Z(t) + dt V(t+dt/2),
//   V(t+dt)   = V(t+dt/2) + (dt/2) F(t+dt)/M,
//
// with F = F_applied + F_contact and F_contact = a . sum_k (f_k - m_k g) over the member
// grains k: the force stage leaves f_k = m_k g + (contacts on k) on every grain, glued or
// not, and the members' own weight is already in F_applied = -M g (M is the body's whole
// mass). A flat wall whose name equals the body's name (body_wall(), the plane behind the shear
// cell's bumpy top, scene/shear_cell_walls.hpp) is part of the body: it moves with it (its
// offset, and its PlaneWall::velocity = V a, which the dashpot sees), and the grains'
// force on it (World::wall_force) counts in F_contact.
// Member grains have 1/m = 0, so the grain kicks leave their velocity alone; they are
// given V a before each drift and after each kick, so they drift with the body and the
// contact law sees their true velocity.
#include "granflow/state/world.hpp"

namespace granflow {

// F_contact of every body from the forces just computed (call after compute_forces).
void sum_body_forces(World& w);
// V += h (F_applied + F_contact) / M for every body; then the members' velocities.
void kick_bodies(World& w, double h);
// Z += dt V for every body: its displacement and its wall (members drift with the grains).
void drift_bodies(World& w);

}  // namespace granflow
