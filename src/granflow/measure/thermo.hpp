#pragma once
// Global quantities of the flowing grains, one row of the thermo log.
#include <cstdint>
#include <string>

#include "granflow/state/world.hpp"

namespace granflow {

struct ThermoRow {
  std::uint64_t step = 0;
  double time = 0;             // sqrt(<d>/g)
  double kinetic_translational = 0;  // sum 1/2 m v^2 over mobile grains, m g <d>
  double kinetic_rotational = 0;     // sum 1/2 I omega^2, m g <d>
  double mean_vx = 0;          // mass-weighted mean streamwise velocity, sqrt(g<d>)
  double flow_rate = 0;        // mass flow rate through a cross-section x = const: sum m v_x / L_x, m sqrt(g/<d>)
  std::size_t contacts = 0;    // contacts with positive overlap (grain–grain and grain–wall)
  double max_overlap = 0;      // <d>
  // The loaded top wall (World::bodies[0]) of a shear cell; has_top false without one.
  bool has_top = false;
  double top_height = 0;        // z of the lowest member grain surface, <d>
  double top_velocity = 0;      // along its axis, sqrt(g<d>)
  double top_contact_force = 0; // grains' force on it along the axis, m g
  double top_load = 0;          // -applied force along the axis (its weight M g), m g
};

ThermoRow sample_thermo(const World& w);
// Lowest surface (z - r) of body b's member grains; +inf for a body without members.
double body_lowest_surface(const World& w, std::size_t b);
// with_top: the four top-wall columns (top_height, top_velocity, top_contact_force, top_load).
std::string thermo_csv_header(bool with_top = false);
std::string thermo_csv_line(const ThermoRow& r);

}  // namespace granflow
