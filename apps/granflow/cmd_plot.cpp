// `granflow plot RESULT_DIR [RESULT_DIR ...] [-o OUT_DIR]`: the paper's figure types as PNG
// and SVG, drawn by scripts/plot/plot_results.py (python3 + matplotlib, Agg backend). The
// script is found in the source tree the executable was built from (GRANFLOW_SOURCE_DIR,
// set by CMake) unless --script names another. The interpreter is --python, else the
// system /usr/bin/python3 (where Debian's python3-matplotlib lives; a pyenv or venv python3
// first on PATH usually lacks it), else python3 on PATH.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "granflow/core/error.hpp"
#include "granflow/reproduce/child_process.hpp"

namespace granflow::cli {

namespace {

struct PlotArgs {
  std::vector<std::string> dirs;
  std::string out;
  std::string script = std::string(GRANFLOW_SOURCE_DIR) + "/scripts/plot/plot_results.py";
  std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
};

}  // namespace

Command add_plot_command(CLI::App& app) {
  auto args = std::make_shared<PlotArgs>();
  CLI::App* sub = app.add_subcommand("plot", "Draw the paper's figures (PNG, SVG) from one or more result directories");
  sub->add_option("result_dirs", args->dirs, "Result directories (several: one figure, one curve each)")->required();
  sub->add_option("-o,--out", args->out, "Output directory (default: <first RESULT_DIR>/figures)");
  sub->add_option("--script", args->script, "Plotting script")->capture_default_str();
  sub->add_option("--python", args->python, "Python interpreter with matplotlib")->capture_default_str();
  return [args]() {
    for (const auto& d : args->dirs)
      if (!std::filesystem::is_directory(d)) throw InputError(d, "not a directory");
    if (!std::filesystem::exists(args->script)) throw InputError(args->script, "plotting script not found");
    const std::string out = args->out.empty() ? (std::filesystem::path(args->dirs.front()) / "figures").string() : args->out;
    std::vector<std::string> argv{args->python, args->script, "-o", out};
    argv.insert(argv.end(), args->dirs.begin(), args->dirs.end());
    const int rc = wait_process(spawn_process(argv));
    if (rc != 0) std::cerr << "plot: " << args->script << " exited with status " << rc << "\n";
    return rc == 0 ? 0 : 1;
  };
}

}  // namespace granflow::cli
