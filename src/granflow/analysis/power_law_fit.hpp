#pragma once
// T = c gamma^kappa fitted as the straight line ln T = ln c + kappa ln gamma. Both
// coordinates carry errors, so the fit uses the effective variance
//   sigma_i^2 = (sigma_T / T)^2 + kappa^2 (sigma_gamma / gamma)^2,
// iterated four times from the T-only fit (the weights depend on kappa only weakly, so
// four passes settle it). The shear rate enters by its magnitude |gamma| so the
// same fit serves a velocity growing (chute) or decaying (shear cell) with z.
#include <span>

#include "granflow/analysis/linear_fit.hpp"

namespace granflow {

struct PowerLawFit {
  LinearFit line;  // ln T = ln c + kappa ln |gamma|
  bool ok() const { return line.ok(); }
  double exponent() const { return line.slope; }
  double exponent_err() const { return line.slope_err(); }
  double prefactor() const;
  double prefactor_err() const;
  double chi2_per_dof() const { return line.chi2_per_dof(); }
};

// gamma_err may be empty (errors on T only). Points with T <= 0 or gamma == 0 are skipped.
PowerLawFit fit_power_law(std::span<const double> gamma, std::span<const double> gamma_err,
                          std::span<const double> t, std::span<const double> t_err);

}  // namespace granflow
