#pragma once
// The subcommands of the granflow executable, one file each.
#include <CLI/CLI.hpp>

namespace granflow::cli {

// Each registers its options on the app and returns a callback run when chosen; the
// callback's return value is the process exit code.
using Command = std::function<int()>;

Command add_run_command(CLI::App& app);
Command add_bench_command(CLI::App& app);
Command add_analyze_command(CLI::App& app);
Command add_plot_command(CLI::App& app);
Command add_export_command(CLI::App& app);
Command add_reproduce_command(CLI::App& app);
Command add_convergence_command(CLI::App& app);
Command add_compare_command(CLI::App& app);

// The embedded default example (examples/chute_default.toml, compiled in).
const char* default_example_config();

}  // namespace granflow::cli
