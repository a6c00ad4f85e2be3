#pragma once
// One contact-dynamics time step (Moreau–Jean, θ-method; SPEC.md §4), as named stages:
//
//   contacts (candidates at x^n, v^n: gaps, frames, Delassus diagonal, bias, warm start)
//   -> free velocities   v_free = v^n + dt M^-1 F_ext        (gravity; a LoadedBody's
//                        V_free = V^n + dt F_applied / M along its axis)
//   -> colour            (colouring.hpp)
//   -> solve             Signorini (e = 0) + Coulomb by NLGS: v^{n+1} = v_free + M^-1 H r;
//                        with a shadow, the same problem also solved on copies with the
//                        shadow's loop settings (before or after, by step parity): only its
//                        sweeps, norm, verdict and time are kept
//   -> integrate         x^{n+1} = x^n + dt((1-θ) v^n + θ v^{n+1}); glued grains move at
//                        their imposed velocity, body members with their body
//   -> detect            neighbour list valid for x^{n+1} (ghosts refreshed)
//   -> check             interpenetration and non-finite velocities (BlowUpError)
//
// Impulses r are in m sqrt(g<d>); the force of a contact over the step is r/dt.
#include <cstddef>
#include <cstdint>

#include "granflow/solver/contact_dynamics/cd_settings.hpp"
#include "granflow/solver/contact_dynamics/cd_state.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

struct CdStepReport {
  int iterations = 0;          // NLGS sweeps
  double error = 0;            // the deciding LMGC90 norm times tol at the last check
  bool converged = false;      // false: the step hit max_iterations (counted in the state)
  std::size_t contacts = 0;    // candidates solved
  std::size_t active = 0;      // with r_n > 0
  std::size_t colours = 0;     // parallel colours (the serial group not counted)
  std::size_t serial = 0;      // contacts in the serial group
  double max_penetration = 0;  // largest interpenetration after the step, <d>
  // the shadow solve's (cd_settings.hpp, ShadowSolve), when enabled
  int shadow_iterations = 0;
  double shadow_error = 0;
  bool shadow_converged = false;
  // wall-clock seconds of the step's sweeps, and of the shadow's (its copies included) when
  // enabled: one after the other on the same problem (which first alternates by step), so
  // that the host's noise falls on both alike; solver.csv has them only with a shadow
  double solve_seconds = 0;
  double shadow_seconds = 0;
};

// Builds the neighbour list for the current positions and sets the LoadedBody members'
// velocities to their body's. Call once before the first step of a fresh run (a restart
// instead rebuilds the list with rebuild_from_reference and keeps everything else).
void cd_prepare(World& w, ContactDynamicsState& state);

// Advances one step of s.dt. Throws InputError when the settings do not fit the world
// (alert distance not below the skin, a body with no mass) and BlowUpError when the
// interpenetration exceeds s.max_penetration or a velocity is not finite.
CdStepReport cd_step(World& w, ContactDynamicsState& state, const ContactDynamicsSettings& s);

// True when some grain moved more than (skin - alert)/2 since the last list build: any
// pair with a gap below the alert distance is then still in the list.
bool cd_needs_rebuild(const World& w, double alert_distance);

}  // namespace granflow
