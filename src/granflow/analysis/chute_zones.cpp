#include "granflow/analysis/chute_zones.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "granflow/analysis/bin_correlation.hpp"
#include "granflow/analysis/profile_grid.hpp"
#include "granflow/analysis/region_growth.hpp"

namespace granflow {

namespace {

// Rule 2: one past the last dense bin; 0 when no bin is dense.
std::size_t dense_end(std::span<const double> phi, double phi_gas) {
  const auto densest = std::max_element(phi.begin(), phi.end()) - phi.begin();
  if (!(phi[static_cast<std::size_t>(densest)] >= phi_gas)) return 0;
  for (auto i = static_cast<std::size_t>(densest); i < phi.size(); ++i)
    if (!(phi[i] >= phi_gas)) return i;
  return phi.size();
}

// Rule 3: start of the seed window with the steepest fitted line.
std::size_t steepest_window(const ChuteProfileView& p, std::size_t end, std::size_t m) {
  std::size_t best = 0;
  double best_slope = -INFINITY;
  for (std::size_t s = 0; s + m <= end; ++s) {
    const LinearFit f = fit_linear(p.z.subspan(s, m), p.vx.subspan(s, m), p.vx_err.subspan(s, m));
    if (f.ok() && f.slope > best_slope) {
      best_slope = f.slope;
      best = s;
    }
  }
  return best;
}

void find_flow_zone(const ChuteProfileView& p, const ChuteZoneRules& r, std::size_t end, ChuteZones& out) {
  const double h = out.bin_width;
  if (end < r.seed_bins) return;
  const std::size_t s = steepest_window(p, end, r.seed_bins);
  std::vector<double> tol(end);
  for (std::size_t i = 0; i < end; ++i) tol[i] = r.lin_tol * std::abs(p.vx[i]);
  const GrowthRule g{r.k_sigma, r.max_fail, true, true};
  const GrownRegion reg = grow_linear_region(p.z.first(end), p.vx.first(end), p.vx_err.first(end), tol, s,
                                             s + r.seed_bins - 1, g);
  const LinearFit fit = with_correlated_bins(reg.fit, out.bin_correlation);
  if (!fit.ok() || !(fit.slope > 0.0)) return;
  const ZoneLimit a_bottom{p.z[reg.hi] + 0.5 * h, 0.5 * h};
  const ZoneLimit b_bottom{fit.root(), fit.root_err()};
  // z0 must lie below the top of B, and no further below the base (the lowest bin's lower
  // edge) than B reaches above it: a line that meets v_x = 0 far below the cell (a sliding
  // plug: v_x = 5 + 10^-4 z gives z0 = -50 000) has no B/C limit in it.
  const double base = p.z.front() - 0.5 * h;
  if (!(b_bottom.value < a_bottom.value && b_bottom.value > base - (a_bottom.value - base))) return;
  const double dense_top = p.z[end - 1] + 0.5 * h;
  if (dense_top - a_bottom.value > r.a_reach) return;  // rule 5: B ends in dense grains, A would not be gas
  out.flow_fit = fit;
  out.flow_fit_zlo = p.z[reg.lo];
  out.flow_fit_zhi = p.z[reg.hi];
  out.a_bottom = a_bottom;
  out.b_bottom = b_bottom;
  out.flow_found = true;
}

void find_creep_zone(const ChuteProfileView& p, const ChuteZoneRules& r, std::size_t end, ChuteZones& out) {
  if (!out.flow_found) return;  // rule 6 seeks D below z0: without B there is none
  const double h = out.bin_width;
  std::vector<std::size_t> idx;
  for (std::size_t i : significant_positive(p.vx.first(end), p.vx_err.first(end), r.min_signal))
    if (p.z[i] < out.b_bottom.value) idx.push_back(i);
  // The creep carries on from the buffer zone down: the fit keeps to the unbroken run of
  // signal bins that reaches up to z0. Below a bin without signal, the bins that pass the
  // test are the noise's upward fluctuations, and would flatten the fitted exponential (a
  // creep length biased long).
  idx = last_unbroken_run(std::move(idx));
  if (idx.size() < std::max<std::size_t>(r.seed_bins, 3)) return;
  const std::vector<double> z = gather(p.z, idx), v = gather(p.vx, idx), s = gather(p.vx_err, idx);
  std::vector<double> lnv(idx.size()), sl(idx.size()), tol(idx.size(), r.ln_tol);
  for (std::size_t k = 0; k < idx.size(); ++k) {
    lnv[k] = std::log(v[k]);
    sl[k] = s[k] / v[k];
  }
  const GrowthRule g{r.k_sigma, r.max_fail, true, true};
  const GrownRegion reg = grow_linear_region(z, lnv, sl, tol, 0, r.seed_bins - 1, g);
  const ExponentialFit fit{with_correlated_bins(reg.fit, out.bin_correlation)};
  if (!(fit.ok() && fit.length() > 0.0)) return;  // no creep zone: its limits stay undetermined
  out.creep_fit = fit;
  out.d_bottom = {z[reg.lo] - 0.5 * h, 0.5 * h};
  out.d_top = {z[reg.hi] + 0.5 * h, 0.5 * h};
  out.creep_found = true;
}

}  // namespace

ChuteZones detect_chute_zones(const ChuteProfileView& p, const ChuteZoneRules& rules) {
  ChuteZones out;
  const std::size_t n = p.z.size();
  if (n < 2) return out;
  out.bin_width = median_spacing(p.z);
  const double h = out.bin_width;
  out.bin_correlation = correlation_factor(rules.bin_correlation, h);
  std::optional<std::size_t> top;  // rule 1; no bin with grains: no surface
  for (std::size_t i = 0; i < n; ++i)
    if (p.phi[i] >= rules.phi_empty) top = i;
  if (top) out.surface = {p.z[*top] + 0.5 * h, 0.5 * h};
  const std::size_t end = dense_end(p.phi, rules.phi_gas);
  find_flow_zone(p, rules, end, out);
  find_creep_zone(p, rules, end, out);
  if (out.flow_found) {
    out.a = thickness(out.a_bottom, out.surface);
    out.b = thickness(out.b_bottom, out.a_bottom);
  }
  if (out.creep_found) out.d = thickness(out.d_bottom, out.d_top);
  if (out.flow_found && out.creep_found) {
    out.c = thickness(out.d_top, out.b_bottom);
    out.c.value = std::max(0.0, out.c.value);
  }
  return out;
}

}  // namespace granflow
