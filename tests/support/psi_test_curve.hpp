#pragma once
// The test curve of the wall-friction tests: Psi = s^2 / (1 + s^2) against the slip
// s = v_x,w / sqrt(T_xx,w), an S in log10 s with its plateaus at 0 and 1, 0.5 at s = 1 and
// steepest there (dPsi/dlog10 s = ln(10) / 2 = 1.15 per decade); on 50 slips spread evenly
// in log10 s from 1e-3 to 10, as a chute's wall bins spread.
#include <cmath>
#include <vector>

namespace granflow::test {

inline double psi_test_curve(double s) { return s * s / (1.0 + s * s); }

inline std::vector<double> psi_test_slips() {
  std::vector<double> slip;
  for (int i = 0; i < 50; ++i) slip.push_back(1e-3 * std::pow(10.0, 4.0 * i / 49.0));
  return slip;
}

}  // namespace granflow::test
