#pragma once
// Runs a sweep's simulations as child `granflow run` processes, several at a time, and
// makes the sweep resumable after a kill. Each run owns a directory:
//   <dir>/input.toml          the exact config it runs (written before it starts)
//   <dir>/run.log             its stdout and stderr
//   <dir>/reproduce.done      written after a successful finish (exit 0, with or without an
//                             SFD state): the checksum of input.toml, then the run's wall time
// A run is skipped when reproduce.done matches the config it would run; continued from
// <dir>/checkpoint.gfc when input.toml matches and that checkpoint can be continued (it
// reads, and its run record is of this granflow); else started anew, saying why when a
// checkpoint was there.
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "granflow/core/stop_request.hpp"

namespace granflow {

struct SweepJob {
  std::string name;
  std::filesystem::path dir;
  std::string config_text;  // the full config (paper parameters, with the overlay applied)
};

enum class JobState { finished, resumable, fresh };

// What would happen to this job now (see the header comment).
JobState job_state(const SweepJob& job);
// Its reproduce.done says it finished with its current config (its results not looked at:
// job_state also asks that they can be read).
bool finished_with_current_config(const SweepJob& job);

struct JobResult {
  std::string name;
  JobState state_before = JobState::fresh;
  bool invoked = false;   // this invocation started the child (false: skipped or not run)
  int status = 0;         // the child's exit status (0 for a skipped finished run)
  bool stopped = false;   // stopped at a checkpoint when the sweep was asked to stop
  double seconds = 0;     // the run's wall time: of this invocation, or as recorded when it finished
  std::string unusable_checkpoint;  // why a checkpoint in its directory cannot be continued ("": none, or usable)
};

// The jobs as they stand, none run (`reproduce --report-only`): a finished job carries the wall
// time recorded in its reproduce.done.
std::vector<JobResult> job_results_without_running(const std::vector<SweepJob>& jobs);

// Runs every job not finished, at most `parallel` at once, each with `threads` OpenMP
// threads; prints a line when a run starts and ends. Returns one result per job, in order.
// Once `stop` holds a signal, no run is started and each running one is sent SIGTERM, so
// that it stops at its next step with a checkpoint (`granflow run` does); the sweep
// returns when they have, and the same sweep invoked again resumes them. The runs share
// the sweep's process group (a Ctrl-C, or `timeout`, reaches them at once too) and stop
// as well when the sweep ends without telling them (`granflow run --stop-with-parent`).
std::vector<JobResult> run_sweep(const std::vector<SweepJob>& jobs, int parallel, int threads, std::ostream& log,
                                 const StopRequest* stop = nullptr);

}  // namespace granflow
