#pragma once
// Periodic images along x as ghost grains.
//
// Every real grain within `reach` of the upper x boundary gets one ghost at x - lx,
// appended after the real grains. Ghosts live on the low side only: a pair that straddles
// the boundary is then seen exactly once, as (real grain near x = 0, ghost of the grain
// near x = lx), which is what a half neighbour list needs. Forces on a ghost go to its
// owner. The same ghost layer is what an MPI decomposition along x exchanges with its
// neighbour rank, so the force loop will not change when domains are split.
#include <cstdint>
#include <vector>

#include "granflow/core/vec3.hpp"
#include "granflow/state/domain.hpp"
#include "granflow/state/particles.hpp"

namespace granflow {

// Drops old ghosts and creates the ghosts of the grains whose reference position
// ref[i].x >= lx - reach. Ghost attributes are copied from the owner.
void create_ghosts(Particles& p, const std::vector<Vec3>& ref, const Domain& domain, double reach);

// Refreshes ghost kinematics from their owners (call after every position update).
void refresh_ghosts(Particles& p, const Domain& domain);
// The same for the ghosts whose owner is in [begin, end) (a thread's share of the grains).
void refresh_ghosts(Particles& p, const Domain& domain, std::size_t begin, std::size_t end);
// The same for the `count` ghosts listed in `ghosts` (indices past n_real: 0 is the first ghost).
void refresh_listed_ghosts(Particles& p, const Domain& domain, const std::uint32_t* ghosts, std::size_t count);

}  // namespace granflow
