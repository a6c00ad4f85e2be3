// `granflow plot RESULT_DIR [RESULT_DIR ...] [-o OUT_DIR]`: the paper's figure types as PNG
// and SVG, drawn by scripts/plot/plot_results.py (python3 + matplotlib, Agg backend). The
// script is found in the source tree the executable was built from (GRANFLOW_SOURCE_DIR,
// set by CMake) unless --script names another. The interpreter is --python, else the
// system /usr/bin/python3 (where Debian's python3-matplotlib lives; a pyenv or venv python3
// first on PATH usually lacks it), else python3 on PATH.
//
// The profile files are read first by granflow's own readers, so a damaged one is an
// InputError naming its file and line (exit 2) rather than a traceback; the figures are
// drawn into OUT_DIR.partial and moved into OUT_DIR only once the script has drawn them
// all, so a failed plot leaves OUT_DIR as it was.
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "commands.hpp"
#include "granflow/core/error.hpp"
#include "granflow/io/profile_csv.hpp"
#include "granflow/reproduce/child_process.hpp"

namespace granflow::cli {

namespace {

struct PlotArgs {
  std::vector<std::string> dirs;
  std::string out;
  std::string script = std::string(GRANFLOW_SOURCE_DIR) + "/scripts/plot/plot_results.py";
  std::string python = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
};

namespace fs = std::filesystem;

// Reads each profile file of a result directory that exists, as analyze and the sweep do,
// and the JSON files the script labels and annotates with.
void check_profiles(const fs::path& dir) {
  const fs::path p = dir / "profiles";
  for (const fs::path& json : {dir / "measure.json", dir / "summary.json"})
    if (fs::exists(json)) read_measure_json(json);
  if (fs::exists(p / "measure.json")) run_info(read_measure_json(p / "measure.json"), p / "measure.json");
  if (fs::exists(p / "profile_z.csv")) read_profile_z(p / "profile_z.csv");
  if (fs::exists(p / "wall_z.csv")) read_wall_z(p / "wall_z.csv");
  if (fs::exists(p / "profile_yz.csv")) read_profile_yz(p / "profile_yz.csv");
  for (const char* name : {"kappa_z.csv", "psi_z.csv"})  // analysis outputs: nan where a fit has too few points
    if (fs::exists(p / name)) read_csv_table(p / name);
}

// Moves every file drawn into `partial` into `out`, then removes `partial`.
void publish(const fs::path& partial, const fs::path& out) {
  fs::create_directories(out);
  for (const fs::directory_entry& e : fs::directory_iterator(partial)) fs::rename(e.path(), out / e.path().filename());
  fs::remove_all(partial);
}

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
    for (const auto& d : args->dirs) check_profiles(d);
    const fs::path out = args->out.empty() ? fs::path(args->dirs.front()) / "figures" : fs::path(args->out);
    if (fs::exists(out) && !fs::is_directory(out)) throw InputError(out.string(), "exists and is not a directory");
    fs::path partial = out;
    partial += ".partial";
    fs::remove_all(partial);
    std::vector<std::string> argv{args->python, args->script, "-o", partial.string()};
    argv.insert(argv.end(), args->dirs.begin(), args->dirs.end());
    const int rc = wait_process(spawn_process(argv));
    if (rc != 0) {
      fs::remove_all(partial);
      std::cerr << "plot: " << args->script << " exited with status " << rc << "; " << out.string()
                << " left as it was\n";
      return 1;
    }
    try {
      publish(partial, out);
    } catch (...) {
      fs::remove_all(partial);  // nothing half-published left beside OUT_DIR
      throw;
    }
    return 0;
  };
}

}  // namespace granflow::cli
