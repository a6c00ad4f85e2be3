#pragma once
// The simulation cell: periodic along x with period lx, bounded in y by sidewalls and
// open in z (a free surface: nothing is wrapped or lost along z).
namespace granflow {

// The longest cell side, <d>: positions near 10^8 <d> still resolve 10^-8 <d> in double
// precision, far below any overlap; the insertion lattice counts its sites in size_t.
inline constexpr double kMaxCellSide = 1e8;

struct Domain {
  double lx = 25.0;  // streamwise period, <d>

  // Image of coordinate x in [0, lx).
  double wrap_x(double x) const {
    double w = x - lx * static_cast<double>(static_cast<long long>(x / lx));
    if (w < 0.0) w += lx;
    if (w >= lx) w -= lx;
    return w;
  }
};

}  // namespace granflow
