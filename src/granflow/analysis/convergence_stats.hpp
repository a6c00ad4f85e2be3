#pragma once
// How the contact-dynamics solver converged over part of a run, from the run's solver.csv
// (one row per step: sweeps, deciding norm, converged, contacts…; stepper.hpp writes it):
// what issue 5 asks to report (the histogram of sweeps per step, the slowest step, how many
// steps stay within a sweep budget), for a window of time such as the steady state only.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace granflow {

struct ConvergenceWindow {
  double from = -1e300;  // time of the first step counted (inclusive), sqrt(<d>/g)
  double to = 1e300;     // time of the last (inclusive)
  int budget = 300;      // sweeps: steps above it are counted
};

struct ConvergenceStats {
  std::uint64_t steps = 0;
  double first_time = 0, last_time = 0;  // of the steps counted
  double mean_sweeps = 0;
  int max_sweeps = 0;
  double max_sweeps_time = 0;            // the slowest step's time
  std::uint64_t over_budget = 0;         // steps with more sweeps than the window's budget
  std::uint64_t capped = 0;              // steps that hit max_iterations (converged = 0)
  double mean_contacts = 0;              // candidate contacts per step
  double mean_active = 0;                // with a nonzero impulse
  double max_penetration = 0;            // <d>; NaN if any step's was
  std::vector<std::uint64_t> histogram;  // by sweep_bin (solver/contact_dynamics/cd_state.hpp)
  // With a shadow solve (columns shadow_*: the same problems with other loop settings,
  // solver/contact_dynamics/cd_settings.hpp), the shadow's figures over the same steps and
  // the step-by-step comparison.
  bool has_shadow = false;
  double shadow_mean_sweeps = 0;
  int shadow_max_sweeps = 0;
  std::uint64_t shadow_over_budget = 0;
  std::uint64_t shadow_capped = 0;
  std::uint64_t shadow_fewer = 0;  // steps where the shadow took fewer sweeps than the run
  std::uint64_t shadow_more = 0;   // more
  double solve_ms = 0, shadow_ms = 0;  // mean wall-clock milliseconds per step of each (0: not recorded)
};

// The statistics of the rows of `solver_csv` whose time is in the window. InputError naming
// "file:line" for a missing column, a cell that is not a number or a time that is not
// finite, and naming the file when no row falls in the window.
ConvergenceStats convergence_stats(const std::filesystem::path& solver_csv, const ConvergenceWindow& window);

// A few lines of text: the window, mean and slowest step, steps over the budget and
// capped, contacts, the histogram; and the shadow's line when there is one.
std::string format_convergence(const ConvergenceStats& s, const ConvergenceWindow& window);

}  // namespace granflow
