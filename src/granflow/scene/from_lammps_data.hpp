#pragma once
// A chute world whose grains come from a LAMMPS data file ([input] lammps_data,
// docs/lammps.md) instead of the pour and the lattice: the config sets the walls (W),
// gravity (theta), the contact law and the neighbour search as for any run; the file
// sets the grains and the periodic length L_x = xhi - xlo.
#include <string>

#include "granflow/io/lammps_data.hpp"
#include "granflow/run/run_spec.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

// ContactModel::lever_overlap_fraction of a LeverArm choice.
double lever_overlap_fraction(LeverArm arm);

// Grains in file order: atom id k becomes grain id k - 1, radius = diameter / 2, mass
// sphere_mass(radius, density), glued when the atom type is in spec.input.glued_types.
// x is shifted by -xlo (a no-op for granflow's own exports, whose xlo is 0). dt =
// t_c / run.dt_divisor from these grains. Throws InputError naming source:line for a grain
// outside the sidewalls and naming source for a box too short for the grains.
// Also an InputError naming input.glued_types for a type the file does not declare, and
// source:line for an atom faster than safety.max_speed.
World build_from_lammps_data(const SimulationSpec& spec, const LammpsData& data, const std::string& source);

// Once the start's forces are evaluated (prepare): throws InputError naming source:line
// of the atom with the largest overlap, with another grain or a wall, when it exceeds the
// blow-up guard's (safety.max_overlap of the smallest diameter; two atoms at one place
// overlap by a whole diameter). The guard would otherwise stop the first step and write
// this very state as the last good one.
void check_lammps_start(const World& w, const LammpsData& data, const SafetyLimits& limits, const std::string& source);

}  // namespace granflow
