#include "granflow/analysis/wall_friction.hpp"

#include <algorithm>
#include <cmath>

namespace granflow {

namespace {
bool usable(double s, double m, double e) { return std::isfinite(s) && std::isfinite(m) && std::isfinite(e) && e > 0.0; }

// Indices of the usable bins, by increasing slip.
std::vector<std::size_t> by_slip(std::span<const double> slip, std::span<const double> mu_x,
                                 std::span<const double> mu_x_err) {
  std::vector<std::size_t> idx;
  for (std::size_t i = 0; i < slip.size(); ++i)
    if (usable(slip[i], mu_x[i], mu_x_err[i])) idx.push_back(i);
  std::sort(idx.begin(), idx.end(), [&](std::size_t a, std::size_t b) { return std::abs(slip[a]) < std::abs(slip[b]); });
  return idx;
}
}  // namespace

MuDagger estimate_mu_dagger(std::span<const double> slip, std::span<const double> mu_x,
                            std::span<const double> mu_x_err, const MuDaggerRule& rule) {
  MuDagger out;
  const std::vector<std::size_t> idx = by_slip(slip, mu_x, mu_x_err);
  std::size_t below = 0;
  while (below < idx.size() && std::abs(slip[idx[below]]) < rule.slip_max) ++below;
  out.threshold_reached = below >= rule.min_bins;
  out.bins = std::min(idx.size(), out.threshold_reached ? below : rule.min_bins);
  if (out.bins == 0) return out;
  double sw = 0.0, swm = 0.0;
  for (std::size_t k = 0; k < out.bins; ++k) {
    const double w = 1.0 / (mu_x_err[idx[k]] * mu_x_err[idx[k]]);
    sw += w;
    swm += w * mu_x[idx[k]];
  }
  out.value = swm / sw;
  double chi2 = 0.0;
  for (std::size_t k = 0; k < out.bins; ++k) chi2 += std::pow((mu_x[idx[k]] - out.value) / mu_x_err[idx[k]], 2);
  out.chi2_per_dof = out.bins > 1 ? chi2 / static_cast<double>(out.bins - 1) : 0.0;
  out.err = std::sqrt(1.0 / sw) * std::sqrt(std::max(1.0, out.chi2_per_dof));
  out.slip_used_max = std::abs(slip[idx[out.bins - 1]]);
  return out;
}

bool psi_determined(double mu_pw, const MuDagger& dagger) {
  if (!(dagger.bins > 0 && std::isfinite(dagger.value))) return false;
  // D = mu_pw - mu_dagger within 3 sigma of 0 would make Psi an unbounded ratio of noise.
  const double d = std::abs(mu_pw - dagger.value);
  return d > 0.0 && !(d <= kPsiMinSigmas * dagger.err);
}

PsiProfile rescaled_friction(std::span<const double> mu_x, std::span<const double> mu_x_err, double mu_pw,
                             const MuDagger& dagger) {
  PsiProfile out;
  // Without mu_dagger, or with D = mu_pw - mu_dagger within 3 sigma of 0 (frictionless
  // walls: D = 0), Psi is undetermined: NaN in every bin, which psi_z.csv writes as nan
  // and the summary says.
  if (!psi_determined(mu_pw, dagger)) {
    out.psi.assign(mu_x.size(), std::nan(""));
    out.psi_err.assign(mu_x.size(), std::nan(""));
    return out;
  }
  const double d = mu_pw - dagger.value;
  for (std::size_t i = 0; i < mu_x.size(); ++i) {
    out.psi.push_back((mu_x[i] - dagger.value) / d);
    out.psi_err.push_back(std::hypot(mu_x_err[i] / d, (mu_x[i] - mu_pw) * dagger.err / (d * d)));
  }
  return out;
}

}  // namespace granflow
