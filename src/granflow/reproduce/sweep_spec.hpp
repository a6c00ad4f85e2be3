#pragma once
// The paper's study as data (examples/paper/sweep.toml, read by io/sweep_manifest.hpp):
// the runs, each a config with the paper's parameters; the reduction `--quick` applies to
// each geometry (a config overlay); and the figures, each a set of runs drawn together.
#include <filesystem>
#include <string>
#include <vector>

namespace granflow {

struct SweepRun {
  std::string name;                  // result sub-directory and label, e.g. "chute_theta40_mupw0.5"
  std::filesystem::path config;      // paper-parameter config (absolute once read)
  std::string geometry;              // "chute" or "shear_cell": which quick overlay applies
  // Under --quick, a second overlay set over the geometry's, for a run whose reduced version
  // needs more than the geometry's reduction (a slow transient's longer duration); empty: none.
  std::filesystem::path quick;
};

struct SweepFigure {
  std::string name;                  // figures/<name>/ in the report
  std::string caption;               // what the figure shows, in the paper's terms
  std::vector<std::string> runs;     // names of SweepRun, one curve each
};

struct SweepSpec {
  std::filesystem::path source;      // the manifest file
  std::filesystem::path quick_chute;       // overlay for chute runs under --quick
  std::filesystem::path quick_shear_cell;  // overlay for shear-cell runs under --quick
  std::vector<SweepRun> runs;
  std::vector<SweepFigure> figures;

  const SweepRun* find(const std::string& name) const {
    for (const SweepRun& r : runs)
      if (r.name == name) return &r;
    return nullptr;
  }
};

}  // namespace granflow
