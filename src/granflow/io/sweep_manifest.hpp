#pragma once
// Reads a sweep manifest (examples/paper/sweep.toml; docs/reproduce.md has its keys):
//   [quick] chute = "FILE", shear_cell = "FILE"       overlays of `reproduce --quick`
//   [[run]] name, config, geometry [, quick = "FILE"]  one per run; its own quick overlay,
//                                                      set over the geometry's
//   [[figure]] name, caption, runs = [names]           one per figure
// Paths are relative to the manifest. Unknown keys, missing keys, duplicate names, a figure
// naming an unknown run and missing files are InputErrors naming the key.
#include <filesystem>
#include <string>

#include "granflow/reproduce/sweep_spec.hpp"

namespace granflow {

SweepSpec load_sweep_manifest(const std::filesystem::path& file);

// The config text a run of the sweep executes: its paper-parameter file, and under --quick
// the overlay of its geometry set over it, then the run's own quick overlay if it has one
// (checked merges: a bad key is named at its file and line). Throws InputError when the
// run's declared geometry is not its config's scene.
std::string sweep_run_config(const SweepSpec& sweep, const SweepRun& run, bool quick);

}  // namespace granflow
