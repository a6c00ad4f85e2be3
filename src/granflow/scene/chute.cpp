#include "granflow/scene/chute.hpp"

#include <cmath>
#include <numbers>

#include "granflow/core/rng.hpp"
#include "granflow/scene/bumpy_base.hpp"
#include "granflow/scene/chute_walls.hpp"
#include "granflow/scene/lattice_insertion.hpp"
#include "granflow/scene/neighbor_settings.hpp"
#include "granflow/solver/soft_sphere/time_step.hpp"

namespace granflow {

Vec3 chute_gravity(double theta_deg) {
  const double t = theta_deg * std::numbers::pi / 180.0;
  return {std::sin(t), 0.0, -std::cos(t)};
}

World build_chute(const SimulationSpec& spec, const StopRequest* stop) {
  const ChuteSpec& chute = spec.chute;
  Rng rng(spec.run.seed);
  World w;
  w.domain.lx = chute.lx;
  w.walls = chute_walls(chute, spec.contact);
  w.gravity = chute_gravity(chute.theta_deg);
  w.contact = ContactModel::make(spec.contact.kn, spec.contact.en, spec.contact.kt_over_kn, spec.contact.mu_pp);
  apply_neighbor_settings(w, spec.neighbor);

  w.particles = make_bumpy_base(chute, spec.contact, spec.run.dt_divisor, rng, "chute.base", stop);
  double base_top = 0.0;
  for (std::size_t i = 0; i < w.particles.n_real; ++i)
    base_top = std::max(base_top, w.particles.pos[i].z + w.particles.radius[i]);
  const LatticeRegion region{chute.lx, chute.width, base_top, chute.d_min, chute.d_max};
  const auto first_id = static_cast<std::uint32_t>(w.particles.n_real);
  insert_on_lattice(w.particles, chute.n_grains, region, chute.initial_speed, first_id, rng);

  w.dt = shortest_collision_time(w) / spec.run.dt_divisor;
  return w;
}

}  // namespace granflow
