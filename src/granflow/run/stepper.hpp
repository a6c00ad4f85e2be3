#pragma once
// The solver of a run (run.method): soft-sphere MD (SPEC.md §3) or contact dynamics
// (SPEC.md §4), behind the few calls the run loop makes, so the loop, the scenes and the
// observers are the same for both. Contact dynamics keeps its warm start and counters here
// and logs every step (iterations, final error, contacts, penetration) to solver.csv.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

#include "granflow/core/append_log.hpp"
#include "granflow/run/run_record.hpp"
#include "granflow/run/run_spec.hpp"
#include "granflow/solver/contact_dynamics/cd_state.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

class Stepper {
 public:
  explicit Stepper(const SimulationSpec& spec);

  bool contact_dynamics() const { return method_ == Method::contact_dynamics; }
  // A freshly built world: its time step and the solver's first evaluation.
  void prepare_fresh(World& w);
  // A restart: the solver's state from the checkpoint's run record.
  void restore(const RunRecord& record, const std::string& where);
  // n steps (none looks at the world in between); throws BlowUpError as the solver's guard
  // finds one.
  void advance(World& w, std::uint64_t n);
  // The solver's state and the length of its step log into a record for a checkpoint.
  void save(RunRecord& record) const;
  // solver.csv in `dir` (contact dynamics only): new, or on a restart continued from the
  // one in `restart_dir` (the checkpoint's directory) at the checkpoint's length.
  void open_log(const std::filesystem::path& dir, const std::optional<std::filesystem::path>& restart_dir,
                std::ostream& log);
  // Appends the waiting rows to solver.csv.
  void flush_log() { log_.flush(); }
  // End-of-run lines: steps that hit the iteration cap, the iteration histogram, the
  // largest interpenetration ("" for soft-sphere runs).
  std::string summary() const;

 private:
  Method method_;
  SafetyLimits limits_;
  ContactDynamicsSettings cd_;
  ContactDynamicsState cd_state_;
  AppendLog log_;                 // solver.csv
  std::uint64_t resume_bytes_ = 0;  // its length at the checkpoint restored
};

}  // namespace granflow
