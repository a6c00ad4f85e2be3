#include "granflow/measure/thermo.hpp"

#include <algorithm>
#include <limits>

#include <fmt/format.h>

namespace granflow {

ThermoRow sample_thermo(const World& w) {
  const Particles& p = w.particles;
  ThermoRow r;
  r.step = w.step;
  r.time = w.time;
  double mass = 0.0;
  double px = 0.0;
  for (std::size_t i = 0; i < p.n_real; ++i) {
    if (p.glued[i]) continue;
    const double inertia = 0.4 * p.mass[i] * p.radius[i] * p.radius[i];
    r.kinetic_translational += 0.5 * p.mass[i] * norm2(p.vel[i]);
    r.kinetic_rotational += 0.5 * inertia * norm2(p.omega[i]);
    mass += p.mass[i];
    px += p.mass[i] * p.vel[i].x;
  }
  r.mean_vx = mass > 0.0 ? px / mass : 0.0;
  r.flow_rate = px / w.domain.lx;
  r.contacts = w.stats.contacts;
  r.max_overlap = w.stats.max_overlap;
  if (!w.bodies.empty()) {
    const LoadedBody& top = w.bodies[0];
    r.has_top = true;
    r.top_height = body_lowest_surface(w, 0);
    r.top_velocity = top.velocity;
    r.top_contact_force = top.contact_force;
    r.top_load = -top.applied_force;
  }
  return r;
}

double body_lowest_surface(const World& w, std::size_t b) {
  const Particles& p = w.particles;
  double low = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < p.n_real; ++i)
    if (p.glued[i] == body_flag(b)) low = std::min(low, p.pos[i].z - p.radius[i]);
  return low;
}

std::string thermo_csv_header(bool with_top) {
  std::string h =
      "# units: time sqrt(<d>/g); energies m g <d>; velocity sqrt(g<d>); flow_rate m sqrt(g/<d>); overlap <d>\n";
  if (with_top)
    h += "# top wall: top_height z of its lowest grain surface <d>; top_velocity sqrt(g<d>); top_contact_force "
         "(grains on it, +z) and top_load (its weight M g) m g: they balance on average in a steady state\n";
  h += "step,time,kinetic_translational,kinetic_rotational,mean_vx,flow_rate,contacts,max_overlap";
  h += with_top ? ",top_height,top_velocity,top_contact_force,top_load\n" : "\n";
  return h;
}

std::string thermo_csv_line(const ThermoRow& r) {
  return fmt::format("{},{:.10g},{:.10g},{:.10g},{:.10g},{:.10g},{},{:.6g}", r.step, r.time,
                     r.kinetic_translational, r.kinetic_rotational, r.mean_vx, r.flow_rate, r.contacts,
                     r.max_overlap) +
         (r.has_top ? fmt::format(",{:.10g},{:.10g},{:.10g},{:.10g}\n", r.top_height, r.top_velocity,
                                  r.top_contact_force, r.top_load)
                    : std::string("\n"));
}

}  // namespace granflow
