#pragma once
// `granflow run`: build (or restore) a world, step it to the configured duration with
// its observers, and write the outputs (docs/config.md lists them):
//   <dir>/config.toml           the resolved configuration
//   <dir>/thermo.csv            global quantities every output.thermo_interval
//   <dir>/snapshots/*.vtu, grains.pvd   ParaView particle snapshots
//   <dir>/checkpoint.gfc        latest checkpoint (restart with --restart)
//   <dir>/blowup_last_good.gfc  only after a blow-up: the last state that passed the guard
#include <filesystem>
#include <optional>
#include <ostream>

#include "granflow/run/run_spec.hpp"
#include "granflow/core/stop_request.hpp"

namespace granflow {

struct RunOutcome {
  bool blew_up = false;
  std::string message;           // the blow-up diagnosis
  std::uint64_t steps_taken = 0;
  double wall_seconds = 0;
  std::size_t grains = 0;        // real grains, glued included
  int stopped_by = 0;            // the signal of a stop request the run obeyed (0: it ran to its end)
  std::filesystem::path checkpoint;  // where the stopped run's state went ("": stopped before it had one)
};

// measure_afresh (with a restart only): the checkpoint's measurement (SFD detection and
// accumulators) is dropped and the config's [measure] starts anew at the restart, so a run
// whose averaging is done, or was unsteady, can be continued and measured again, with other
// [measure] keys if need be. Without it a restart continues the measurement, bit for bit.
//
// stop: once it holds a signal number the run stops at the end of the step under way
// (within about kStopLatencySeconds of wall time), writes checkpoint.gfc and returns with
// stopped_by set, writing no final snapshot and no averages: a restart from that
// checkpoint goes on with the same bits as if the run had not stopped.
RunOutcome run_simulation(const SimulationSpec& spec, const std::optional<std::filesystem::path>& restart,
                          std::ostream& log, bool measure_afresh = false, const StopRequest* stop = nullptr);

// The wall time a run may take to notice a stop request: its stretches of steps between two
// looks are cut to about this much.
inline constexpr double kStopLatencySeconds = 0.5;

}  // namespace granflow
