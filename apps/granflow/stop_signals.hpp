#pragma once
// SIGINT, SIGTERM and SIGHUP ask `granflow run` and `granflow reproduce` to stop at the next
// step boundary, with a checkpoint, instead of killing them in the middle of a step. The
// handlers store the first signal's number in one StopRequest: the process's only global
// object, because a signal handler has no other way to reach the run. Once a stop is under
// way a further SIGTERM or SIGHUP is ignored (GNU timeout, for one, sends SIGTERM to the
// process and then to its whole group), and a further SIGINT kills at once (a second
// Ctrl-C). A signal the process inherited as ignored (nohup's SIGHUP, SIGINT of a
// background job in a script) stays ignored.
#include "granflow/core/stop_request.hpp"

namespace granflow::cli {

const StopRequest& install_stop_signals();

}  // namespace granflow::cli
