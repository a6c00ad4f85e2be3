#include "granflow/analysis/averaging_stationarity.hpp"

#include <algorithm>

#include "granflow/io/profile_csv.hpp"
#include "granflow/measure/steady_state.hpp"

namespace granflow {

std::optional<AveragingStationarity> averaging_stationarity(const std::filesystem::path& thermo_csv, double start,
                                                            double end, double sfd_window, double tolerance) {
  const CsvTable table = read_csv_table(thermo_csv);
  const std::vector<double> time = table.numbers("time");
  const bool with_top = std::find(table.names.begin(), table.names.end(), "top_height") != table.names.end();
  std::vector<std::vector<double>> columns;  // read first: a missing column is an error at any length
  const std::vector<std::string> names = sfd_signal_names(with_top);
  for (const std::string& name : names) columns.push_back(table.numbers(name));
  std::vector<std::size_t> rows;
  for (std::size_t i = 0; i < time.size(); ++i)
    if (time[i] >= start && time[i] <= end) rows.push_back(i);
  if (rows.size() < SteadyStateDetector::min_samples) return std::nullopt;
  AveragingStationarity out;
  out.tolerance = tolerance;
  out.sfd_window = sfd_window;
  out.stationary = true;
  const double allowed_change = tolerance * (end - start) / sfd_window;
  std::vector<double> t(rows.size()), y(rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) t[k] = time[rows[k]];
  for (std::size_t c = 0; c < names.size(); ++c) {
    for (std::size_t k = 0; k < rows.size(); ++k) y[k] = columns[c][rows[k]];
    const DriftTest d = drift_test(t, y, SteadyStateSpec{end - start, tolerance, 3.0, 0.0});
    SignalDrift s;
    s.name = names[c];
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
