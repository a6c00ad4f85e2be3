#include "granflow/analysis/shear_cell_zones.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "granflow/analysis/bin_correlation.hpp"
#include "granflow/analysis/profile_grid.hpp"

namespace granflow {

std::string to_string(ShearRegime r) {
  switch (r) {
    case ShearRegime::bottom_localised: return "bottom_localised";
    case ShearRegime::top_localised: return "top_localised";
    case ShearRegime::central_plug: return "central_plug";
    case ShearRegime::undetermined: break;
  }
  return "undetermined";
}

namespace {

struct Run {
  std::size_t lo = 0, hi = 0;  // inclusive
};

std::vector<double> normalised(std::span<const double> v) {
  const double v_bottom = v.front(), v_top = v.back();
  std::vector<double> u(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) u[i] = (v[i] - v_top) / (v_bottom - v_top);
  return u;
}

// Longest run from lo over which u is flat: max(u) - min(u) <= 2 eps mean(u). Relative, so
// that a slowly decaying creep profile (u small but falling by tens of per cent over a few
// <d>) is not mistaken for a plug.
std::size_t flat_run_end(std::span<const double> u, std::size_t lo, double eps) {
  double umin = u[lo], umax = u[lo], sum = u[lo];
  std::size_t hi = lo;
  while (hi + 1 < u.size()) {
    const double next_min = std::min(umin, u[hi + 1]), next_max = std::max(umax, u[hi + 1]);
    const double next_mean = (sum + u[hi + 1]) / static_cast<double>(hi - lo + 2);
    if (next_max - next_min > 2.0 * eps * std::abs(next_mean)) break;
    umin = next_min;
    umax = next_max;
    sum += u[hi + 1];
    ++hi;
  }
  return hi;
}

double mean(std::span<const double> u, Run r) {
  double s = 0.0;
  for (std::size_t i = r.lo; i <= r.hi; ++i) s += u[i];
  return s / static_cast<double>(r.hi - r.lo + 1);
}

// Rule 1.
std::optional<Run> central_plug(std::span<const double> u, const ShearCellRules& r) {
  const auto min_len = std::max<std::size_t>(
      r.plug_min_bins, static_cast<std::size_t>(std::ceil(r.plug_min_fraction * static_cast<double>(u.size()))));
  std::optional<Run> best;
  for (std::size_t lo = 1; lo + 1 < u.size(); ++lo) {
    const Run run{lo, std::min(flat_run_end(u, lo, r.plug_eps), u.size() - 2)};
    const double um = mean(u, run);
    if (run.hi - run.lo + 1 < min_len || um < r.wall_eps || um > 1.0 - r.wall_eps) continue;
    if (!best || run.hi - run.lo > best->hi - best->lo) best = run;
  }
  return best;
}

// Rule 2: first crossing of u = 1/2, interpolated between bin centres.
double half_crossing(std::span<const double> z, std::span<const double> u) {
  for (std::size_t i = 1; i < u.size(); ++i)
    if (u[i] < 0.5) return z[i - 1] + (u[i - 1] - 0.5) / (u[i - 1] - u[i]) * (z[i] - z[i - 1]);
  return z.back();
}

// Weighted mean of v_x over the middle half of the plug run: its edges, where the flatness
// test admits bins up to plug_eps off, would bias the plug speed towards the bands.
ZoneLimit plug_velocity(const ShearCellProfileView& p, Run run) {
  const std::size_t quarter = (run.hi - run.lo + 1) / 4;
  double sw = 0.0, swv = 0.0;
  for (std::size_t i = run.lo + quarter; i + quarter <= run.hi; ++i) {
    if (!(p.vx_err[i] > 0.0)) continue;  // a bin without an error bar carries no weight
    const double w = 1.0 / (p.vx_err[i] * p.vx_err[i]);
    sw += w;
    swv += w * p.vx[i];
  }
  if (!(sw > 0.0 && std::isfinite(sw))) return {};  // undetermined (NaN, null in the summary)
  return {swv / sw, 1.0 / std::sqrt(sw)};
}

struct BreakScan {
  std::vector<double> chi2;  // total chi2 per break index j (NaN if not tried)
  std::size_t best = 0;
};

BreakScan scan_breaks(std::span<const double> z, std::span<const double> v, std::span<const double> s, std::size_t m) {
  const std::size_t n = z.size();
  BreakScan scan{std::vector<double>(n + 1, std::numeric_limits<double>::quiet_NaN()), 0};
  double best = INFINITY;
  for (std::size_t j = m; j + m <= n; ++j) {
    const ExponentialFit lo = fit_exponential(z.first(j), v.first(j), s.first(j));
    const ExponentialFit hi = fit_exponential(z.subspan(j), v.subspan(j), s.subspan(j));
    if (!lo.ok() || !hi.ok()) continue;
    scan.chi2[j] = lo.line.chi2 + hi.line.chi2;
    if (scan.chi2[j] < best) {
      best = scan.chi2[j];
      scan.best = j;
    }
  }
  return scan;
}

// The two lengths of a break differ: |b_E - b_F| > k sigma, the fits' errors already
// scaled for correlated bins and fit quality (bin_correlation.hpp).
bool distinct_slopes(const ExponentialFit& e, const ExponentialFit& f, double k) {
  if (!e.ok() || !f.ok()) return false;
  return std::abs(e.line.slope - f.line.slope) > k * std::hypot(e.line.slope_err(), f.line.slope_err());
}

ExponentialFit fit_band(std::span<const double> z, std::span<const double> v, std::span<const double> s, double c) {
  return ExponentialFit{with_correlated_bins(fit_exponential(z, v, s).line, c)};
}

// Rule 3.
// The lowest bins, inside and at the moving bumpy wall, move with it (u within plug_eps of
// 1): they are the wall, not the shear band, and are left out of both fits.
void two_exponentials(const ShearCellProfileView& p, std::span<const double> u, const ShearCellRules& r,
                      ShearCellZones& out) {
  std::size_t first = 0;
  while (first < u.size() && u[first] > 1.0 - r.plug_eps) ++first;
  std::vector<std::size_t> idx;
  for (std::size_t i : significant_positive(p.vx, p.vx_err, r.min_signal))
    if (i >= first) idx.push_back(i);
  // E and F carry on from the moving wall up to the first bin without signal; above it the
  // bins that pass are noise, and would flatten F (l_F biased long).
  idx = first_unbroken_run(std::move(idx));
  if (idx.size() < 2 * r.min_segment) return;
  const std::vector<double> z = gather(p.z, idx), v = gather(p.vx, idx), s = gather(p.vx_err, idx);
  const BreakScan scan = scan_breaks(z, v, s, r.min_segment);
  const std::size_t j = scan.best;
  if (j == 0) return;
  const double c = out.bin_correlation;
  const ExponentialFit e_fit = fit_band(std::span(z).first(j), std::span(v).first(j), std::span(s).first(j), c);
  const ExponentialFit f_fit = fit_band(std::span(z).subspan(j), std::span(v).subspan(j), std::span(s).subspan(j), c);
  // The scan always finds a least chi2; it is a break only if the two slopes differ.
  if (!distinct_slopes(e_fit, f_fit, r.break_sigmas)) return;
  out.e_fit = e_fit;
  out.f_fit = f_fit;
  // Four line parameters and the break itself.
  const double dof = static_cast<double>(z.size()) - 5.0;
  const double dchi2 = c * std::max(1.0, dof > 0.0 ? scan.chi2[j] / dof : 1.0);
  double zlo = INFINITY, zhi = -INFINITY;
  for (std::size_t k = 1; k < z.size(); ++k) {
    if (!(scan.chi2[k] - scan.chi2[j] <= dchi2)) continue;
    zlo = std::min(zlo, 0.5 * (z[k - 1] + z[k]));
    zhi = std::max(zhi, 0.5 * (z[k - 1] + z[k]));
  }
  out.ef_break = {0.5 * (z[j - 1] + z[j]), std::max(0.5 * out.bin_width, 0.5 * (zhi - zlo))};
  out.e_bottom = {z.front() - 0.5 * out.bin_width, 0.5 * out.bin_width};
  out.e = thickness(out.e_bottom, out.ef_break);
  out.f = thickness(out.ef_break, out.top);
}

// Rule 4.
void top_band(const ShearCellProfileView& p, std::span<const double> u, const ShearCellRules& r,
              ShearCellZones& out) {
  const double h = out.bin_width;
  const Run plug{0, flat_run_end(u, 0, r.plug_eps)};
  out.plug_bottom = out.bottom;
  out.plug_top = {p.z[plug.hi] + 0.5 * h, 0.5 * h};
  out.plug_velocity = plug_velocity(p, plug);
  out.top_band = thickness(out.plug_top, out.top);
  // The highest bins, moving with the top wall (u within plug_eps of 0), are the wall: the
  // deficit saturates at v_plug there and would bend the exponential, as the moving
  // bottom's bins would bend E's.
  std::size_t end = p.z.size();
  while (end > plug.hi + 1 && u[end - 1] < r.plug_eps) --end;
  if (end > plug.hi + 1) out.top_band_fit_top = {p.z[end - 1] + 0.5 * h, 0.5 * h};
  std::vector<double> z, deficit, s;
  for (std::size_t i = plug.hi + 1; i < end; ++i) {
    z.push_back(p.z[i]);
    deficit.push_back(out.plug_velocity.value - p.vx[i]);
    s.push_back(std::hypot(p.vx_err[i], out.plug_velocity.err));
  }
  // The band carries on from the top wall down to the first bin without a deficit.
  const std::vector<std::size_t> idx = last_unbroken_run(significant_positive(deficit, s, r.min_signal));
  if (idx.size() >= r.min_segment)
    out.top_band_fit = fit_band(gather(z, idx), gather(deficit, idx), gather(s, idx), out.bin_correlation);
}

void central(const ShearCellProfileView& p, Run run, ShearCellZones& out) {
  const double h = out.bin_width;
  out.plug_bottom = {p.z[run.lo] - 0.5 * h, 0.5 * h};
  out.plug_top = {p.z[run.hi] + 0.5 * h, 0.5 * h};
  out.plug_velocity = plug_velocity(p, run);
  out.bottom_band = thickness(out.bottom, out.plug_bottom);
  out.top_band = thickness(out.plug_top, out.top);
}

}  // namespace

ShearCellZones detect_shear_cell_zones(const ShearCellProfileView& p, const ShearCellRules& rules) {
  ShearCellZones out;
  const std::size_t n = p.z.size();
  if (n < 2 * rules.min_segment || p.vx.front() == p.vx.back()) return out;
  out.bin_width = median_spacing(p.z);
  const double h = out.bin_width;
  out.bin_correlation = correlation_factor(rules.bin_correlation, h);
  out.bottom = {p.z.front() - 0.5 * h, 0.0};
  out.top = {p.z.back() + 0.5 * h, 0.0};
  const std::vector<double> u = normalised(p.vx);
  out.z_half = half_crossing(p.z, u);
  if (const auto plug = central_plug(u, rules)) {
    out.regime = ShearRegime::central_plug;
    central(p, *plug, out);
  } else if (std::abs(out.z_half - 0.5 * (out.bottom.value + out.top.value)) < rules.regime_margin) {
    return out;  // u = 1/2 near mid-height: neither wall holds the shear (a Couette-like profile)
  } else if (out.z_half < 0.5 * (out.bottom.value + out.top.value)) {
    out.regime = ShearRegime::bottom_localised;
    two_exponentials(p, u, rules, out);
  } else {
    out.regime = ShearRegime::top_localised;
    top_band(p, u, rules, out);
  }
  return out;
}

}  // namespace granflow
