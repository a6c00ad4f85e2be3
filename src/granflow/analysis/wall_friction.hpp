#pragma once
// Sidewall friction at vanishing slip (paper §5.2, SPEC §5).
//
// mu_dagger, the plateau of mu_tau,x as s = v_x,w / sqrt(T_xx,w) -> 0, is estimated as the
// weighted mean of mu_tau,x over the bins with s < slip_max (default 0.1: an order of
// magnitude below s ~ 1, where the paper's master curve rises). If fewer than min_bins
// bins qualify, the min_bins bins of smallest slip are used instead and
// `threshold_reached` is false. The error is the weighted-mean error 1/sqrt(sum w),
// inflated by sqrt(chi2/dof) when the bins scatter more than their errors (a plateau that
// is not quite flat).
//
// Psi = (mu_tau,x - mu_dagger) / (mu_pw - mu_dagger) per bin, with
//   sigma_Psi^2 = (sigma_mu / D)^2 + ((mu_tau,x - mu_pw) sigma_dagger / D^2)^2,
//   D = mu_pw - mu_dagger
// (first-order propagation; the mu_dagger term is common to all bins, i.e. correlated).
#include <cstddef>
#include <span>
#include <vector>

namespace granflow {

struct MuDaggerRule {
  double slip_max = 0.1;
  std::size_t min_bins = 3;
};

struct MuDagger {
  double value = 0.0, err = 0.0;
  std::size_t bins = 0;  // bins averaged
  double slip_used_max = 0.0;  // largest slip among them
  bool threshold_reached = false;
  double chi2_per_dof = 0.0;
};

// Bins with a non-finite value or error, or error <= 0, are ignored.
MuDagger estimate_mu_dagger(std::span<const double> slip, std::span<const double> mu_x,
                            std::span<const double> mu_x_err, const MuDaggerRule& rule = {});

struct PsiProfile {
  std::vector<double> psi, psi_err;
};

// Psi can be formed: mu_dagger was estimated (bins > 0) and D = mu_pw - mu_dagger is
// nonzero and more than kPsiMinSigmas of mu_dagger's errors from 0.
constexpr double kPsiMinSigmas = 3.0;
bool psi_determined(double mu_pw, const MuDagger& dagger);
// Psi per bin; NaN in every bin when !psi_determined.
PsiProfile rescaled_friction(std::span<const double> mu_x, std::span<const double> mu_x_err, double mu_pw,
                             const MuDagger& dagger);

}  // namespace granflow
