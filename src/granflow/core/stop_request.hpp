#pragma once
// A request to stop a run before its end, at the next step boundary, with a checkpoint:
// the number of the signal that asked (SIGINT, SIGTERM), 0 while none has. The CLI's signal
// handlers set it (apps/granflow/stop_signals.hpp); the run loop and the sweep runner read
// it between their stretches of work. Lock-free, so that a signal handler may store to it.
#include <atomic>
#include <stdexcept>
#include <string>

namespace granflow {

using StopRequest = std::atomic<int>;
static_assert(StopRequest::is_always_lock_free, "a signal handler stores to it");

// 0 when there is no request object or nothing has asked yet; else the signal's number.
inline int stop_signal(const StopRequest* stop) { return stop ? stop->load() : 0; }

// Thrown by work that has no state worth a checkpoint yet (a scene's pour of its bumpy
// walls) when a stop is requested: the run then ends at once, with nothing written.
struct StopRequested : std::runtime_error {
  int signal;
  explicit StopRequested(int sig) : std::runtime_error("stop requested"), signal(sig) {}
};

inline void throw_if_stop_requested(const StopRequest* stop) {
  if (const int sig = stop_signal(stop); sig != 0) throw StopRequested(sig);
}

// "SIGTERM", "SIGINT", or "signal N": for the messages that say why a run stopped.
std::string signal_name(int signal);

}  // namespace granflow
