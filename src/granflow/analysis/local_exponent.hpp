#pragma once
// Local exponent kappa(z) = d ln T / d ln |gamma| of T ~ gamma^kappa. A plain two-point
// difference of noisy logarithms is useless, so the derivative at bin i is the slope of the
// power-law fit (power_law_fit.hpp) over the bins i - w .. i + w (a centred window of
// 2w + 1 bins, w = half_window): a least-squares finite difference whose error comes from
// the data errors, scaled for the bins' correlation (bin_correlation.hpp). Where |gamma|
// barely changes over the window (a linear velocity profile) the slope is ill-conditioned
// and its error says so.
#include <cstddef>
#include <span>
#include <vector>

namespace granflow {

struct LocalExponent {
  std::vector<double> z, kappa, kappa_err;
  std::vector<std::size_t> points;  // bins of the window that entered the fit
};

// Bins with fewer than 3 usable points in their window get kappa = NaN.
LocalExponent local_exponent(std::span<const double> z, std::span<const double> gamma,
                             std::span<const double> gamma_err, std::span<const double> t,
                             std::span<const double> t_err, std::size_t half_window);

}  // namespace granflow
