#pragma once
// SIGINT and SIGTERM ask `granflow run` and `granflow reproduce` to stop at the next step
// boundary, with a checkpoint, instead of killing them in the middle of a step (and a
// sweep's runs with them, or not at all). The handlers store the signal's number in one
// StopRequest: the process's only global object, because a signal handler has no other way
// to reach the run. They are one-shot: a second Ctrl-C kills at once.
#include "granflow/run/stop_request.hpp"

namespace granflow::cli {

const StopRequest& install_stop_signals();

}  // namespace granflow::cli
