#pragma once
// The subcommands of the granflow executable, one file each.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include "granflow/core/error.hpp"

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

// The check of a real-valued option: CLI11's ranges let NaN through (it fails every
// comparison), and an infinite value is never meant. A string that is not a number is
// left to CLI11's own conversion error.
inline CLI::Validator finite_number() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        char* end = nullptr;
        const double v = std::strtod(s.c_str(), &end);
        if (end == s.c_str() || *end != '\0' || std::isfinite(v)) return "";
        return "must be a finite number, got " + s;
      },
      "FINITE");
}

// An output path given on the command line: non-empty, and not an existing file where a
// directory (`dir` true) or an existing directory where a file is wanted. Checked before any
// work, so that a wrong path is an input error (exit 2) and nothing is half-written.
inline void check_output_path(const char* option, const std::string& path, bool dir) {
  namespace fs = std::filesystem;
  if (path.empty()) throw InputError(option, "must name a path, got \"\"");
  if (dir && fs::exists(path) && !fs::is_directory(path))
    throw InputError(path, fmt::format("({}) exists and is not a directory", option));
  if (!dir && fs::is_directory(path)) throw InputError(path, fmt::format("({}) is a directory, not a file", option));
}

// The embedded default example (examples/chute_default.toml, compiled in).
const char* default_example_config();

}  // namespace granflow::cli
