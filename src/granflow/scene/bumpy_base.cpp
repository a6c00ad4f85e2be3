#include "granflow/scene/bumpy_base.hpp"

#include <cmath>

#include <fmt/format.h>

#include "granflow/core/error.hpp"
#include "granflow/core/step_count.hpp"
#include "granflow/scene/chute_walls.hpp"
#include "granflow/scene/lattice_insertion.hpp"
#include "granflow/solver/soft_sphere/step.hpp"
#include "granflow/solver/soft_sphere/time_step.hpp"

namespace granflow {

namespace {

World make_pour_world(const ChuteSpec& chute, const ContactSpec& contact, Rng& rng) {
  World w;
  w.domain.lx = chute.lx;
  w.walls = chute_walls(chute, contact);
  w.gravity = {0.0, 0.0, -1.0};
  w.contact = ContactModel::make(chute.base.pour_kn, chute.base.pour_en, contact.kt_over_kn, contact.mu_pp);
  const auto n = static_cast<std::size_t>(std::ceil(chute.base.pour_layers * chute.lx * chute.width));
  const LatticeRegion region{chute.lx, chute.width, 0.0, chute.d_min, chute.d_max};
  insert_on_lattice(w.particles, n, region, 0.1, 0, rng);
  return w;
}

}  // namespace

Particles make_bumpy_base(const ChuteSpec& chute, const ContactSpec& contact, int dt_divisor, Rng& rng,
                          const std::string& table, const StopRequest* stop) {
  World w = make_pour_world(chute, contact, rng);
  w.dt = shortest_collision_time(w) / dt_divisor;
  const double pour_steps = std::ceil(chute.base.pour_time / w.dt);
  if (!(pour_steps <= kMaxRunSteps))
    throw InputError(table + ".pour_time",
                     fmt::format("{} is {:.6g} steps of the pour's dt = {:.6g} (from {}.pour_kn = {}): more than 2^53, "
                                 "the most a run can count exactly",
                                 chute.base.pour_time, pour_steps, w.dt, table, chute.base.pour_kn));
  try {
    prepare(w);
    const auto steps = static_cast<std::uint64_t>(pour_steps);
    for (std::uint64_t s = 0; s < steps; ++s) {
      throw_if_stop_requested(stop);
      step(w, SafetyLimits{});
    }
  } catch (const BlowUpError& e) {
    throw InputError(table, fmt::format("the pour of the bumpy wall blew up under its own guard (the default "
                                        "[safety] limits, whatever the config's): {}; its grains need a stiffer "
                                        "{}.pour_kn (now {}) for their size, or a shorter step (run.dt_divisor)",
                                        e.what(), table, chute.base.pour_kn));
  }

  Particles& p = w.particles;
  p.clear_ghosts();
  std::vector<bool> touching(p.n_real);
  for (std::size_t i = 0; i < p.n_real; ++i) touching[i] = p.pos[i].z - p.radius[i] < chute.base.glue_gap;
  p.keep_only(touching);

  Particles base;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    const Vec3 at{w.domain.wrap_x(p.pos[i].x), p.pos[i].y, p.pos[i].z};
    base.add(static_cast<std::uint32_t>(i), at, p.radius[i], reduced_density(), true);
  }
  return base;
}

}  // namespace granflow
