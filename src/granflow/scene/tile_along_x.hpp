#pragma once
// A world repeated along its periodic axis: K copies of every grain side by side, the
// period K L_x. A periodic state tiled K times is a state of the longer cell with the same
// forces on every copy, contact history included, so it is a large system at exactly the
// small one's physics: the scaling benchmark (docs/performance.md) measures the cost per
// grain-step of 2 000 to 200 000 grains on copies of one flowing chute.
//
// Grain ids: copy c of grain id is id + c S, S = largest id + 1. A tangential spring
// between a and b that crossed the period (|x_b - x_a| > L_x / 2 at the last list build)
// joins copy c of a to the neighbouring copy of b; the stored ξ belongs to the smaller
// id, so it changes sign when the copies swap the order of the ids.
#include "granflow/state/world.hpp"

namespace granflow {

// Throws InputError("tile", …) for copies < 1, a world with LoadedBodies (one body would
// become K), a wall not parallel to x, a period shorter than two neighbour cutoffs, or
// ids that would overflow 32 bits.
World tile_along_x(const World& w, int copies);

}  // namespace granflow
