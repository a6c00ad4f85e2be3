#pragma once
// How steeply Psi rises with the slip s = v_x,w / sqrt(T_xx,w) (paper §5.2: "The reported
// curves have an S-shape, indicating that a strong increase of mu_tau,x/mu_pw is observed
// for a relatively small variation of" s).
//
// The steepest rise along log10 s: the bins whose slip is known to be positive
// (s > slip_sigmas sigma_s) are sorted by slip; over every window of `window_decades` of
// slip holding at least min_bins of them, Psi is fitted as a straight line in log10 s
// (weighted by Psi's errors; the slip's are left out). The wall bins are independent: each
// grain's contacts go to the one bin of its centre (measure/wall_stress.hpp), so no
// correlation factor applies by default. The window whose slope less two sigma is largest
// is the steepest rise the data show beyond their noise. From its slope b (per decade):
//     decades = 0.6 / b,
// the decades of slip a rise at that slope would take from Psi = 0.2 to 0.8 (not the span
// the data take: the plateaus' scatter makes that a poor measure). An S rises within
// about a decade from a low plateau: bins below 0.2 at slips under the window, and bins
// above 0.8 from the window on (each beyond 2 sigma; the paper's upper plateau, full
// mobilisation, is only "potentially reached", so the rise must pass 0.8, not level off
// in the data). Where the rise sits: the slip at which the window's line crosses
// Psi = 0.5,
//     log10 s_half = (0.5 - a) / b,
// with the error of a line's root (linear_fit.hpp); runs on one master curve share it.
// A logistic in ln s, fitted
// to the whole rise, was tried first: the chute's low-slip bins (Psi 0.1-0.5 at slips
// 0.01-1) flattened it to 2.3 decades at chi2/dof 43, where the rise itself takes half a
// decade.
#include <cstddef>
#include <span>

#include "granflow/analysis/linear_fit.hpp"

namespace granflow {

struct PsiRiseRule {
  double window_decades = 0.5;
  std::size_t min_bins = 4;
  // a slip known to be positive: near the low-slip plateau a wall bin's slip is often
  // 0.001 +- 0.02, which places nothing along log10 s
  double slip_sigmas = 2.0;
  double correlation = 1;  // bin_correlation.hpp's c: 1, independent bins
};

struct PsiRise {
  LinearFit line;             // Psi = a + b log10 s over the steepest window
  double s_from = 0, s_to = 0;  // the window's smallest and largest slip
  double decades = 0, decades_err = 0;
  double log10_slip_half = 0, log10_slip_half_err = 0;  // where the line crosses Psi = 0.5
  std::size_t below = 0;  // bins with Psi + 2 sigma < 0.2 at slips under the window
  std::size_t above = 0;  // bins with Psi - 2 sigma > 0.8 at slips from s_from on
  bool ok() const { return line.ok() && line.slope > 0; }  // a rise was found
};

// The window's fits take the bins with s > slip_sigmas sigma_s and a finite Psi with an
// error > 0; the plateaus' counts take every bin with a finite slip, Psi and error > 0.
PsiRise steepest_psi_rise(std::span<const double> slip, std::span<const double> slip_err, std::span<const double> psi,
                          std::span<const double> psi_err, const PsiRiseRule& rule = {});

}  // namespace granflow
