#pragma once
// What the measurement observers do ([measure] table, docs/config.md), as plain data.
namespace granflow {

struct MeasureSpec {
  bool enabled = false;             // profiles, wall stresses and SFD detection (false: none)
  double sample_interval = 0.05;    // one sample of every observer this often, sqrt(<d>/g)
  double bin_width = 0.25;          // z bins of profile_z.csv, <d>
  double yz_bin_height = 1.0;       // z bins of profile_yz.csv, <d>
  int yz_bins_y = 10;               // y bins across the gap in profile_yz.csv
  double wall_bin_height = 0.5;     // z bins of wall_z.csv, <d>
  double gamma_half_width = 0.5;    // central difference of gamma_dot over +- this, <d>
  double sfd_window = 10.0;         // trailing window of the SFD test, sqrt(<d>/g)
  double sfd_tolerance = 0.05;      // relative change of each signal allowed over the window
  double sfd_sigmas = 3.0;          // slope significance threshold, standard errors
  double sfd_change_sigmas = 0.0;   // the change's upper bound, |b| + this SE_b, within the tolerance (0: |b|)
  double averaging_duration = 50.0; // averaging time after the SFD time, sqrt(<d>/g)
  // If the SFD state is not reached by this time, average from here anyway, labelled
  // unsteady (a flow that never settles, e.g. a chute with frictionless sidewalls);
  // 0: never. sqrt(<d>/g)
  double unsteady_averaging_start = 0.0;
};

}  // namespace granflow
