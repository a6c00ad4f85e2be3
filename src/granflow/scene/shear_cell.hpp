#pragma once
// The shear cell between sidewalls (SPEC.md §2, paper §2.2) as a function: spec in, world
// out, ready for prepare() and stepping. From the bottom up:
//   - the bumpy bottom: grains poured onto z = 0 and glued where they touch it (the chute's
//     base recipe, scene/bumpy_base.hpp), glued flag 1, all moving at (V, 0, 0): they keep
//     that velocity (1/m = 0), drift, and are wrapped into [0, L_x) at list rebuilds;
//   - N flowing grains on a lattice (scene/lattice_insertion.hpp) with random velocities
//     of rms shear_cell.initial_speed (a large kinetic energy, as in the paper);
//   - the bumpy top: a second pour, mirrored in z, placed top_gap above the lattice, made
//     the rigid body World::bodies[0] ("top", axis e_z, mass M = M~ sum m_i over the
//     flowing grains, applied force -M g), members flagged body_flag(0), at rest;
//   - the flat walls of scene/shear_cell_walls.hpp. Gravity (0, 0, -1).
// Grain ids: bottom grains first, then the flowing grains, then the top's members.
#include "granflow/core/stop_request.hpp"
#include "granflow/run/run_spec.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

// `stop`: a stop requested while the walls are poured throws StopRequested.
World build_shear_cell(const SimulationSpec& spec, const StopRequest* stop = nullptr);

}  // namespace granflow
