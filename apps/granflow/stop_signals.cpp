#include "stop_signals.hpp"

#include <csignal>

namespace granflow::cli {

namespace {

StopRequest stop_request{0};

extern "C" void request_stop(int signal) { stop_request.store(signal); }

}  // namespace

const StopRequest& install_stop_signals() {
  struct sigaction action {};
  action.sa_handler = request_stop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESETHAND | SA_RESTART;  // one-shot; system calls under way go on
  for (int signal : {SIGINT, SIGTERM}) sigaction(signal, &action, nullptr);
  return stop_request;
}

}  // namespace granflow::cli
