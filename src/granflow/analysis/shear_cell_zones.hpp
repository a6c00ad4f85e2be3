#pragma once
// Zones of the confined shear cell (paper §3.1; the bottom moves at V, the loaded top wall
// is at rest in x). Rules (h = bin width; u(z) = (v_x - v_top)/(v_bottom - v_top) with
// v_bottom, v_top the lowest and highest bins, so u falls from 1 to 0 across the cell):
//  1. Central plug: the longest run of consecutive bins over which u is flat (varies by at
//     most 2 plug_eps times its mean: relative, so that a slowly decaying creep profile is
//     no plug), with mean u in [wall_eps, 1 - wall_eps] (it moves at a speed distinct from
//     both walls) and at least max(plug_min_bins, plug_min_fraction of all bins). Found
//     → regime central_plug, two bands: bottom band below it, top band above it.
//  2. Otherwise z_half, where u first falls below 1/2 (linear interpolation), decides: in
//     the lower half of the cell → bottom localisation, upper half → top localisation
//     (the largest velocity drop, hence the largest shear rate, sits near that wall).
//     Within regime_margin of mid-height neither wall holds the shear: undetermined.
//  3. Bottom localisation: E (shear band) and F (creep) are two exponentials of ln v_x on
//     the bins with v_x > min_signal sigma above the moving wall (the lowest bins with
//     u > 1 - plug_eps move with it and are skipped; E's thickness starts above them), up
//     to the first bin without signal (above it, the bins that pass are noise).
//     Every break j (each side >= min_segment bins) is tried with independent line fits on
//     both sides; the break minimises the total
//     chi2. It lies midway between the last E bin and the first F bin; its error is half
//     the z-range of breaks with chi2(j) - chi2_min <= max(1, chi2_min/dof) (the Delta
//     chi2 = 1 interval, scaled by the fit quality as the PDG scale factor does and by the
//     bins' correlation c of bin_correlation.hpp; dof = n - 5: two lines and the break), and
//     at least h/2. The least chi2 is a break only if the two slopes differ by more than
//     break_sigmas standard errors (every fit's errors here are scaled by
//     sqrt(c max(1, chi2/dof)), bin_correlation.hpp); a single exponential has no E/F
//     limit, and E, F stay undetermined. Lengths l_E, l_F (signed: negative, v falls with
//     z) from the two fits.
//     E runs from the lower edge of its first fitted bin (above the skipped wall bins).
//  4. Top localisation: the plug is the flat run (as in 1) from the lowest bin; the band
//     is above it. The plug speed is the weighted mean of v_x over the middle half of the
//     plug (its edges lean towards the bands). The band's length is the exponential fit of
//     v_plug - v_x (the deficit relative to the plug, growing towards the top wall), on
//     the band's bins below those moving with the top wall (u < plug_eps: the deficit
//     saturates at v_plug there), down to the first bin without a deficit > min_signal
//     sigma.
#include <cstddef>
#include <limits>
#include <span>
#include <string>

#include "granflow/analysis/exponential_fit.hpp"
#include "granflow/analysis/zone_limit.hpp"

namespace granflow {

enum class ShearRegime { undetermined, bottom_localised, top_localised, central_plug };
std::string to_string(ShearRegime r);

struct ShearCellRules {
  double plug_eps = 0.05;
  double wall_eps = 0.15;
  std::size_t plug_min_bins = 5;
  double plug_min_fraction = 0.2;
  std::size_t min_segment = 3;
  double min_signal = 2.0;
  double break_sigmas = 3.0;   // E and F slopes must differ by this many standard errors
  double regime_margin = 1.0;  // <d>: z_half this close to mid-height decides no regime
  double bin_correlation = 0.0;  // c of bin_correlation.hpp; 0: from the bin width (sphere kernel)
};

struct ShearCellProfileView {
  std::span<const double> z, vx, vx_err;
};

struct ShearCellZones {
  ShearRegime regime = ShearRegime::undetermined;
  double bin_width = std::numeric_limits<double>::quiet_NaN();  // NaN (null) with too few bins
  double bin_correlation = std::numeric_limits<double>::quiet_NaN();  // c the fits' errors carry (bin_correlation.hpp)
  double z_half = std::numeric_limits<double>::quiet_NaN();     // where u = 1/2
  ZoneLimit bottom, top;  // edges of the profile (outer edges of the end bins)
  // Bottom localisation.
  ZoneLimit ef_break;
  ZoneLimit e_bottom;  // lower edge of E's first fitted bin (the wall's bins lie below)
  ZoneLimit e, f;      // thicknesses
  ExponentialFit e_fit, f_fit;
  // Plug (central plug and top localisation).
  ZoneLimit plug_bottom, plug_top;
  ZoneLimit plug_velocity;
  ZoneLimit bottom_band, top_band;  // thicknesses
  ExponentialFit top_band_fit;      // top localisation: v_plug - v_x = A exp(z / l)
  ZoneLimit top_band_fit_top;       // upper edge of the band's fitted bins (the wall's lie above)
};

ShearCellZones detect_shear_cell_zones(const ShearCellProfileView& p, const ShearCellRules& rules = {});

}  // namespace granflow
