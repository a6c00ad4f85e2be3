#pragma once
// What a shear cell is (SPEC.md §2, paper §2.2), as plain data with the paper's defaults.
// io/config.cpp fills it from the [shear_cell] table; validate_spec() checks it;
// build_shear_cell() (scene/shear_cell.hpp) makes the world. Lengths in <d>.
#include <cstddef>

#include "granflow/scene/chute_spec.hpp"

namespace granflow {

struct ShearCellSpec {
  std::size_t n_grains = 10000;  // flowing grains N
  double lx = 20.0;              // periodic length along x, <d>
  double width = 10.0;           // gap W between the sidewalls at y = +-W/2, <d>
  double d_min = 0.9;            // diameters uniform in [d_min, d_max], <d> (paper: 0.9-1.1)
  double d_max = 1.1;
  // Restitution of every contact of the shear cell (replaces contact.en, which is the
  // chute's 0.88). The paper's contact dynamics has e = 0; a spring-dashpot needs e_n > 0
  // (ln e_n in the damping), and as e_n -> 0 its damping only tends to the critical value,
  // so a small e_n is the MD counterpart of perfectly inelastic grains. The paper (and
  // Rajchenbach 2000) notes that e barely matters in dense flows with enduring contacts.
  double en = 0.1;
  double wall_velocity = 1.0;  // V~ = V / sqrt(g<d>), the bottom wall's velocity along x
  double top_mass = 2.0;       // M~ = M / (N m): top wall mass over the flowing grains' mass (paper: 0.2, 2)
  double initial_speed = 5.0;  // rms speed of the initial random velocities, sqrt(g<d>)
  double top_gap = 0.5;        // clearance between the insertion lattice and the top wall, <d>
  // Both bumpy walls are made the way of the chute's base (scene/bumpy_base.hpp): grains
  // poured onto a plane and glued where they touch it; the top one is a second pour,
  // mirrored in z.
  BumpyBaseSpec walls;
};

}  // namespace granflow
