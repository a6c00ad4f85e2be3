#include "granflow/analysis/convergence_stats.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "granflow/core/error.hpp"
#include "granflow/io/profile_csv.hpp"
#include "granflow/solver/contact_dynamics/cd_state.hpp"

namespace granflow {

namespace {

// The integer a column holds (sweeps, the converged flag): InputError at a fraction.
int whole(double v, const CsvTable& t, std::size_t row, const char* column) {
  if (!(v >= 0.0) || v != std::floor(v) || v > 1e9)
    throw InputError(fmt::format("{}:{}", t.file.string(), t.lines[row]),
                     fmt::format("column '{}': {} is not a count", column, v));
  return static_cast<int>(v);
}

}  // namespace

ConvergenceStats convergence_stats(const std::filesystem::path& solver_csv, const ConvergenceWindow& window) {
  const CsvTable t = read_csv_table(solver_csv);
  // counts and times are finite in every row (a nan there is a damaged log, named by its
  // line); the penetration is nan on the step that blew up, which the log keeps
  const std::vector<double> time = t.finite_numbers("time"), sweeps = t.finite_numbers("iterations"),
                            converged = t.finite_numbers("converged"), contacts = t.finite_numbers("contacts"),
                            active = t.finite_numbers("active"), penetration = t.numbers("max_penetration");
  for (std::size_t r = 0; r < time.size(); ++r)
    if (contacts[r] < 0.0 || active[r] < 0.0 || active[r] > contacts[r])
      throw InputError(fmt::format("{}:{}", t.file.string(), t.lines[r]),
                       fmt::format("columns 'contacts' and 'active': {} and {}, expected 0 <= active <= contacts",
                                   contacts[r], active[r]));
  ConvergenceStats s;
  s.histogram.assign(kSweepBins, 0);
  const auto has_column = [&t](const char* name) {
    return std::find(t.names.begin(), t.names.end(), name) != t.names.end();
  };
  const auto optional_column = [&](const char* name) {
    return has_column(name) ? t.finite_numbers(name) : std::vector<double>{};
  };
  s.has_shadow = has_column("shadow_iterations");
  // a shadow's columns come together: one missing is an InputError naming it (the two time
  // columns are optional together: logs written before they were added have neither)
  const std::vector<double> shadow_sweeps = s.has_shadow ? t.finite_numbers("shadow_iterations") : std::vector<double>{},
                            shadow_converged = s.has_shadow ? t.finite_numbers("shadow_converged") : std::vector<double>{},
                            solve_seconds = optional_column("solve_seconds"),
                            shadow_seconds = optional_column("shadow_seconds");
  if (solve_seconds.empty() != shadow_seconds.empty())
    throw InputError(fmt::format("{}:{}", t.file.string(), t.header_line),
                     "one of the columns 'solve_seconds' and 'shadow_seconds' without the other");
  const bool timed = s.has_shadow && !solve_seconds.empty();
  double sum_solve = 0, sum_shadow_time = 0;
  double sum_sweeps = 0, sum_contacts = 0, sum_active = 0, sum_shadow = 0;
  for (std::size_t r = 0; r < time.size(); ++r) {
    if (!std::isfinite(time[r]))
      throw InputError(fmt::format("{}:{}", t.file.string(), t.lines[r]), "column 'time': not a finite number");
    if (time[r] < window.from || time[r] > window.to) continue;
    const int n = whole(sweeps[r], t, r, "iterations");
    const int ok = whole(converged[r], t, r, "converged");
    if (s.steps == 0) s.first_time = time[r];
    s.last_time = time[r];
    ++s.steps;
    sum_sweeps += n;
    sum_contacts += contacts[r];
    sum_active += active[r];
    if (n > s.max_sweeps || s.steps == 1) {
      s.max_sweeps = n;
      s.max_sweeps_time = time[r];
    }
    if (n > window.budget) ++s.over_budget;
    if (ok == 0) ++s.capped;
    // a NaN interpenetration (a blown-up step) is kept, not lost in a comparison
    if (std::isnan(penetration[r]) || penetration[r] > s.max_penetration) s.max_penetration = penetration[r];
    ++s.histogram[sweep_bin(n)];
    if (s.has_shadow) {
      const int m = whole(shadow_sweeps[r], t, r, "shadow_iterations");
      sum_shadow += m;
      s.shadow_max_sweeps = std::max(s.shadow_max_sweeps, m);
      if (m > window.budget) ++s.shadow_over_budget;
      if (whole(shadow_converged[r], t, r, "shadow_converged") == 0) ++s.shadow_capped;
      if (m < n) ++s.shadow_fewer;
      if (m > n) ++s.shadow_more;
      if (timed) {
        sum_solve += solve_seconds[r];
        sum_shadow_time += shadow_seconds[r];
      }
    }
  }
  if (s.steps == 0)
    throw InputError(solver_csv.string(), fmt::format("no step between t = {} and t = {}", window.from, window.to));
  const auto n = static_cast<double>(s.steps);
  s.mean_sweeps = sum_sweeps / n;
  s.mean_contacts = sum_contacts / n;
  s.mean_active = sum_active / n;
  s.shadow_mean_sweeps = sum_shadow / n;
  s.solve_ms = 1e3 * sum_solve / n;
  s.shadow_ms = 1e3 * sum_shadow_time / n;
  return s;
}

std::string format_convergence(const ConvergenceStats& s, const ConvergenceWindow& window) {
  std::string text = fmt::format(
      "steps: {} (t = {} to {})\n"
      "sweeps per step: mean {:.1f}, max {} (t = {})\n"
      "steps over {} sweeps: {} ({:.2f} %), capped (not converged): {}\n"
      "contacts per step: {:.0f} candidates, {:.0f} active; largest interpenetration {:.3g} <d>\n"
      "histogram of sweeps per step:{}\n",
      s.steps, s.first_time, s.last_time, s.mean_sweeps, s.max_sweeps, s.max_sweeps_time, window.budget,
      s.over_budget, 100.0 * static_cast<double>(s.over_budget) / static_cast<double>(s.steps), s.capped,
      s.mean_contacts, s.mean_active, s.max_penetration, sweep_histogram_text(s.histogram));
  std::string shadow;
  if (s.has_shadow)
    shadow = fmt::format(
        "shadow solve, same steps: mean {:.1f}, max {}; over {} sweeps: {} ({:.2f} %), capped: {}; "
        "fewer sweeps than the run on {} steps, more on {}\n",
        s.shadow_mean_sweeps, s.shadow_max_sweeps, window.budget, s.shadow_over_budget,
        100.0 * static_cast<double>(s.shadow_over_budget) / static_cast<double>(s.steps), s.shadow_capped,
        s.shadow_fewer, s.shadow_more);
  if (s.has_shadow && s.solve_ms > 0)
    shadow += fmt::format("time per step, same steps: {:.3f} ms the run's sweeps, {:.3f} ms the shadow's, its copies "
                          "included ({:.2f}x)\n",
                          s.solve_ms, s.shadow_ms, s.shadow_ms / s.solve_ms);
  return text + shadow;
}

}  // namespace granflow
