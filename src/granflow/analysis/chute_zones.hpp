#pragma once
// Zones of a confined chute flow (paper §3.1), from the y-averaged profiles v_x(z), phi(z).
// From the top down: A gaseous layer, B flow zone (linear v_x), C buffer, D creep
// (exponential v_x). The rules, in the order they are applied (h = bin width):
//  1. Surface: the highest bin with phi >= phi_empty; A's top is that bin's upper edge.
//  2. Dense bins: from the bottom up to (excluding) the first bin above the densest bin with
//     phi < phi_gas. Bins above are gaseous whatever v_x does.
//  3. B seed: among the windows of seed_bins consecutive dense bins, the one whose weighted
//     linear fit of v_x has the largest slope (the flow zone carries the largest, uniform
//     shear rate; a window straddling a bend has a smaller mean slope).
//  4. B growth (region_growth.hpp) over the dense bins on v_x, with k_sigma, max_fail and
//     the model tolerance tol_j = lin_tol |v_j| (v_x "almost linear": without it, very
//     precise averages would reject any curvature and B would shrink to the seed).
//  5. Upper limit of B = lower limit of A: upper edge of the highest accepted bin (the
//     upper location where v_x differs significantly from linearity, or where phi drops
//     below phi_gas). Lower limit of B: the depth where the line crosses v_x = 0,
//     z0 = -a/b with its propagated fit error (paper: "the depth at which the linear fit
//     intercepts the vertical axis"). A is the paper's "very dilute gaseous zone atop the
//     flow", so B's upper edge must lie within a_reach of the dense bins' top (rule 2): a
//     line that ends deeper, inside the dense grains, has a curved profile above it and no
//     gas (a flow sheared over its whole depth, Bagnold-like at mu_pw = 0), and no B is
//     found.
//  6. D: the bins below z0 with v_x > min_signal sigma_v, kept to their unbroken run that
//     reaches up towards z0 (deep creep at its noise floor passes the signal test in single
//     bins by chance; such bins below a gap are upward noise, which would bias the length
//     long). The seed is the lowest seed_bins of that run; the exponential (a line through
//     ln v_x) is grown the same way with tolerance ln_tol on ln v_x. D spans the accepted bins' outer edges; its
//     characteristic length l (v_x = A exp(z / l)) and error come from the fit.
//  7. C: from the top of D to z0 (thickness clamped at 0 when they overlap).
#include <cstddef>
#include <limits>
#include <span>

#include "granflow/analysis/exponential_fit.hpp"
#include "granflow/analysis/linear_fit.hpp"
#include "granflow/analysis/zone_limit.hpp"

namespace granflow {

struct ChuteZoneRules {
  double phi_empty = 1e-3;
  double phi_gas = 0.1;
  std::size_t seed_bins = 5;
  double k_sigma = 3.0;
  std::size_t max_fail = 2;
  double lin_tol = 0.005;
  double ln_tol = 0.01;
  double min_signal = 2.0;
  double a_reach = 5.0;  // <d>: B's top at most this far below the dense bins' top (rule 5)
  double bin_correlation = 0.0;  // c of bin_correlation.hpp; 0: from the bin width (sphere kernel)
};

struct ChuteProfileView {
  std::span<const double> z, phi, vx, vx_err;
};

struct ChuteZones {
  double bin_width = std::numeric_limits<double>::quiet_NaN();  // NaN (null) with fewer than 2 bins
  double bin_correlation = std::numeric_limits<double>::quiet_NaN();  // c the fits' errors carry (bin_correlation.hpp)
  bool flow_found = false;
  bool creep_found = false;
  ZoneLimit surface;   // top of A
  ZoneLimit a_bottom;  // = top of B
  ZoneLimit b_bottom;  // z0, the line's intercept
  ZoneLimit d_top;     // = bottom of C
  ZoneLimit d_bottom;
  ZoneLimit a, b, c, d;  // thicknesses
  LinearFit flow_fit;    // v_x = a + b z over the accepted B bins (b: the shear rate)
  ExponentialFit creep_fit;
  double flow_fit_zlo = 0.0, flow_fit_zhi = 0.0;  // centres of the bins B's fit used
};

ChuteZones detect_chute_zones(const ChuteProfileView& p, const ChuteZoneRules& rules = {});

}  // namespace granflow
