#pragma once
// A small shear cell spec (SPEC.md §2 at test size): 150 grains in a 6 × 4 cell, bottom
// at V = 1.5, loaded top of M̃ = 0.5, soft k_n = 1e4 so that it builds and runs in a
// fraction of a second. Tests override what they need.
#include "granflow/scene/shear_cell.hpp"

namespace granflow::test {

inline SimulationSpec small_shear_cell() {
  SimulationSpec s;
  s.run.scene = SceneKind::shear_cell;
  s.contact.kn = 1.0e4;
  s.contact.mu_pw = 0.3;
  ShearCellSpec& c = s.shear_cell;
  c.n_grains = 150;
  c.lx = 6.0;
  c.width = 4.0;
  c.wall_velocity = 1.5;
  c.top_mass = 0.5;
  c.initial_speed = 2.0;
  c.walls.pour_layers = 1.5;
  c.walls.pour_time = 4.0;
  return s;
}

}  // namespace granflow::test
