#pragma once
// The nonsmooth nonlinear conjugate gradient over the NLGS sweeps (Silcowitz, Niebe and
// Erleben 2010, "A nonsmooth nonlinear conjugate gradient method for interactive contact
// force problems", The Visual Computer 26: NNCG). With x_k every impulse after sweep k and
// Δ_k = x_k − x_{k−1} the sweep's step (the negative of their "gradient"):
//   β_k = |Δ_k|² / |Δ_{k−1}|²                      (Fletcher–Reeves, on the impulses)
//   β_k ≤ 1:  x_k ← x_k + β_k p_{k−1},  p_k = Δ_k + β_k p_{k−1}
//   β_k > 1:  restart, x_k unchanged,    p_k = Δ_k
// The velocities are linear in the impulses (v = v_free + M^-1 H x), so they take the same
// recursion with their own steps and directions: v stays M^-1 H of the extrapolated x.
//
// Why: on the slow steps the NLGS error falls to 0.01–0.03 in 20–40 sweeps and then by
// only 0.3–0.5 % per sweep (docs/performance.md, "The slow steps"), a slowly decaying mode
// whose Gauss–Seidel steps all point the same way; the momentum adds them up.
//
// The extrapolated impulses may leave the Coulomb cone or go negative; the next sweep
// projects every contact again, and run_nlgs stops only after a plain sweep, so the result
// satisfies Signorini and Coulomb exactly as an NLGS result does.
//
// Threads: the functions are called by every thread of run_nlgs' parallel region (their
// loops are orphaned `omp for`; outside a parallel region they run serially). |Δ|² is summed
// per batch and the batch sums added in batch order, so β, and the iterates, are the same
// bit for bit on any thread count.
#include <cstddef>
#include <vector>

#include "granflow/solver/contact_dynamics/contact_lanes.hpp"
#include "granflow/solver/contact_dynamics/contact_set.hpp"

namespace granflow {

struct NonsmoothCg {
  // per batch, 32 values: the rtx, rty, rtz, rn fields of its 8 lanes
  std::vector<double> lane_prev, lane_dir;
  // per contact of the serial group (ContactSet's last group): rt (3), rn
  std::vector<double> serial_prev, serial_dir;
  // per velocity record (SolverVelocities::g): v (3), ω (3)
  std::vector<double> grain_prev, grain_dir;
  std::vector<double> body_prev, body_dir;  // per LoadedBody: its axis velocity
  std::vector<double> batch_norm;           // per batch: its active lanes' |Δ|²
  double last_norm = 0;                     // |Δ_{k−1}|²
  bool have_dir = false;                    // false before the first step of a solve
  int restarts = 0;                         // β > 1 in this solve
};

// Starts a solve: x_0 and v_0 are the current impulses and velocities, no direction yet.
void cg_begin(NonsmoothCg& cg, const ContactLanes& lanes, const ContactSet& set, const SolverVelocities& vel);
// After a sweep: forms Δ_k, β_k, and extrapolates the impulses and velocities.
void cg_extrapolate(NonsmoothCg& cg, ContactLanes& lanes, ContactSet& set, SolverVelocities& vel);

}  // namespace granflow
