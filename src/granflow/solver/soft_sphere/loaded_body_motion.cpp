#include "granflow/solver/soft_sphere/loaded_body_motion.hpp"

#include <cassert>

namespace granflow {

namespace {
// Members move at V a (the body's wall is set with V): the contact law sees their true velocity.
void impose_member_velocities(World& w) {
  Particles& p = w.particles;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    const int b = body_of_flag(p.glued[i]);
    if (b >= 0) {
      assert(static_cast<std::size_t>(b) < w.bodies.size());
      const LoadedBody& body = w.bodies[static_cast<std::size_t>(b)];
      p.vel[i] = body.velocity * body.axis;
      p.omega[i] = {};
    }
  }
}
}  // namespace

void sum_body_forces(World& w) {
  if (w.bodies.empty()) return;
  const Particles& p = w.particles;
  // Summed straight into each body (grains in index order, then its plane): no per-step buffer.
  for (LoadedBody& body : w.bodies) body.contact_force = 0.0;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    const int b = body_of_flag(p.glued[i]);
    if (b < 0) continue;
    const auto k = static_cast<std::size_t>(b);
    assert(k < w.bodies.size());
    w.bodies[k].contact_force += dot(w.bodies[k].axis, p.force[i] - p.mass[i] * w.gravity);
  }
  for (std::size_t b = 0; b < w.bodies.size(); ++b) {
    const std::size_t q = body_wall(w, b);
    if (q < w.wall_force.size()) w.bodies[b].contact_force += dot(w.bodies[b].axis, w.wall_force[q]);
  }
}

void kick_bodies(World& w, double h) {
  if (w.bodies.empty()) return;
  for (std::size_t b = 0; b < w.bodies.size(); ++b) {
    const LoadedBody& body = w.bodies[b];
    set_body_velocity(w, b, body.velocity + h * (body.applied_force + body.contact_force) / body.mass);
  }
  impose_member_velocities(w);
}

void drift_bodies(World& w) {
  for (std::size_t b = 0; b < w.bodies.size(); ++b) displace_body(w, b, w.dt * w.bodies[b].velocity);
}

}  // namespace granflow
