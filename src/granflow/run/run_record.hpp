#pragma once
// The run's own bookkeeping, kept in every checkpoint so a restarted run continues its
// logs and snapshot series as if it had never stopped: the lengths of thermo.csv and
// solver.csv (core/append_log.hpp: the rows stay in the files), the list of snapshot files,
// and the measurement's and solver's states. Serialized as text (it is small and easy to
// inspect), except those two states: length-prefixed byte blocks.
#include <cstdint>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace granflow {

struct RunRecord {
  std::uint64_t thermo_bytes = 0;  // length of thermo.csv at the checkpoint, header included
  std::uint64_t solver_bytes = 0;  // of solver.csv (contact dynamics; 0 otherwise)
  std::vector<std::pair<double, std::string>> snapshots;  // (time, file relative to the output dir)
  std::string measure_state;  // Measurement::save() bytes ([measure] enabled), "" otherwise
  std::string solver_state;   // contact dynamics: its records (io/cd_records_io.hpp), "" otherwise

  std::string serialize() const;
  // Throws InputError(where, …) on a malformed blob.
  static RunRecord parse(std::string_view blob, const std::string& where);
};

}  // namespace granflow
