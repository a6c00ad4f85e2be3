#pragma once
// Profile bins are not independent samples. The sphere kernel (measure/slab_kernel.hpp)
// spreads each grain over every bin it crosses, so neighbouring bins carry the same grains'
// fluctuations, and a fit that treats n bins as n independent points overstates what they
// know. For one grain of diameter d the slab volume profile is A(s) ∝ 1 - (2s/d)^2; the
// integrated autocorrelation length of noise smoothed by it is
//     (∫A ds)^2 / ∫A^2 ds = (2d/3)^2 / (8d/15) = (5/6) d,
// so bins of width h hold about c = max(1, 5 <d> / (6 h)) bins' worth of one independent
// sample (c = 3.3 at the default h = 0.25 <d>), and the variance of any fitted parameter is
// c times the independent-bin value. This is a lower bound: collective motions correlate
// bins further, and gamma_dot, a difference over several bins, is smoother still.
#include "granflow/analysis/linear_fit.hpp"

namespace granflow {

// c for bins of width h, in <d> (lengths are in units of the mean diameter).
double correlated_bins(double bin_width);

// The c a detector uses: `set` if positive (a rule's override, e.g. 1 for profiles whose
// bins are known to be independent), else correlated_bins(bin_width).
double correlation_factor(double set, double bin_width);

// The fit with its covariance scaled by c max(1, chi2/dof): the bins' correlation, and
// the PDG scale factor of a fit worse than its errors (a dof of 0 counts as a good fit).
// chi2 is left as computed, so chi2/dof still says how well the model fits.
LinearFit with_correlated_bins(LinearFit f, double c);

}  // namespace granflow
