#include "granflow/neighbor/ghosts.hpp"

namespace granflow {

void create_ghosts(Particles& p, const std::vector<Vec3>& ref, const Domain& domain, double reach) {
  p.clear_ghosts();
  for (std::uint32_t i = 0; i < p.n_real; ++i)
    if (ref[i].x >= domain.lx - reach) p.ghost_owner.push_back(i);
  const std::size_t n = p.n_real + p.ghost_owner.size();
  p.resize(n);
  for (std::size_t g = p.n_real; g < n; ++g) {
    const std::uint32_t o = p.ghost_owner[g - p.n_real];
    p.radius[g] = p.radius[o];
    p.inv_mass[g] = p.inv_mass[o];
    p.inv_inertia[g] = p.inv_inertia[o];
    p.mass[g] = p.mass[o];
    p.id[g] = p.id[o];
    p.glued[g] = p.glued[o];
  }
  refresh_ghosts(p, domain);
}

namespace {
// Ghost g (an index past n_real) takes its owner's kinematics, shifted by one period.
void copy_from_owner(Particles& p, std::size_t g, const Vec3& shift) {
  const std::uint32_t o = p.ghost_owner[g - p.n_real];
  p.pos[g] = p.pos[o] - shift;
  p.vel[g] = p.vel[o];
  p.omega[g] = p.omega[o];
}
}  // namespace

void refresh_ghosts(Particles& p, const Domain& domain) { refresh_ghosts(p, domain, 0, p.n_real); }

void refresh_ghosts(Particles& p, const Domain& domain, std::size_t begin, std::size_t end) {
  const Vec3 shift{domain.lx, 0.0, 0.0};
  for (std::size_t g = p.n_real; g < p.size(); ++g) {
    const std::uint32_t o = p.ghost_owner[g - p.n_real];
    if (o >= begin && o < end) copy_from_owner(p, g, shift);
  }
}

void refresh_listed_ghosts(Particles& p, const Domain& domain, const std::uint32_t* ghosts, std::size_t count) {
  const Vec3 shift{domain.lx, 0.0, 0.0};
  for (std::size_t q = 0; q < count; ++q) copy_from_owner(p, p.n_real + ghosts[q], shift);
}

}  // namespace granflow
