#include "granflow/solver/contact_dynamics/cd_settings.hpp"

#include <cmath>
#include <string>

#include "granflow/core/error.hpp"

namespace granflow {

namespace {
void require(bool ok, const char* field, const std::string& what) {
  if (!ok) throw InputError(std::string("contact_dynamics.") + field, what);
}

// The checks of one set of settings (the step's, or the shadow's merged in).
void validate_own(const ContactDynamicsSettings& s) {
  require(std::isfinite(s.theta) && s.theta > 0.0 && s.theta <= 1.0, "theta", "must be in (0, 1]");
  require(std::isfinite(s.dt) && s.dt > 0.0, "dt", "must be a positive time step");
  require(std::isfinite(s.tolerance) && s.tolerance > 0.0 && s.tolerance < 1.0, "tolerance", "must be in (0, 1)");
  require(s.check_every >= 1, "check_every", "must be at least 1 sweep");
  require(s.max_iterations >= 1, "max_iterations", "must be at least 1 sweep");
  require(s.check_every <= s.max_iterations, "check_every", "must not exceed max_iterations");
  require(std::isfinite(s.relaxation) && s.relaxation > 0.0 && s.relaxation < 2.0, "relaxation",
          "must be in (0, 2) (projected SOR diverges from 2 on)");
  require(std::isfinite(s.focus_fraction) && s.focus_fraction >= 0.0 && s.focus_fraction <= 1.0, "focus_fraction",
          "must be in [0, 1] (0: no focus sweeps)");
  require(s.focus_sweeps >= 1, "focus_sweeps", "must be at least 1");
  require(std::isfinite(s.focus_relaxation) && s.focus_relaxation > 0.0 && s.focus_relaxation < 2.0,
          "focus_relaxation", "must be in (0, 2)");
  require(std::isfinite(s.alert_distance) && s.alert_distance >= 0.0, "alert_distance", "must be >= 0");
  require(std::isfinite(s.max_penetration) && s.max_penetration > 0.0, "max_penetration", "must be positive");
  require(s.threads >= 0, "threads", "must be >= 0 (0: all OpenMP threads)");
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
  validate_own(s);
  if (!s.shadow.enabled) return;
  try {
    validate_own(shadow_settings(s));
  } catch (const InputError& e) {
    // the same checks, on the shadow's values: name the shadow's key
    const std::string prefix = "contact_dynamics.";
    const std::string field = e.where().substr(prefix.size());
    const std::string what = std::string(e.what()).substr(e.where().size() + 2);
    throw InputError(prefix + "shadow." + field, what);
  }
}

}  // namespace granflow
