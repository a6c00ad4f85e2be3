#pragma once
// The grains that may touch a plane wall before the next Verlet-list rebuild.
//
// Most grains of a chute are far from the base and the sidewalls, and checking every grain
// against every wall each step cost 10 % of a step (docs/performance.md). The candidates are
// chosen at the reference positions of the list build: grain i is one if, for some wall q,
//
//   gap_q(x_i^ref) = n_q . x_i^ref - offset_q  <  r_i + skin.
//
// While the list is valid every grain is within skin/2 of x^ref, so a grain left out has
// gap_q(x_i) > r_i + skin/2 - (offset_q - offset_q^build), and it cannot touch wall q as long
// as the wall has advanced towards the grains by less than skin/2 since the candidates were
// chosen (a loaded top wall moves its plane: solver/soft_sphere/loaded_body_motion.cpp).
// Beyond that, or when a wall's normal changes, the candidates are chosen again.
// Glued grains never feel a wall (force_stage.cpp) and are left out.
#include <cstdint>
#include <vector>

#include "granflow/core/vec3.hpp"
#include "granflow/state/particles.hpp"
#include "granflow/state/wall.hpp"

namespace granflow {

struct WallCandidates {
  std::vector<std::uint32_t> grain;  // real grain indices, ascending
  std::vector<Vec3> normal;          // wall normals when chosen
  std::vector<double> offset;        // wall offsets when chosen, <d>
  std::uint64_t rebuild = ~std::uint64_t{0};  // World::rebuilds they were chosen for
  std::size_t n_real = 0;

  // True while the candidates still cover every possible wall contact.
  bool valid(std::uint64_t rebuilds, std::size_t n, const std::vector<PlaneWall>& walls, double skin) const;
  // Chooses the candidates from the reference positions ref (one per real grain).
  void choose(const Particles& p, const std::vector<Vec3>& ref, const std::vector<PlaneWall>& walls, double skin,
              std::uint64_t rebuilds);
};

}  // namespace granflow
