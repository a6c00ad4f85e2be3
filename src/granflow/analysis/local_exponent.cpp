#include "granflow/analysis/local_exponent.hpp"

#include <algorithm>
#include <limits>

#include "granflow/analysis/bin_correlation.hpp"
#include "granflow/analysis/power_law_fit.hpp"
#include "granflow/analysis/profile_grid.hpp"

namespace granflow {

LocalExponent local_exponent(std::span<const double> z, std::span<const double> gamma,
                             std::span<const double> gamma_err, std::span<const double> t,
                             std::span<const double> t_err, std::size_t half_window) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::size_t n = z.size();
  LocalExponent out;
  const double c = n >= 2 ? correlated_bins(median_spacing(z)) : 1.0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t lo = i >= half_window ? i - half_window : 0;
    const std::size_t len = std::min(n, i + half_window + 1) - lo;
    const auto g_err = gamma_err.empty() ? gamma_err : gamma_err.subspan(lo, len);
    PowerLawFit f = fit_power_law(gamma.subspan(lo, len), g_err, t.subspan(lo, len), t_err.subspan(lo, len));
    f.line = with_correlated_bins(f.line, c);
    const bool good = f.ok() && f.line.n >= 3;
    out.z.push_back(z[i]);
    out.kappa.push_back(good ? f.exponent() : nan);
    out.kappa_err.push_back(good ? f.exponent_err() : nan);
    out.points.push_back(f.line.n);
  }
  return out;
}

}  // namespace granflow
