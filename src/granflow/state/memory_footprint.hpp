#pragma once
// Heap bytes a World holds, by part (vector capacities: what is allocated, not only what
// is used), for `granflow bench`'s bytes-per-grain report (docs/performance.md).
#include <cstddef>

#include "granflow/state/world.hpp"

namespace granflow {

struct MemoryFootprint {
  std::size_t grains = 0;         // the particle arrays, real grains and ghosts
  // rows, neighbours, their contact history and dashpot coefficients; reference positions
  std::size_t neighbor_list = 0;
  std::size_t cell_grid = 0;
  std::size_t walls = 0;          // per grain and wall: history, contact force
  std::size_t scratch = 0;        // thread buffers and wall candidates

  std::size_t total() const { return grains + neighbor_list + cell_grid + walls + scratch; }
};

MemoryFootprint memory_footprint(const World& w);

}  // namespace granflow
