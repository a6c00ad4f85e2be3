#pragma once
// T = c |gamma_dot|^kappa fitted over the bins of one zone [z_lo, z_hi] (power_law_fit.hpp),
// keeping the bins where both logarithms are meaningful: T > min_signal sigma_T and
// |gamma_dot| > min_signal sigma_gamma. Its errors are scaled for correlated bins as the
// zone's own fits were (bin_correlation.hpp: the zones' c; 0 takes c from the bin width).
#include <cstddef>

#include "granflow/analysis/power_law_fit.hpp"
#include "granflow/analysis/profiles.hpp"

namespace granflow {

struct ZoneKappa {
  double z_lo = 0.0, z_hi = 0.0;
  PowerLawFit fit;
};

// The fewest bins a zone's kappa is fitted on.
constexpr std::size_t kMinZoneKappaBins = 3;

// Undetermined (no fit) when a limit is not a number, the zone is empty, or fewer than
// kMinZoneKappaBins bins qualify.
ZoneKappa fit_zone_kappa(const ProfileZ& p, double z_lo, double z_hi, double bin_correlation = 0.0,
                         double min_signal = 2.0);

// The shear band's kappa (paper §4, "κ ≈ 5/4 for the fastest part of the shear zone"),
// fitted above T's peak in [e_bottom, e_top]. Below the peak, next to the moving bumpy
// wall, T rises with z while |gamma_dot| falls (the wall heats the grains), so no power law
// T ∝ |gamma_dot|^kappa holds there; fitted over all of E, the quick cells gave
// kappa_E = 0.91-1.03 with chi2/dof up to 15. The fit's z_lo is the peak bin's upper edge
// (the peak bin is the turn, on neither side).
ZoneKappa fit_shear_band_kappa(const ProfileZ& p, double e_bottom, double e_top, double bin_correlation = 0.0);

}  // namespace granflow
