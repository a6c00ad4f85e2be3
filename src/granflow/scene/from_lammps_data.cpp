#include "granflow/scene/from_lammps_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include <fmt/format.h>

#include "granflow/core/error.hpp"
#include "granflow/scene/chute.hpp"
#include "granflow/scene/chute_walls.hpp"
#include "granflow/scene/neighbor_settings.hpp"
#include "granflow/solver/soft_sphere/step.hpp"
#include "granflow/solver/soft_sphere/time_step.hpp"

namespace granflow {

double lever_overlap_fraction(LeverArm arm) { return arm == LeverArm::full_radius ? 0.0 : 0.5; }

World build_from_lammps_data(const SimulationSpec& spec, const LammpsData& data, const std::string& source) {
  World w;
  w.domain.lx = data.hi.x - data.lo.x;
  w.walls = chute_walls(spec.chute, spec.contact);
  w.gravity = chute_gravity(spec.chute.theta_deg);
  w.contact = ContactModel::make(spec.contact.kn, spec.contact.en, spec.contact.kt_over_kn, spec.contact.mu_pp);
  w.contact.lever_overlap_fraction = lever_overlap_fraction(spec.lever_arm);
  apply_neighbor_settings(w, spec.neighbor);

  const auto& glued_types = spec.input.glued_types;
  // A listed type the file does not declare is a mistake (the base would move), except
  // the default [2] on a file of one type, which simply has no glued grains.
  if (glued_types != InputSpec{}.glued_types)
    for (const int t : glued_types)
      if (t < 1 || static_cast<std::size_t>(t) > data.atom_types)
        throw InputError("input.glued_types", fmt::format("type {} is not one of the {} atom types of {}", t,
                                                          data.atom_types, source));
  const double half_width = 0.5 * spec.chute.width;
  double d_max = 0.0;
  bool any_mobile = false;
  Particles& p = w.particles;
  for (const LammpsAtom& a : data.atoms) {
    const double r = 0.5 * a.diameter;
    if (!(std::abs(a.pos.y) < half_width)) {
      throw InputError(fmt::format("{}:{}", source, a.line),
                       fmt::format("atom {} at y = {} lies outside the sidewalls at y = +-{} (chute.width = {})", a.id,
                                   a.pos.y, half_width, spec.chute.width));
    }
    if (!(norm(a.vel) <= spec.safety.max_speed))
      throw InputError(fmt::format("{}:{}", source, a.velocity_line),
                       fmt::format("atom {} moves at {} sqrt(g<d>), beyond safety.max_speed = {}", a.id, norm(a.vel),
                                   spec.safety.max_speed));
    const bool glued = std::find(glued_types.begin(), glued_types.end(), a.type) != glued_types.end();
    const Vec3 pos = data.lo.x == 0.0 ? a.pos : Vec3{a.pos.x - data.lo.x, a.pos.y, a.pos.z};
    p.add(static_cast<std::uint32_t>(a.id - 1), pos, r, a.density, glued);
    // Kept for glued grains too: a glued grain's velocity enters its contacts' damping, in
    // LAMMPS (fix freeze keeps v) as here.
    p.vel.back() = a.vel;
    p.omega.back() = a.omega;
    d_max = std::max(d_max, a.diameter);
    any_mobile = any_mobile || !glued;
  }
  if (!any_mobile) throw InputError(source, "every grain is glued (input.glued_types): nothing would move");
  // The ghost layer needs a grain's periodic image beyond its interaction range on both
  // sides (the same bound validate_spec puts on chute.lx).
  const double min_lx = 3.0 * (d_max + std::max(spec.neighbor.skin, spec.neighbor.skin_max));
  if (!(w.domain.lx > min_lx)) {
    throw InputError(source, fmt::format("the box is {} long along x (xhi - xlo); it must exceed 3 * (largest diameter "
                                         "{} + the largest of neighbor.skin and neighbor.skin_max) = {} so that no "
                                         "grain sees its own periodic image",
                                         w.domain.lx, d_max, min_lx));
  }
  w.dt = shortest_collision_time(w) / spec.run.dt_divisor;
  return w;
}

void check_lammps_start(const World& w, const LammpsData& data, const SafetyLimits& limits, const std::string& source) {
  double r_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < w.particles.n_real; ++i) r_min = std::min(r_min, w.particles.radius[i]);
  const double limit = overlap_limit(limits, r_min);
  if (!(w.stats.max_overlap > limit)) return;
  const std::int64_t id = static_cast<std::int64_t>(w.stats.max_overlap_grain) + 1;  // grain id = atom id - 1
  const auto atom = std::find_if(data.atoms.begin(), data.atoms.end(), [&](const LammpsAtom& a) { return a.id == id; });
  const std::string where = atom == data.atoms.end() ? source : fmt::format("{}:{}", source, atom->line);
  throw InputError(where, fmt::format("atom {} overlaps another grain or a wall by {:.6g} <d>, beyond the blow-up "
                                      "guard's safety.max_overlap = {} x d_min ({:.6g}): two atoms at one place, or an "
                                      "atom inside the base or a sidewall",
                                      id, w.stats.max_overlap, limits.max_overlap_fraction, limit));
}

}  // namespace granflow
