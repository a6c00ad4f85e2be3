#include "granflow/run/dense_chute_state.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granflow/run/run_spec.hpp"
#include "granflow/scene/chute.hpp"
#include "granflow/solver/soft_sphere/step.hpp"
#include "granflow/solver/soft_sphere/time_step.hpp"

namespace granflow {

namespace {
void set_stiffness(World& w, double kn, const ContactSpec& c, int dt_divisor) {
  w.contact = ContactModel::make(kn, c.en, c.kt_over_kn, c.mu_pp);
  w.dt = shortest_collision_time(w) / dt_divisor;
}
}  // namespace

World make_dense_chute_state(const DenseChuteRecipe& recipe, std::ostream& log) {
  SimulationSpec spec;
  spec.run.seed = recipe.seed;
  spec.run.dt_divisor = recipe.dt_divisor;
  spec.chute.n_grains = recipe.n_grains;
  spec.chute.lx = recipe.lx;
  spec.chute.theta_deg = recipe.theta_deg;
  spec.chute.initial_speed = 0.5;
  spec.contact.kn = recipe.settle_kn;
  World w = build_chute(spec);
  prepare(w);
  const auto settle_steps = static_cast<std::uint64_t>(std::ceil(recipe.settle_time / w.dt));
  log << fmt::format("settling {} grains at k_n = {:g}: {} steps\n", recipe.n_grains, recipe.settle_kn, settle_steps);
  for (std::uint64_t s = 0; s < settle_steps; ++s) step(w, SafetyLimits{});
  for (double kn = recipe.settle_kn; kn < recipe.kn;) {
    kn = std::min(4.0 * kn, recipe.kn);
    set_stiffness(w, kn, spec.contact, recipe.dt_divisor);
    log << fmt::format("stiffening to k_n = {:g} (dt = {:.3g}): {} steps\n", kn, w.dt, recipe.steps_per_stiffening);
    for (int s = 0; s < recipe.steps_per_stiffening; ++s) step(w, SafetyLimits{});
  }
  const auto relax_steps = static_cast<std::uint64_t>(std::ceil(recipe.relax_time / w.dt));
  log << fmt::format("relaxing at k_n = {:g}: {} steps\n", w.contact.normal.kn, relax_steps);
  steps(w, relax_steps, SafetyLimits{});
  return w;
}

}  // namespace granflow
