#include "granflow/analysis/zone_kappa.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "granflow/analysis/bin_correlation.hpp"
#include "granflow/analysis/profile_grid.hpp"

namespace granflow {

ZoneKappa fit_zone_kappa(const ProfileZ& p, double z_lo, double z_hi, double bin_correlation, double min_signal) {
  // An undetermined limit (NaN) would filter no bin: the zone, and its fit, are undetermined.
  if (!(std::isfinite(z_lo) && std::isfinite(z_hi) && z_lo < z_hi)) return {z_lo, z_hi, {}};
  std::vector<double> g, ge, t, te;
  for (std::size_t i = 0; i < p.z.size(); ++i) {
    if (p.z[i] < z_lo || p.z[i] > z_hi) continue;
    if (!(p.t[i] > min_signal * p.t_err[i]) || !(std::abs(p.gamma_dot[i]) > min_signal * p.gamma_dot_err[i])) continue;
    g.push_back(p.gamma_dot[i]);
    ge.push_back(p.gamma_dot_err[i]);
    t.push_back(p.t[i]);
    te.push_back(p.t_err[i]);
  }
  // Fewer than three bins leave no degree of freedom to judge the fit by (the local kappa
  // of kappa_z.csv asks as much).
  if (g.size() < kMinZoneKappaBins) return {z_lo, z_hi, {}};
  PowerLawFit fit = fit_power_law(g, ge, t, te);
  fit.line = with_correlated_bins(fit.line, correlation_factor(bin_correlation, median_spacing(p.z)));
  return {z_lo, z_hi, fit};
}

ZoneKappa fit_shear_band_kappa(const ProfileZ& p, double e_bottom, double e_top, double bin_correlation) {
  if (!(std::isfinite(e_bottom) && std::isfinite(e_top) && e_bottom < e_top)) return {e_bottom, e_top, {}};
  const std::size_t peak = index_of_max(p.z, p.t, e_bottom, e_top);
  if (peak == p.z.size()) return {e_bottom, e_top, {}};
  const double lo = p.z[peak] + 0.5 * median_spacing(p.z);  // the peak bin is the turn, on neither side
  return fit_zone_kappa(p, lo, e_top, bin_correlation);
}

}  // namespace granflow
