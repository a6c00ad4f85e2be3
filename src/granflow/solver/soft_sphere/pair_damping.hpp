#pragma once
// The dashpot coefficient of each Verlet-list entry's pair, read by the contact law:
//
//   gamma_n = c sqrt(k_n m_eff),   m_eff = 1 / (1/m_i + 1/m_j)   (contact/spring_dashpot.hpp)
//
// It is fixed for a pair, so it is computed once per list build, not by the law at every
// contact and step: a division and a square root fewer of the law's four of each, and one
// load for the slot instead of the two inverse masses. A dense flow builds its list every
// few hundred steps; a fast one (a quick chute at low wall friction) every ~4, where this
// costs 1.5 % of the step (perf). Computed with the same operations as the law did, so the
// forces keep their bits.
#include "granflow/state/world.hpp"

namespace granflow {

// Brings w.pair_damping up to date with w.list and w.contact.normal (threads as the
// force stage); true when it computed them again.
bool refresh_pair_damping(World& w);

}  // namespace granflow
