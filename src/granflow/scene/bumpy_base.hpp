#pragma once
// The bumpy base of the chute, made the paper's way (§2.1): pour grains under gravity
// onto the plane z = 0 between the sidewalls, glue those in contact with the plane,
// remove the others. Gravity points along -z during the pour (normal to the base), so
// the poured layer settles evenly rather than flowing down the incline.
#include <cstdint>
#include <string>

#include "granflow/core/rng.hpp"
#include "granflow/core/stop_request.hpp"
#include "granflow/scene/chute_spec.hpp"
#include "granflow/state/particles.hpp"

namespace granflow {

// Returns the glued grains (ids 0, 1, …), at rest, flagged glued. `dt_divisor` sets the
// pour's time step as for any run (dt = t_c / dt_divisor). `table` names the pour's keys
// in errors ("chute.base", "shear_cell.walls"): a pour of more steps than a counter holds
// (pour_time / dt beyond 2^53), or one that blows up (too soft a pour_kn for its grains),
// is an InputError there, not a base silently left empty or a run's blow-up. A stop
// requested during the pour throws StopRequested (a pour has nothing to checkpoint).
Particles make_bumpy_base(const ChuteSpec& chute, const ContactSpec& contact, int dt_divisor, Rng& rng,
                          const std::string& table, const StopRequest* stop = nullptr);

}  // namespace granflow
