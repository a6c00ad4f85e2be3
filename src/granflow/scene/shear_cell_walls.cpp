#include "granflow/scene/shear_cell_walls.hpp"

namespace granflow {

std::vector<PlaneWall> shear_cell_walls(const ShearCellSpec& cell, const ContactSpec& contact, double z_top) {
  const double half = 0.5 * cell.width;
  return {
      PlaneWall{"base", {0.0, 0.0, 1.0}, 0.0, contact.mu_pp, {cell.wall_velocity, 0.0, 0.0}},
      PlaneWall{"sidewall_low", {0.0, 1.0, 0.0}, -half, contact.mu_pw, {}},
      PlaneWall{"sidewall_high", {0.0, -1.0, 0.0}, -half, contact.mu_pw, {}},
      PlaneWall{kShearCellTopName, {0.0, 0.0, -1.0}, -z_top, contact.mu_pp, {}},
  };
}

}  // namespace granflow
