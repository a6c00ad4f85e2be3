// granflow: discrete-element simulation of confined granular flows.
#include <iostream>
#include <map>

#include "commands.hpp"
#include "granflow/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"granflow: discrete-element simulation of confined granular flows"};
  app.require_subcommand(1);
  std::map<std::string, granflow::cli::Command> commands;
  commands["run"] = granflow::cli::add_run_command(app);
  commands["bench"] = granflow::cli::add_bench_command(app);
  commands["analyze"] = granflow::cli::add_analyze_command(app);
  commands["plot"] = granflow::cli::add_plot_command(app);
  commands["export"] = granflow::cli::add_export_command(app);
  commands["reproduce"] = granflow::cli::add_reproduce_command(app);
  commands["convergence"] = granflow::cli::add_convergence_command(app);
  commands["compare"] = granflow::cli::add_compare_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; any other command-line error is bad input: exit 2, as a
    // bad config's (CLI11's own codes, 105 and up, would tell them apart for no one).
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    for (const auto& [name, command] : commands)
      if (app.got_subcommand(name)) return command();
  } catch (const granflow::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
