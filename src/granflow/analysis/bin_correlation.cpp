#include "granflow/analysis/bin_correlation.hpp"

#include <algorithm>
#include <cmath>

namespace granflow {

double correlated_bins(double bin_width) {
  if (!(bin_width > 0.0) || !std::isfinite(bin_width)) return 1.0;
  return std::max(1.0, 5.0 / (6.0 * bin_width));
}

double correlation_factor(double set, double bin_width) { return set > 0.0 ? set : correlated_bins(bin_width); }

LinearFit with_correlated_bins(LinearFit f, double c) {
  const double q = f.chi2_per_dof();
  const double scale = c * (std::isfinite(q) ? std::max(1.0, q) : 1.0);
  f.var_intercept *= scale;
  f.var_slope *= scale;
  f.cov *= scale;
  return f;
}

}  // namespace granflow
