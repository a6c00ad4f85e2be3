#include "granflow/measure/force_balance.hpp"

#include <string_view>

namespace granflow {

namespace {
enum class Role { base, sidewall, top };

Role role_of(const PlaneWall& wall) {
  const std::string_view name = wall.name;
  if (name == "base") return Role::base;
  if (name.starts_with("sidewall")) return Role::sidewall;
  return Role::top;
}
}  // namespace

ForceSample sample_forces(const World& w) {
  const Particles& p = w.particles;
  const std::size_t nw = w.walls.size();
  std::vector<Role> roles(nw);
  for (std::size_t q = 0; q < nw; ++q) roles[q] = role_of(w.walls[q]);
  ForceSample s;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    if (p.glued[i]) {
      (p.glued[i] == kGluedGrain ? s.base_x : s.top_x) -= p.force[i].x - p.mass[i] * w.gravity.x;
      continue;
    }
    s.gravity_x += p.mass[i] * w.gravity.x;
    for (std::size_t q = 0; q < nw; ++q) {
      const double fx = w.wall_contact_force[i * nw + q].x;
      (roles[q] == Role::base ? s.base_x : roles[q] == Role::sidewall ? s.sidewalls_x : s.top_x) += fx;
    }
  }
  if (!w.bodies.empty()) s.top_contact = w.bodies[0].contact_force;
  return s;
}

}  // namespace granflow
