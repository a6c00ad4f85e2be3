#pragma once
// Transverse profiles against (y, z), averaged over time and x (SPEC.md §5):
// phi, v_x, T, and v_x(y, z) / <v_x(z)>, T(y, z) / <T(z)>.
// Kernel: in z the sphere slab kernel of profile_z.hpp (bins yz_bin_height thick); in y
// the grain goes whole into the bin of its centre (ny bins across [-W/2, W/2]; a centre
// pressed a little beyond a sidewall counts in the edge bin). Summed over y, the bins give
// exactly the z-profile sums at that bin height, which is what <.(z)> is: a separate
// row accumulator, so <v_x(z)> and <T(z)> are the y-averaged values of the paper. The
// paper (§4) defines T_ij = <u_i u_j> - <u_i><u_j> with <...> averaged "over time, along
// the x-direction and, unless specified, along the y-direction", which is what the row
// does: its T includes the spread of the mean v_x across y, Var_y(v_x)/3 (up to 10-18 %
// of T near the chute's surface, 4-7 % in the shear cell's band, from a review), and is
// not the mean over y of T(y, z). So the mass-weighted mean of T(y, z)/<T(z)> over a row
// is below 1 where the mean flow varies across y.
// T is the trace of T_ij / 3 with the mean flow removed to first order in z (fluctuations.hpp).
// Errors of the ratios combine the relative errors of numerator and row as if
// independent; they are positively correlated, so this overestimates the error.
// Rows: bins with mobile mass whose row has <v_x(z)> != 0 and <T(z)> > 0 (no NaN).
#include <string>

#include "granflow/measure/binned_series.hpp"
#include "granflow/measure/profile_z.hpp"
#include "granflow/measure/slab_kernel.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

namespace pyz {
enum : std::size_t { volume, m, mvx, mvy, mvz, mv2, ms, mss, msvx, msvy, msvz, dim };
}

struct YzGrid {
  BinGrid z;
  std::size_t ny = 10;
  double width = 10;  // W, <d>

  double dy() const { return width / static_cast<double>(ny); }
  std::size_t column(double y) const;
  double centre_y(std::size_t j) const { return -0.5 * width + (static_cast<double>(j) + 0.5) * dy(); }
};

// The sums of every (y, z) bin (columns = ny) and of every z row (its sum over y).
struct YzSample {
  BinnedSample bins;
  BinnedSample rows;
};
YzSample sample_profile_yz(const World& w, const YzGrid& grid);

double yz_temperature(std::span<const double> a);
std::string profile_yz_header();
std::string profile_yz_rows(const BinnedSeries& bins, const BinnedSeries& rows, const YzGrid& grid, double lx);

}  // namespace granflow
