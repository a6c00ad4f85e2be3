#include "granflow/scene/lattice_insertion.hpp"

#include <cmath>
#include <stdexcept>

namespace granflow {

double insert_on_lattice(Particles& p, std::size_t count, const LatticeRegion& region, double rms_speed,
                         std::uint32_t first_id, Rng& rng) {
  // Lattice spacing a little above the largest diameter; along x an integer number of
  // sites per period so the periodic images are spaced alike.
  const double a = 1.05 * region.d_max;
  const double sites_x = std::floor(region.lx / a);
  const double sites_y = std::floor(region.width / a);
  if (!(sites_x >= 1 && sites_y >= 1)) throw std::invalid_argument("lattice insertion: the cell is narrower than one grain");
  // under 2^32 sites a side, so that their product and the site counts below fit size_t
  if (!(sites_x < 4294967296.0 && sites_y < 4294967296.0))
    throw std::invalid_argument("lattice insertion: the cell is 2^32 grains long or wide or more");
  const auto nx = static_cast<std::size_t>(sites_x);
  const auto ny = static_cast<std::size_t>(sites_y);
  const double ax = region.lx / static_cast<double>(nx);
  const double y0 = -0.5 * static_cast<double>(ny) * a;
  const double sigma = rms_speed / std::sqrt(3.0);  // per component
  const double jitter = 0.5 * (a - region.d_max);
  double top = region.z0;
  for (std::size_t k = 0; k < count; ++k) {
    const std::size_t ix = k % nx;
    const std::size_t iy = (k / nx) % ny;
    const std::size_t iz = k / (nx * ny);
    const double r = 0.5 * rng.uniform(region.d_min, region.d_max);
    const Vec3 site{(static_cast<double>(ix) + 0.5) * ax, y0 + (static_cast<double>(iy) + 0.5) * a,
                    region.z0 + (static_cast<double>(iz) + 0.5) * a};
    const Vec3 offset{rng.uniform(-jitter, jitter), rng.uniform(-jitter, jitter), rng.uniform(-jitter, jitter)};
    p.add(first_id + static_cast<std::uint32_t>(k), site + offset, r, reduced_density(), false);
    p.vel.back() = {sigma * rng.normal(), sigma * rng.normal(), sigma * rng.normal()};
    top = region.z0 + static_cast<double>(iz + 1) * a;
  }
  return top;
}

}  // namespace granflow
