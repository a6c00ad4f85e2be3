#pragma once
// The run's output directory (`output.dir`): checked before anything is built, made only
// once everything the run continues has been checked, so that a run that cannot write, or
// a restart that is refused, leaves the file system as it was. Errors are InputError
// naming `output.dir`.
#include <filesystem>

namespace granflow {

// Throws unless `dir` is a writable directory or could be made as one (its nearest
// existing ancestor is a writable directory). Makes nothing.
void check_output_dir(const std::filesystem::path& dir);

// Makes `dir` and its missing parents.
void make_output_dir(const std::filesystem::path& dir);

// Removes what an earlier run left in `dir` that this run would not overwrite: the
// measurement's and the analysis's products (profiles/, summary.json), written only at a
// run's end; and, for a fresh run, the snapshots (snapshots/grains_*.vtu and .lammpstrj,
// grains.pvd), checkpoint.gfc, blowup_last_good.gfc, solver.csv (a soft-sphere run writes
// none) and the logs' .orphan copies. A restart keeps those: its record lists the
// snapshots it continues. Other files, in snapshots/ too, are left alone. Without it, a
// run that averaged nothing would sit beside an earlier run's profiles, and analyze would
// read them as its own.
void clear_earlier_outputs(const std::filesystem::path& dir, bool fresh);

}  // namespace granflow
