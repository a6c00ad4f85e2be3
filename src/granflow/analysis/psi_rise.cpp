#include "granflow/analysis/psi_rise.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include "granflow/analysis/bin_correlation.hpp"

namespace granflow {

PsiRise steepest_psi_rise(std::span<const double> slip, std::span<const double> slip_err, std::span<const double> psi,
                          std::span<const double> psi_err, const PsiRiseRule& rule) {
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < psi.size(); ++i)
    if (std::isfinite(slip[i]) && slip[i] > rule.slip_sigmas * slip_err[i] && slip[i] > 0 && std::isfinite(psi[i]) &&
        std::isfinite(psi_err[i]) && psi_err[i] > 0)
      order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return slip[a] < slip[b]; });
  // the fitted bins in slip order: each window is a run of them
  std::vector<double> x, y, sigma;
  for (const std::size_t i : order) {
    x.push_back(std::log10(slip[i]));
    y.push_back(psi[i]);
    sigma.push_back(psi_err[i]);
  }
  PsiRise best;
  double best_score = -INFINITY;
  const std::span<const double> xs(x), ys(y), ss(sigma);
  std::size_t end = 0;
  for (std::size_t begin = 0; begin < x.size(); ++begin) {
    end = std::max(end, begin);
    while (end < x.size() && x[end] <= x[begin] + rule.window_decades) ++end;
    const std::size_t n = end - begin;
    if (n < rule.min_bins) continue;
    const LinearFit f =
        with_correlated_bins(fit_linear(xs.subspan(begin, n), ys.subspan(begin, n), ss.subspan(begin, n)), rule.correlation);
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
  LinearFit half = best.line;
  half.intercept -= 0.5;
  best.log10_slip_half = half.root();
  best.log10_slip_half_err = half.root_err();
  for (std::size_t i = 0; i < psi.size(); ++i) {
    if (!(std::isfinite(slip[i]) && std::isfinite(psi[i]) && std::isfinite(psi_err[i]) && psi_err[i] > 0)) continue;
    best.below += slip[i] < best.s_from && psi[i] + 2 * psi_err[i] < 0.2;
    best.above += slip[i] >= best.s_from && psi[i] - 2 * psi_err[i] > 0.8;
  }
  return best;
}

}  // namespace granflow
