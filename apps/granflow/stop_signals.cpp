#include "stop_signals.hpp"

#include <csignal>

namespace granflow::cli {

namespace {

StopRequest stop_request{0};

extern "C" void request_stop(int signal) {
  int none = 0;
  if (stop_request.compare_exchange_strong(none, signal)) return;  // the first request
  if (signal != SIGINT) return;                                     // already stopping
  std::signal(SIGINT, SIG_DFL);  // a second Ctrl-C: die of it now
  std::raise(SIGINT);
}

}  // namespace

const StopRequest& install_stop_signals() {
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;  // system calls under way go on
  for (int signal : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction before {};
    sigaction(signal, nullptr, &before);
    if (before.sa_handler != SIG_IGN) sigaction(signal, &action, nullptr);
  }
  return stop_request;
}

}  // namespace granflow::cli
