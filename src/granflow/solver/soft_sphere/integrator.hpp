#pragma once
// The "integrate" stages: velocity Verlet for translation and rotation (second order,
// time-reversible for conservative forces; the form LAMMPS fix nve/sphere uses):
//
//   v(t+dt/2) = v(t) + (dt/2) F(t)/m,        x(t+dt) = x(t) + dt v(t+dt/2),
//   v(t+dt)   = v(t+dt/2) + (dt/2) F(t+dt)/m,
//
// and the same for omega with torque/I (a sphere: isotropic inertia, no orientation needed).
// Glued grains (1/m = 0) feel no force: they keep their velocity, so a glued grain at rest
// (the chute's bumpy base) never moves, and one given a velocity is a velocity-driven
// wall grain (a LAMMPS data file's frozen atoms keep theirs; the shear cell's bottom). The forces of the second half use the half-step
// velocities (the dashpot and tangential spring see v(t+dt/2)).
// The loaded bodies (World::bodies, the shear cell's top) take the same kicks and drift
// along their axis, and give their member grains their velocity (loaded_body_motion.hpp);
// their force F(t+dt) must be summed (sum_body_forces) before the second half-kick.
#include <cstdint>
#include <vector>

#include "granflow/core/vec3.hpp"
#include "granflow/state/kinematics_check.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

void half_kick_and_drift(World& w);
KinematicsCheck half_kick(World& w);
// half_kick, then the next step's half_kick_and_drift, in one pass over the grains (for a
// world without loaded bodies): the same operations in the same order per grain, so the
// same bits as the two stages, with each grain's force, velocity and spin read once. The
// check sees the velocities of the step's end, as half_kick's does. It runs inside the
// force stage's parallel region (force_stage.hpp, step_forces_and_kick), in three pieces:
// the next step's near-list displacement test, chosen before the region (the test spares
// that step a pass over the positions: done on the positions as they are written, only
// when the near list is narrower than the list); one thread's share of grains
// (grain_share), kicked, drifted, tested and its ghosts refreshed; the threads' checks
// merged after the region.
struct NextDriftTest {
  bool on = false;            // the near list is narrower than the list: test the displacements
  const Vec3* ref = nullptr;  // the near list's reference positions
  double limit2 = 0.0;        // squared displacement beyond which it is outdated
};
NextDriftTest next_drift_test(const World& w);
KinematicsCheck kick_share_and_next_drift(World& w, const NextDriftTest& test, int me, int team);
// Its kick, drift and test of grains [begin, end) into `c`, without the ghosts: for a
// thread that kicks its share in pieces (force_stage.cpp, the split-phase stage), then
// refreshes the share's ghosts itself.
void kick_and_next_drift(Particles& p, double dt, const NextDriftTest& test, std::size_t begin, std::size_t end,
                         KinematicsCheck& c);
// One slot per thread for a kick's checks (half_kick's, kick_share_and_next_drift's), in
// the world's scratch, reset.
std::vector<KinematicsCheck>& kick_check_slots(World& w, int threads);
KinematicsCheck finish_next_drift(World& w, const NextDriftTest& test, const std::vector<KinematicsCheck>& slots);

}  // namespace granflow
