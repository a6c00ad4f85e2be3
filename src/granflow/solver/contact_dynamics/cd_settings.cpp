#include "granflow/solver/contact_dynamics/cd_settings.hpp"

#include <cmath>
#include <string>

#include <fmt/format.h>

#include "granflow/core/error.hpp"

namespace granflow {

namespace {

// Throws InputError("<prefix><field>", "<what>, got <value>") unless ok.
template <class T>
void require(bool ok, const std::string& prefix, const char* field, const std::string& what, T value) {
  if (!ok) throw InputError(prefix + field, fmt::format("{}, got {}", what, value));
}

// The checks of the loop settings, named under `prefix` ("contact_dynamics." for the
// step's, "contact_dynamics.shadow." for the shadow's).
void validate_loop(const CdLoopSettings& s, const std::string& prefix) {
  require(std::isfinite(s.tolerance) && s.tolerance > 0.0 && s.tolerance < 1.0, prefix, "tolerance",
          "must be in (0, 1)", s.tolerance);
  require(s.check_every >= 1, prefix, "check_every", "must be at least 1 sweep", s.check_every);
  require(s.max_iterations >= 1, prefix, "max_iterations", "must be at least 1 sweep", s.max_iterations);
  require(s.check_every <= s.max_iterations, prefix, "check_every",
          fmt::format("must not exceed max_iterations ({})", s.max_iterations), s.check_every);
  require(std::isfinite(s.relaxation) && s.relaxation > 0.0 && s.relaxation < 2.0, prefix, "relaxation",
          "must be in (0, 2) (projected SOR diverges from 2 on)", s.relaxation);
  require(std::isfinite(s.focus_fraction) && s.focus_fraction >= 0.0 && s.focus_fraction <= 1.0, prefix,
          "focus_fraction", "must be in [0, 1] (0: no focus sweeps)", s.focus_fraction);
  require(s.focus_sweeps >= 1, prefix, "focus_sweeps", "must be at least 1", s.focus_sweeps);
  require(std::isfinite(s.focus_relaxation) && s.focus_relaxation > 0.0 && s.focus_relaxation < 2.0, prefix,
          "focus_relaxation", "must be in (0, 2)", s.focus_relaxation);
}

}  // namespace

ContactDynamicsSettings shadow_settings(const ContactDynamicsSettings& s) {
  ContactDynamicsSettings out = s;
  static_cast<CdLoopSettings&>(out) = s.shadow;
  out.shadow = {};
  return out;
}

ShadowSolve shadow_like(const ContactDynamicsSettings& s) {
  ShadowSolve h;
  h.enabled = s.shadow.enabled;
  static_cast<CdLoopSettings&>(h) = s;
  return h;
}

void validate(const ContactDynamicsSettings& s) {
  const std::string prefix = "contact_dynamics.";
  require(std::isfinite(s.theta) && s.theta > 0.0 && s.theta <= 1.0, prefix, "theta", "must be in (0, 1]", s.theta);
  require(std::isfinite(s.dt) && s.dt > 0.0, prefix, "dt", "must be a positive time step", s.dt);
  validate_loop(s, prefix);
  require(std::isfinite(s.alert_distance) && s.alert_distance >= 0.0, prefix, "alert_distance", "must be >= 0",
          s.alert_distance);
  require(std::isfinite(s.max_penetration) && s.max_penetration > 0.0, prefix, "max_penetration", "must be positive",
          s.max_penetration);
  require(s.threads >= 0, prefix, "threads", "must be >= 0 (0: all OpenMP threads)", s.threads);
  validate_loop(s.shadow, prefix + "shadow.");  // enabled or not: its keys may be written
}

}  // namespace granflow
