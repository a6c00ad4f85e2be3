#pragma once
// A synthetic chute profile with known zones (h = 0.25 <d>):
//   D  z < 15       v = 0.2 exp((z - 15) / 2)      creep, l = 2
//   C  15 .. 20     v linear from 0.2 to 2          buffer (kinks at both ends)
//   B  20 .. 30     v = z - 18                      flow zone, intercept z0 = 18
//   A  z > 30       v = 12, phi = 0.58 exp(-(z - 30))  gaseous, surface at phi = 1e-3
// with Gaussian noise of 0.5 % on v (plus an absolute floor if asked).
#include <cmath>
#include <vector>

#include "synthetic.hpp"

namespace granflow::test {

inline double chute_vx(double z) {
  if (z < 15.0) return 0.2 * std::exp((z - 15.0) / 2.0);
  if (z < 20.0) return 0.2 + 0.36 * (z - 15.0);
  if (z < 30.0) return z - 18.0;
  return 12.0;
}

inline double chute_phi(double z) { return z < 30.0 ? 0.58 : 0.58 * std::exp(-(z - 30.0)); }

struct ChuteSynthetic {
  std::vector<double> z, phi, vx, vx_err;
};

// Independent noise by default; `correlated`: the bins' noise correlated as the sphere
// kernel correlates it; `floor`: an absolute part of sigma (deep creep sinks into it).
inline ChuteSynthetic chute_synthetic(unsigned seed, bool correlated = false, double floor = 0.0) {
  ChuteSynthetic c;
  const std::vector<double> centres = bin_centres(40.0, 0.25);
  const Noisy v = correlated ? kernel_noisy(centres, 0.25, chute_vx, 0.005, floor, seed)
                             : noisy(centres, chute_vx, 0.005, floor, seed);
  c.z = v.x;
  c.vx = v.y;
  c.vx_err = v.sigma;
  for (double z : c.z) c.phi.push_back(chute_phi(z));
  return c;
}

}  // namespace granflow::test
