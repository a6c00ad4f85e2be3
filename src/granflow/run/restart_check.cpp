#include "granflow/run/restart_check.hpp"

#include <cmath>

#include <fmt/format.h>

#include "granflow/core/error.hpp"
#include "granflow/scene/chute.hpp"
#include "granflow/scene/from_lammps_data.hpp"
#include "granflow/solver/soft_sphere/time_step.hpp"

namespace granflow {

namespace {
void require_same(const char* key, double config_value, double checkpoint_value, const std::string& name) {
  const double tol = 1e-12 * std::max(std::abs(config_value), std::abs(checkpoint_value));
  if (!(std::abs(config_value - checkpoint_value) <= tol))  // NaN on either side differs too
    throw InputError(key, fmt::format("is {:.17g} in the config but {:.17g} in checkpoint {}; a restart "
                                      "continues the same physics",
                                      config_value, checkpoint_value, name));
}

// Index of the wall named `name`, or walls.size().
std::size_t wall_index(const World& w, std::string_view name) {
  for (std::size_t q = 0; q < w.walls.size(); ++q)
    if (w.walls[q].name == name) return q;
  return w.walls.size();
}

// The restitution the scene's contacts use (the shear cell has its own, shear_cell.en).
double scene_restitution(const SimulationSpec& spec) {
  return spec.run.scene == SceneKind::shear_cell ? spec.shear_cell.en : spec.contact.en;
}

void check_scene(const SimulationSpec& spec, const World& w, const std::string& name) {
  const bool shear = spec.run.scene == SceneKind::shear_cell;
  if (shear != !w.bodies.empty())
    throw InputError("run.scene", fmt::format("is \"{}\" in the config but checkpoint {} holds a {}; a restart "
                                              "continues the same scene",
                                              shear ? "shear_cell" : "chute", name,
                                              w.bodies.empty() ? "chute" : "shear cell"));
  // A run from a LAMMPS data file takes its grains from the file, not chute.n_grains. The
  // count is the config's record of the run (config.toml), so it must be the checkpoint's.
  if (shear || spec.input.lammps_data.empty()) {
    std::size_t flowing = 0;
    for (std::size_t i = 0; i < w.particles.n_real; ++i) flowing += w.particles.glued[i] == kFreeGrain ? 1 : 0;
    const std::size_t configured = shear ? spec.shear_cell.n_grains : spec.chute.n_grains;
    if (flowing != configured)
      throw InputError(shear ? "shear_cell.n_grains" : "chute.n_grains",
                       fmt::format("is {} in the config but checkpoint {} holds {} flowing grains; a restart "
                                   "continues the same grains",
                                   configured, name, flowing));
  }
  const double lx = shear ? spec.shear_cell.lx : spec.chute.lx;
  const double width = shear ? spec.shear_cell.width : spec.chute.width;
  // A run from a LAMMPS data file takes L_x from the file's box, not from chute.lx.
  if (shear || spec.input.lammps_data.empty()) require_same(shear ? "shear_cell.lx" : "chute.lx", lx, w.domain.lx, name);
  const std::size_t low = wall_index(w, "sidewall_low");
  if (low < w.walls.size()) {
    require_same("contact.mu_pw", spec.contact.mu_pw, w.walls[low].mu, name);
    require_same(shear ? "shear_cell.width (sidewall offset)" : "chute.width (sidewall offset)", -0.5 * width,
                 w.walls[low].offset, name);
  }
  if (!shear) {
    require_same("chute.theta_deg (gravity x)", chute_gravity(spec.chute.theta_deg).x, w.gravity.x, name);
    return;
  }
  const std::size_t base = wall_index(w, "base");
  if (base < w.walls.size())
    require_same("shear_cell.wall_velocity", spec.shear_cell.wall_velocity, w.walls[base].velocity.x, name);
  double flowing_mass = 0.0;
  for (std::size_t i = 0; i < w.particles.n_real; ++i)
    flowing_mass += w.particles.glued[i] == kFreeGrain ? w.particles.mass[i] : 0.0;
  require_same("shear_cell.top_mass (M / sum m)", spec.shear_cell.top_mass, w.bodies[0].mass / flowing_mass, name);
}
}  // namespace

void check_restart_matches(const SimulationSpec& spec, const World& w, const std::string& checkpoint_name) {
  check_scene(spec, w, checkpoint_name);
  const ContactModel expected =
      ContactModel::make(spec.contact.kn, scene_restitution(spec), spec.contact.kt_over_kn, spec.contact.mu_pp);
  require_same("contact.kn", spec.contact.kn, w.contact.normal.kn, checkpoint_name);
  require_same(spec.run.scene == SceneKind::shear_cell ? "shear_cell.en" : "contact.en", expected.en, w.contact.en,
               checkpoint_name);
  require_same("contact.kt_over_kn", expected.tangential.kt, w.contact.tangential.kt, checkpoint_name);
  require_same("contact.mu_pp", spec.contact.mu_pp, w.contact.mu_pp, checkpoint_name);
  require_same("contact.lever_arm (overlap fraction)", lever_overlap_fraction(spec.lever_arm),
               w.contact.lever_overlap_fraction, checkpoint_name);
  if (spec.run.method == Method::contact_dynamics) {
    require_same("contact_dynamics.dt", spec.contact_dynamics.dt, w.dt, checkpoint_name);
  } else {
    require_same("run.dt_divisor (dt)", shortest_collision_time(w) / spec.run.dt_divisor, w.dt, checkpoint_name);
  }
  if (spec.neighbor.skin_max > spec.neighbor.skin) {
    // a LAMMPS-data world's period was checked against the skins of the config it started with
    if (!period_clears_reach(w.particles, w.domain.lx, spec.neighbor.skin_max))
      throw InputError("neighbor.skin_max", fmt::format("{} is too large for the checkpoint's period {}: a grain would "
                                                        "see its own periodic image",
                                                        spec.neighbor.skin_max, w.domain.lx));
    if (!(w.skin >= spec.neighbor.skin && w.skin <= spec.neighbor.skin_max))
      throw InputError("neighbor.skin", fmt::format("the checkpoint's skin {:.17g} is outside [neighbor.skin, "
                                                    "neighbor.skin_max] = [{}, {}] of the config; a restart "
                                                    "continues the same physics",
                                                    w.skin, spec.neighbor.skin, spec.neighbor.skin_max));
  } else {
    require_same("neighbor.skin", spec.neighbor.skin, w.skin, checkpoint_name);
  }
  require_same("neighbor.sort_every", spec.neighbor.sort_every, w.sort_every, checkpoint_name);
}

}  // namespace granflow
