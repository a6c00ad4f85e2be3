// `granflow run [CONFIG.toml] [--restart FILE [--measure-afresh]]`: run a simulation from a
// config file, or the embedded default example when no file is given. SIGINT or SIGTERM
// stops it at the next step with a checkpoint (exit status 128 + the signal's number).
#include <csignal>
#include <iostream>
#include <optional>

#include <fmt/format.h>
#include <omp.h>
#include <sys/prctl.h>
#include <unistd.h>

#include "commands.hpp"
#include "stop_signals.hpp"
#include "granflow/io/config.hpp"
#include "granflow/run/simulation.hpp"

namespace granflow::cli {

namespace {
struct RunArgs {
  std::string config;
  std::string restart;
  std::string output_dir;
  int threads = 0;
  bool measure_afresh = false;
  bool stop_with_parent = false;
};

// The run is asked to stop (SIGTERM) when the process that started it ends, whatever ended
// it: a sweep killed outright leaves no run going on unwatched. The parent may have ended
// before the request was made, which the parent's id then shows.
void stop_with_parent() {
  const pid_t parent = ::getppid();
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (::getppid() != parent) ::raise(SIGTERM);
}
}  // namespace

Command add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* sub = app.add_subcommand("run", "Run a simulation (the default chute example without CONFIG)");
  sub->add_option("config", args->config, "TOML configuration file (docs/config.md)");
  CLI::Option* restart_opt = sub->add_option("--restart", args->restart, "Continue from this checkpoint (.gfc)");
  sub->add_flag("--measure-afresh", args->measure_afresh,
                "With --restart: drop the checkpoint's measurement and start [measure] anew (its keys may differ)")
      ->needs(restart_opt);
  CLI::Option* output = sub->add_option("-o,--output", args->output_dir, "Override output.dir");
  sub->add_option("--threads", args->threads, "OpenMP threads (default: OMP_NUM_THREADS, else all cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--stop-with-parent", args->stop_with_parent,
                "Stop (with a checkpoint) when the process that started the run ends (granflow reproduce's runs)");
  return [args, output]() {
    const StopRequest& stop = install_stop_signals();  // first: a signal during the config's parse counts too
    if (args->stop_with_parent) stop_with_parent();
    if (output->count() > 0) check_output_path("-o", args->output_dir, true);
    if (args->threads > 0) omp_set_num_threads(args->threads);
    SimulationSpec spec = args->config.empty() ? parse_config(default_example_config(), "default example")
                                               : load_config(args->config);
    if (!args->output_dir.empty()) spec.output.dir = args->output_dir;
    std::optional<std::filesystem::path> restart;
    if (!args->restart.empty()) restart = args->restart;
    const RunOutcome r = run_simulation(spec, restart, std::cout, args->measure_afresh, &stop);
    if (r.stopped_by != 0) {
      std::cerr << fmt::format("granflow run: stopped by {}; {}\n", signal_name(r.stopped_by),
                               r.checkpoint.empty() ? "nothing written" : "its state is in " + r.checkpoint.string());
      return 128 + r.stopped_by;  // as the shell reports a process killed by that signal
    }
    if (r.blew_up) {
      std::cerr << "error: simulation blew up: " << r.message << "\n";
      return 3;
    }
    const double rate = r.wall_seconds > 0 ? static_cast<double>(r.steps_taken * r.grains) / r.wall_seconds : 0.0;
    std::cout << fmt::format("done: {} steps in {:.1f} s ({:.3g} grain-steps/s); outputs in {}\n", r.steps_taken,
                             r.wall_seconds, rate, spec.output.dir);
    return 0;
  };
}

}  // namespace granflow::cli
