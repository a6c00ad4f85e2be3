#pragma once
// Graph colouring of the contacts for a parallel Gauss–Seidel (as Box2D's constraint graph
// does): two contacts of one colour never share a mobile grain, so a colour's local solves
// are independent and can run on any number of threads in any order with the same result.
// Glued grains and walls have zero inverse mass and are never written by a local solve, so
// they do not link contacts. All contacts of a LoadedBody share its velocity: they go to the
// serial group, with the contacts that found no free colour among the first 64.
//
// Greedy colouring: contacts are visited in a seeded random order (or list order) and each
// takes the lowest colour not yet used by its mobile grains (a 64-bit mask per grain).
// Contacts are then stored colour by colour, each colour cut into blocks of 64 contacts.
// The result depends on the contact set and the seed only, never on the thread count.
#include <cstdint>

#include "granflow/solver/contact_dynamics/contact_set.hpp"

namespace granflow {

// Reorders `set` by colour and fills its groups (the last is the serial one) and blocks.
// shuffle_seed = 0 keeps the list order as the visiting order.
void colour_contacts(ContactSet& set, const SolverVelocities& vel, std::uint64_t shuffle_seed);

}  // namespace granflow
