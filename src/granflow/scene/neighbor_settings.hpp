#pragma once
// The neighbour-search settings of the config onto a world (every scene applies them).
#include "granflow/run/run_spec.hpp"
#include "granflow/state/world.hpp"

namespace granflow {

inline void apply_neighbor_settings(World& w, const NeighborSpec& n) {
  w.skin = n.skin;
  w.skin_base = n.skin;
  w.skin_max = n.skin_max;
  w.rebuild_steps = n.rebuild_steps;
  w.sort_every = n.sort_every;
}

}  // namespace granflow
