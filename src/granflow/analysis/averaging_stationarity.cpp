#include "granflow/analysis/averaging_stationarity.hpp"

#include <algorithm>
#include <cmath>

#include "granflow/io/profile_csv.hpp"
#include "granflow/measure/steady_state.hpp"

namespace granflow {

namespace {

// Indices of the rows in [start, end], the later of two rows at or past the same time
// (a restart writes its rows again from the checkpoint's time on).
std::vector<std::size_t> window_rows(const std::vector<double>& t, double start, double end) {
  std::vector<std::size_t> kept;
  for (std::size_t i = 0; i < t.size(); ++i) {
    while (!kept.empty() && t[kept.back()] >= t[i]) kept.pop_back();
    kept.push_back(i);
  }
  std::vector<std::size_t> out;
  for (std::size_t i : kept)
    if (t[i] >= start && t[i] <= end) out.push_back(i);
  return out;
}

}  // namespace

std::optional<AveragingStationarity> averaging_stationarity(const std::filesystem::path& thermo_csv, double start,
                                                            double end, double sfd_window, double tolerance) {
  const CsvTable table = read_csv_table(thermo_csv);
  const std::vector<double> time = table.numbers("time");
  const std::vector<std::size_t> rows = window_rows(time, start, end);
  if (rows.size() < SteadyStateDetector::min_samples) return std::nullopt;
  std::vector<std::string> names{"kinetic_translational", "flow_rate"};
  if (std::find(table.names.begin(), table.names.end(), "top_height") != table.names.end())
    names.emplace_back("top_height");
  AveragingStationarity out;
  out.tolerance = tolerance;
  out.sfd_window = sfd_window;
  const double allowed_change = tolerance * (end - start) / sfd_window;
  out.stationary = true;
  std::vector<double> t(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) t[k] = time[rows[k]];
  for (const std::string& name : names) {
    const std::vector<double> column = table.numbers(name);
    std::vector<double> y(rows.size());
    for (std::size_t k = 0; k < rows.size(); ++k) y[k] = column[rows[k]];
    const DriftTest d = drift_test(t, y, SteadyStateSpec{end - start, tolerance, 3.0});
    SignalDrift s;
    s.name = name;
    const double scale = d.scale > 0.0 ? d.scale : 1.0;
    s.change = d.change / scale;
    s.spread = d.spread / scale;
    s.slope_sigmas = d.slope_err > 0.0 ? d.slope / d.slope_err : 0.0;
    s.samples = rows.size();
    s.stationary = s.change <= allowed_change && s.spread <= tolerance;
    out.stationary = out.stationary && s.stationary;
    out.signals.push_back(s);
  }
  return out;
}

}  // namespace granflow
