#pragma once
// Weighted least-squares straight line y = a + b x with the parameter covariance from the
// data errors (not rescaled by the scatter here: chi2/dof says whether the errors and the
// model are consistent; the zone fits rescale it, bin_correlation.hpp). Every fit of the
// analysis (exponential, power law, zones) reduces to it.
#include <cstddef>
#include <span>

namespace granflow {

struct LinearFit {
  double intercept = 0.0;  // a
  double slope = 0.0;      // b
  double var_intercept = 0.0;
  double var_slope = 0.0;
  double cov = 0.0;  // cov(a, b)
  double chi2 = 0.0;
  std::size_t n = 0;  // points used (finite y, sigma > 0)

  bool ok() const { return n >= 2 && var_slope > 0.0; }
  std::size_t dof() const { return n > 2 ? n - 2 : 0; }
  double chi2_per_dof() const;
  double intercept_err() const;
  double slope_err() const;
  double at(double x) const { return intercept + slope * x; }
  // Error of the fitted line at x: sqrt(var_a + 2 x cov + x^2 var_b).
  double at_err(double x) const;
  // Where the line crosses y = 0, x0 = -a/b, with its propagated error
  // var(x0) = (var_a + 2 x0 cov + x0^2 var_b) / b^2.
  double root() const { return -intercept / slope; }
  double root_err() const;
};

// Minimises chi2 = sum ((y_i - a - b x_i) / sigma_i)^2. Points with a non-finite value or
// sigma <= 0 are skipped (counted out of n). Needs two distinct x, else ok() is false.
LinearFit fit_linear(std::span<const double> x, std::span<const double> y, std::span<const double> sigma);

}  // namespace granflow
