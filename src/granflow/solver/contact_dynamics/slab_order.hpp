#pragma once
// The Slabs sweep order (CdOrder::Slabs): a block Gauss–Seidel in space.
//
// Why: a coloured sweep has one barrier per colour (15–20 colours in a dense packing),
// paid every sweep by every thread; the slab order has two parallel groups and the serial
// one, so about three. Both are Gauss–Seidel sweeps with the same fixed points; the number
// of sweeps to converge is about the same (measured: tests/contact_dynamics/
// test_slab_order.cpp, docs/performance.md).
//
// Parallel blocks: the periodic cell is cut along x into an even number n of slabs of
// width w = L_x/n > 2 (r_max + alert distance). A mobile grain's contact points lie within
// r + alert of its centre in x, so contacts in slabs s and s + 2 never share a mobile
// grain: slabs 0, 2, 4, … form group 0 and slabs 1, 3, … group 1, and the slabs of a group
// are independent blocks for the threads. A cell too short for two slabs is one block.
// Contacts with a LoadedBody (which couples all of them) form the serial group, sorted by
// height too. Inside a block, contacts are sorted by the height of the contact point
// (ties by their list order), so the order depends on the positions only: the same on
// any thread count.
#include "granflow/solver/contact_dynamics/contact_set.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

// Number of x-slabs the Slabs order cuts a cell of period lx into (1 or an even number).
int slab_count(double lx, double r_max, double alert_distance);

// Reorders `set` slab by slab and fills its groups (the last is the serial one) and blocks.
void order_in_slabs(ContactSet& set, const World& w, double alert_distance);

}  // namespace granflow
