#pragma once
// When the soft-sphere stages use threads (OpenMP; OMP_NUM_THREADS or --threads).
// Below a few thousand grains a step takes microseconds and the fork/join of a parallel
// region costs more than it saves, so small worlds (tests, the pour of a bumpy base) run
// on one thread whatever the setting.
#include <cstddef>

#include <omp.h>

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
struct GrainRange {
  std::size_t begin;
  std::size_t end;
};

// Whether the force stage's split is for a team of `team` over n grains, so that each
// thread's share is its force range.
inline bool shares_are_ranges(const ThreadScratch& s, std::size_t n, int team) {
  return s.row_split.size() == static_cast<std::size_t>(team) + 1 && s.row_split.back() == n;
}

inline GrainRange grain_share(const ThreadScratch& s, std::size_t n, int me, int team) {
  const auto t = static_cast<std::size_t>(me);
  const auto k = static_cast<std::size_t>(team);
  if (shares_are_ranges(s, n, team)) return {s.row_split[t], s.row_split[t + 1]};
  return {n * t / k, n * (t + 1) / k};
}

}  // namespace granflow
