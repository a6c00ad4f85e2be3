#include "granflow/scene/shear_cell.hpp"

#include <algorithm>

#include "granflow/core/rng.hpp"
#include "granflow/scene/bumpy_base.hpp"
#include "granflow/scene/lattice_insertion.hpp"
#include "granflow/scene/neighbor_settings.hpp"
#include "granflow/scene/shear_cell_walls.hpp"
#include "granflow/solver/soft_sphere/time_step.hpp"

namespace granflow {

namespace {

// The pour of a bumpy wall is the chute's, in a box of the shear cell's size.
ChuteSpec pour_box(const ShearCellSpec& cell) {
  ChuteSpec c;
  c.lx = cell.lx;
  c.width = cell.width;
  c.d_min = cell.d_min;
  c.d_max = cell.d_max;
  c.base = cell.walls;
  return c;
}

double highest_surface(const Particles& p) {
  double top = 0.0;
  for (std::size_t i = 0; i < p.n_real; ++i) top = std::max(top, p.pos[i].z + p.radius[i]);
  return top;
}

// A wall grain that leaves a slot narrower than the largest grain between itself and a
// sidewall would, moving past the sidewall (the bottom along x, the top along z), wedge a
// grain held by the sidewall's friction into that slot: a locked configuration that soft
// contacts resolve only with overlaps ~0.1 <d> (seen in the small example, at the bottom
// and under the falling top). Such a grain is moved in y against the sidewall instead.
double away_from_slots(double y, double r, double width, double d_max) {
  const double low_gap = y - r + 0.5 * width;
  const double high_gap = 0.5 * width - (y + r);
  if (low_gap > 0.0 && low_gap < d_max) return y - low_gap;
  if (high_gap > 0.0 && high_gap < d_max) return y + high_gap;
  return y;
}

void add_bottom(World& w, const Particles& layer, const ShearCellSpec& cell) {
  for (std::size_t i = 0; i < layer.n_real; ++i) {
    const double r = layer.radius[i];
    const Vec3 at{layer.pos[i].x, away_from_slots(layer.pos[i].y, r, cell.width, cell.d_max), layer.pos[i].z};
    w.particles.add(static_cast<std::uint32_t>(w.particles.n_real), at, r, reduced_density(), true);
    w.particles.vel.back() = {cell.wall_velocity, 0.0, 0.0};
  }
}

// Mirrors the poured layer (glued against z = 0 from above) so that it hangs below the
// plane z = z_top, and makes it body 0.
void add_top(World& w, const Particles& layer, const ShearCellSpec& cell, double z_top) {
  for (std::size_t i = 0; i < layer.n_real; ++i) {
    const double y = away_from_slots(layer.pos[i].y, layer.radius[i], cell.width, cell.d_max);
    const Vec3 at{layer.pos[i].x, y, z_top - layer.pos[i].z};
    w.particles.add(static_cast<std::uint32_t>(w.particles.n_real), at, layer.radius[i], reduced_density(), true);
    w.particles.glued.back() = body_flag(0);
  }
}

LoadedBody top_body(const World& w, double top_mass) {
  const Particles& p = w.particles;
  double flowing_mass = 0.0;
  for (std::size_t i = 0; i < p.n_real; ++i) flowing_mass += p.glued[i] == kFreeGrain ? p.mass[i] : 0.0;
  LoadedBody b;
  b.name = kShearCellTopName;
  b.axis = {0.0, 0.0, 1.0};
  b.mass = top_mass * flowing_mass;
  b.applied_force = b.mass * dot(w.gravity, b.axis);
  return b;
}

}  // namespace

World build_shear_cell(const SimulationSpec& spec, const StopRequest* stop) {
  const ShearCellSpec& cell = spec.shear_cell;
  Rng rng(spec.run.seed);
  World w;
  w.domain.lx = cell.lx;
  w.gravity = {0.0, 0.0, -1.0};
  w.contact = ContactModel::make(spec.contact.kn, cell.en, spec.contact.kt_over_kn, spec.contact.mu_pp);
  apply_neighbor_settings(w, spec.neighbor);

  const ChuteSpec box = pour_box(cell);
  const Particles bottom = make_bumpy_base(box, spec.contact, spec.run.dt_divisor, rng, "shear_cell.walls", stop);
  const Particles top = make_bumpy_base(box, spec.contact, spec.run.dt_divisor, rng, "shear_cell.walls", stop);
  add_bottom(w, bottom, cell);
  const LatticeRegion region{cell.lx, cell.width, highest_surface(bottom), cell.d_min, cell.d_max};
  const double lattice_top = insert_on_lattice(w.particles, cell.n_grains, region, cell.initial_speed,
                                               static_cast<std::uint32_t>(w.particles.n_real), rng);
  const double z_top = lattice_top + cell.top_gap + highest_surface(top);
  add_top(w, top, cell, z_top);
  w.walls = shear_cell_walls(cell, spec.contact, z_top);
  w.bodies.push_back(top_body(w, cell.top_mass));

  w.dt = shortest_collision_time(w) / spec.run.dt_divisor;
  return w;
}

}  // namespace granflow
