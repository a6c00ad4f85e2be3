#pragma once
// The run's own bookkeeping, kept in every checkpoint so a restarted run continues its
// log and snapshot series as if it had never stopped: the thermo rows so far and the
// list of snapshot files, and the measurement's accumulators. Serialized as text (it is
// small and easy to inspect), except the measurement and solver states and the solver log:
// length-prefixed byte blocks.
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace granflow {

struct RunRecord {
  std::string thermo_rows;  // CSV lines (no header)
  std::vector<std::pair<double, std::string>> snapshots;  // (time, file relative to the output dir)
  std::string measure_state;  // Measurement::save() bytes ([measure] enabled), "" otherwise
  std::string solver_state;   // contact dynamics: its records (io/cd_records_io.hpp), "" otherwise
  std::string solver_rows;    // contact dynamics: the per-step solver log so far (CSV lines)

  std::string serialize() const;
  // Throws InputError(where, …) on a malformed blob.
  static RunRecord parse(std::string_view blob, const std::string& where);
};

}  // namespace granflow
