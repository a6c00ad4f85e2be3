#include "granflow/run/stepper.hpp"

#include <filesystem>
#include <string>

#include <fmt/format.h>

#include "granflow/core/error.hpp"
#include "granflow/io/cd_records_io.hpp"
#include "granflow/solver/contact_dynamics/cd_step.hpp"
#include "granflow/solver/soft_sphere/loaded_body_motion.hpp"
#include "granflow/solver/soft_sphere/step.hpp"

namespace granflow {

namespace {

// solver.csv's header; with a shadow solve (cd_settings.hpp, ShadowSolve), its sweeps, norm
// and verdict on the same problem and the time of both solves are five more columns.
std::string solver_header(bool shadow) {
  std::string h =
      "# contact dynamics, one row per step: NLGS sweeps, the deciding LMGC90 norm at the last check (on\n"
      "# the tolerance's scale: below it, converged), converged (0: the step hit max_iterations), candidate\n"
      "# and active contacts, colours\n"
      "# (the parallel groups: colours, or 2 for the slab order), contacts in the serial group, largest\n"
      "# interpenetration after the step (<d>)";
  if (shadow)
    h += "; then the same step's problem solved with the shadow's loop settings\n"
         "# ([contact_dynamics.shadow]): its sweeps, norm and converged flag (its result is dropped); the\n"
         "# wall-clock seconds of the step's sweeps and of the shadow's (measured, so they differ between runs)";
  h += "\nstep,time,iterations,error,converged,contacts,active,colours,serial,max_penetration";
  if (shadow) h += ",shadow_iterations,shadow_error,shadow_converged,solve_seconds,shadow_seconds";
  return h + "\n";
}

}  // namespace

Stepper::Stepper(const SimulationSpec& spec)
    : method_(spec.run.method), limits_(spec.safety), cd_(spec.contact_dynamics) {}

void Stepper::prepare_fresh(World& w) {
  if (!contact_dynamics()) {
    prepare(w);
    return;
  }
  w.dt = cd_.dt;
  cd_prepare(w, cd_state_);
}

// A checkpoint of a contact-dynamics run always holds the solver's records, and one of a
// soft-sphere run never does: a restart continues the same method.
void Stepper::restore(const RunRecord& record, const std::string& where) {
  if (contact_dynamics() == record.solver_state.empty())
    throw InputError("run.method", fmt::format("is \"{}\" in the config but checkpoint {} was written by the other "
                                               "solver; a restart continues the same method",
                                               contact_dynamics() ? "contact_dynamics" : "soft_sphere", where));
  if (!contact_dynamics()) return;
  resume_bytes_ = record.solver_bytes;
  cd_state_ = cd_state_from_records(decode_cd_records(record.solver_state, where));
}

void Stepper::advance(World& w, std::uint64_t n) {
  if (!contact_dynamics()) {
    steps(w, n, limits_);
    return;
  }
  for (std::uint64_t k = 0; k < n; ++k) {
    const CdStepReport r = cd_step(w, cd_state_, cd_);
    std::string row = fmt::format("{},{:.10g},{},{:.6g},{},{},{},{},{},{:.6g}", w.step, w.time, r.iterations, r.error,
                                  r.converged ? 1 : 0, r.contacts, r.active, r.colours, r.serial, r.max_penetration);
    if (cd_.shadow.enabled)
      row += fmt::format(",{},{:.6g},{},{:.4g},{:.4g}", r.shadow_iterations, r.shadow_error, r.shadow_converged ? 1 : 0,
                         r.solve_seconds, r.shadow_seconds);
    log_.add(row + "\n");
  }
}

void Stepper::save(RunRecord& record) const {
  if (!contact_dynamics()) return;
  record.solver_state = encode_cd_records(cd_to_records(cd_state_));
  record.solver_bytes = log_.length();
}

void Stepper::open_log(const std::filesystem::path& dir, const std::optional<std::filesystem::path>& restart_dir,
                       std::ostream& log) {
  if (!contact_dynamics()) return;
  log_.open(dir, "solver.csv", restart_dir, resume_bytes_, solver_header(cd_.shadow.enabled), log);
}

std::string Stepper::summary() const {
  if (!contact_dynamics()) return {};
  const CdRunCounters& c = cd_state_.counters;
  const double mean = c.steps > 0 ? static_cast<double>(c.total_iterations) / static_cast<double>(c.steps) : 0.0;
  return fmt::format(
      "contact dynamics: {} steps, {:.1f} NLGS sweeps per step on average, {} steps hit max_iterations = {}{}\n"
      "contact dynamics: sweeps per step (histogram){}\n"
      "contact dynamics: largest interpenetration over the run {:.3g} <d>\n",
      c.steps, mean, c.capped_steps, cd_.max_iterations, c.capped_steps > 0 ? " (NOT converged; see solver.csv)" : "",
      sweep_histogram_text(c.iteration_histogram), c.max_penetration);
}

}  // namespace granflow
