#include "granflow/analysis/psi_rise.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <vector>

#include "granflow/analysis/bin_correlation.hpp"

namespace granflow {

namespace {

bool usable(double s, double s_err, double psi, double psi_err, double sigmas) {
  return std::isfinite(s) && s > sigmas * s_err && std::isfinite(psi) && std::isfinite(psi_err) && psi_err > 0;
}

}  // namespace

PsiRise steepest_psi_rise(std::span<const double> slip, std::span<const double> slip_err, std::span<const double> psi,
                          std::span<const double> psi_err, const PsiRiseRule& rule) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < psi.size(); ++i)
    if (usable(slip[i], slip_err[i], psi[i], psi_err[i], rule.slip_sigmas) && slip[i] > 0) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return slip[a] < slip[b]; });
  PsiRise best;
  double best_score = -INFINITY;
  std::size_t end = 0;
  for (std::size_t begin = 0; begin < order.size(); ++begin) {
    const double to = std::log10(slip[order[begin]]) + rule.window_decades;
    end = std::max(end, begin);
    while (end < order.size() && std::log10(slip[order[end]]) <= to) ++end;
    if (end - begin < rule.min_bins) continue;
    std::vector<double> x, y, sigma;
    for (std::size_t k = begin; k < end; ++k) {
      x.push_back(std::log10(slip[order[k]]));
      y.push_back(psi[order[k]]);
      sigma.push_back(psi_err[order[k]]);
    }
    const LinearFit f = with_correlated_bins(fit_linear(x, y, sigma), rule.correlation);
    if (!f.ok()) continue;
    const double score = f.slope - 2 * f.slope_err();
    if (score > best_score) {
      best_score = score;
      best.line = f;
      best.s_from = slip[order[begin]];
      best.s_to = slip[order[end - 1]];
    }
  }
  if (!best.ok()) return best;
  best.decades = 0.6 / best.line.slope;
  best.decades_err = best.decades * best.line.slope_err() / best.line.slope;
  for (std::size_t i = 0; i < psi.size(); ++i) {
    if (!(std::isfinite(slip[i]) && std::isfinite(psi[i]) && std::isfinite(psi_err[i]) && psi_err[i] > 0)) continue;
    best.below += slip[i] < best.s_from && psi[i] + 2 * psi_err[i] < 0.2;
    best.above += slip[i] >= best.s_from && psi[i] - 2 * psi_err[i] > 0.8;
  }
  return best;
}

}  // namespace granflow
