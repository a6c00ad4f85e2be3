#include "granflow/neighbor/wall_candidates.hpp"

namespace granflow {

bool WallCandidates::valid(std::uint64_t rebuilds, std::size_t n, const std::vector<PlaneWall>& walls,
                           double skin) const {
  if (rebuild != rebuilds || n_real != n || offset.size() != walls.size()) return false;
  for (std::size_t q = 0; q < walls.size(); ++q) {
    if (!(walls[q].normal == normal[q])) return false;
    // Strict: a wall advanced by exactly skin/2 could meet a grain that moved skin/2.
    if (!(walls[q].offset - offset[q] < 0.5 * skin)) return false;
  }
  return true;
}

void WallCandidates::choose(const Particles& p, const std::vector<Vec3>& ref, const std::vector<PlaneWall>& walls,
                            double skin, std::uint64_t rebuilds) {
  grain.clear();
  for (std::uint32_t i = 0; i < p.n_real; ++i) {
    if (p.glued[i]) continue;
    bool near = false;
    for (const PlaneWall& wall : walls) near = near || wall.gap(ref[i]) < p.radius[i] + skin;
    if (near) grain.push_back(i);
  }
  normal.clear();
  offset.clear();
  for (const PlaneWall& wall : walls) {
    normal.push_back(wall.normal);
    offset.push_back(wall.offset);
  }
  rebuild = rebuilds;
  n_real = p.n_real;
}

}  // namespace granflow
