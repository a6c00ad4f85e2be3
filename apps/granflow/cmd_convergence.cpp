// `granflow convergence RESULT_DIR [--from T] [--to T] [--budget N]`: how a contact-dynamics
// run's solver converged over a window of time (analysis/convergence_stats.hpp).
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "granflow/analysis/convergence_stats.hpp"

namespace granflow::cli {

Command add_convergence_command(CLI::App& app) {
  struct Options {
    std::string dir;
    ConvergenceWindow window;
  };
  auto o = std::make_shared<Options>();
  CLI::App* sub = app.add_subcommand("convergence", "Sweeps per step of a contact-dynamics run (solver.csv): histogram, tail");
  sub->add_option("result_dir", o->dir, "Result directory (holding solver.csv)")->required();
  sub->add_option("--from", o->window.from, "First time counted, sqrt(<d>/g)")->check(finite_number());
  sub->add_option("--to", o->window.to, "Last time counted, sqrt(<d>/g)")->check(finite_number());
  sub->add_option("--budget", o->window.budget, "Count the steps above this many sweeps")
      ->check(finite_number())
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  return [o]() {
    const ConvergenceStats s = convergence_stats(std::filesystem::path(o->dir) / "solver.csv", o->window);
    std::cout << format_convergence(s, o->window);
    return 0;
  };
}

}  // namespace granflow::cli
