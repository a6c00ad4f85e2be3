#pragma once
// The flat walls of the shear cell, in this order:
//   0 "base"           the plane z = 0 under the bumpy bottom, moving with it at (V, 0, 0),
//                      friction mu_pp: like the chute's base it stands for more wall grains,
//                      so no grain falls through a gap of the glued layer;
//   1 "sidewall_low"   y = -W/2, friction mu_pw;
//   2 "sidewall_high"  y = +W/2, friction mu_pw;
//   3 "top"            the plane behind the bumpy top, normal -z, friction mu_pp. It is
//                      named after the top body (World::bodies[0]), so it moves with it
//                      and the grains' force on it counts in the body's force
//                      (solver/soft_sphere/loaded_body_motion.hpp): no grain escapes
//                      through the top (only a grain that slipped through the glued layer
//                      meets it).
// Indices 0-2 are those of the chute (scene/chute_walls.hpp); observers find the
// sidewalls by name.
#include <vector>

#include "granflow/scene/chute_spec.hpp"
#include "granflow/scene/shear_cell_spec.hpp"
#include "granflow/state/wall.hpp"

namespace granflow {

inline constexpr const char* kShearCellTopName = "top";

// z_top: height of the top plane, <d>.
std::vector<PlaneWall> shear_cell_walls(const ShearCellSpec& cell, const ContactSpec& contact, double z_top);

}  // namespace granflow
