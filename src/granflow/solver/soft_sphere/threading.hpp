#pragma once
// When the soft-sphere stages use threads (OpenMP; OMP_NUM_THREADS or --threads).
// Below a few thousand grains a step takes microseconds and the fork/join of a parallel
// region costs more than it saves, so small worlds (tests, the pour of a bumpy base) run
// on one thread whatever the setting.
#include <cstddef>

#include <omp.h>

#include "granflow/neighbor/row_share.hpp"
#include "granflow/state/thread_scratch.hpp"

namespace granflow {

constexpr std::size_t kMinGrainsForThreads = 2048;

// Threads a stage over n grains should use.
inline int stage_threads(std::size_t n) { return n < kMinGrainsForThreads ? 1 : omp_get_max_threads(); }

// The grains [begin, end) that thread `me` of a team of `team` takes in a per-grain stage
// (the kicks, the drift, the displacement tests, the ghost refresh): the rows of its force
// range when the force stage's split is for this team, else an even share. With the same
// grains in every stage a thread finds their cache lines in its own core's caches: when
// the kicks took even shares and the force stage its rows, the kick passes on two threads
// of Zen 1 ran ~2.4x slower per grain than on one (docs/performance.md, "Two threads on
// Zen 1"). Any partition gives the same results: these stages treat each grain alone.
// The neighbour updates take the same shares (neighbor/row_share.hpp).
using GrainRange = RowShare;

// Whether the force stage's split is for a team of `team` over n grains, so that each
// thread's share is its force range.
inline bool shares_are_ranges(const ThreadScratch& s, std::size_t n, int team) {
  return split_covers(s.row_split, n, team);
}

inline GrainRange grain_share(const ThreadScratch& s, std::size_t n, int me, int team) {
  return row_share(s.row_split, n, me, team);
}

}  // namespace granflow
