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

}  // namespace granflow
