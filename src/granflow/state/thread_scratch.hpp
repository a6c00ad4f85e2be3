#pragma once
// Scratch of the force stage (not part of the state: rebuilt from the list when missing).
//
// Threads: with a half neighbour list a contact adds to two grains that may belong to
// different threads. Thread range t owns list rows [row_split[t], row_split[t+1]) and
// writes the forces of those grains straight into the particle arrays. What it adds to
// grains beyond its rows (real j up to spill_end[t], and every ghost) goes to its small
// spill buffers. After all threads are done, each range adds every range's spills to its
// own grains (a ghost's to its owner), in range order: results are bit-identical run to
// run at a fixed thread count (and equal up to round-off across thread counts) without
// atomics, and no buffer of the size of the whole system is zeroed and summed each step.
// In the split-phase stage (force_stage.cpp) "after all threads are done" is narrowed to
// the grains that need it (RangeWaits); the others are finished before the wait.
#include <atomic>
#include <cstdint>
#include <vector>

#include "granflow/core/vec3.hpp"
#include "granflow/neighbor/wall_candidates.hpp"
#include "granflow/state/kinematics_check.hpp"

namespace granflow {

struct ContactStats;  // state/world.hpp; complete wherever the scratch is used (std::vector allows this)

// One thread range's additions to grains outside its rows.
struct ThreadSpill {
  std::vector<Vec3> force;   // [real j - row_end, then ghost j - n_real + window]
  std::vector<Vec3> torque;  // same layout
};

// The step a thread range last finished its pair rows in (the split-phase stage of
// force_stage.cpp): one per cache line, so that two threads' flags share none. Copied by
// value with the world (a guard's copy of a world never runs a stage concurrently).
struct alignas(64) RowsDone {
  std::atomic<std::uint64_t> stage{0};
  RowsDone() = default;
  RowsDone(const RowsDone& o) : stage(o.stage.load()) {}
  RowsDone& operator=(const RowsDone& o) {
    stage.store(o.stage.load());
    return *this;
  }
};

// What one range of the split-phase stage kicks before and after the other ranges' rows.
struct RangeWaits {
  // Its grains whose forces take another range's rows: its part of a lower range's spill
  // window, and the owners of ghosts that another range's rows reach. Ascending.
  std::vector<std::uint32_t> grains;
  // Its ghosts (range_ghosts' order) whose owner is one of those grains, and the others.
  std::vector<std::uint32_t> waiting_ghosts;
  std::vector<std::uint32_t> ready_ghosts;
};

// Where one thread's time in the split-phase stage went, summed over the stages since
// the last reset (`granflow bench` prints it: on a host whose two vCPUs differ in speed
// the slower thread's busy time sets the step). One per cache line. Seconds.
struct alignas(64) ThreadTiming {
  double in_stage = 0;  // from the stage's start to the thread's end
  double waiting = 0;   // spinning for the other ranges' rows
};

struct ThreadScratch {
  std::vector<ThreadSpill> spill;        // [thread range]
  std::vector<std::uint32_t> row_split;  // thread range t takes list rows [row_split[t], row_split[t+1])
  std::vector<std::uint32_t> spill_end;  // 1 + the largest real grain index range t adds to (>= its row end)
  std::uint64_t split_rebuild = ~std::uint64_t{0};  // World::rebuilds the split was made for
  std::size_t split_ghosts = 0;                     // ghosts when the split was made
  // The ghosts whose owner is a grain of range t, ascending: [ghost_start[t], ghost_start[t+1])
  // of range_ghosts (made with the split; the fold of the spills reads them)
  std::vector<std::uint32_t> ghost_start;
  std::vector<std::uint32_t> range_ghosts;
  std::vector<RangeWaits> waits;                    // [thread range], made with the split
  std::vector<RowsDone> rows_done;                  // [thread range]
  std::vector<ThreadTiming> timing;                 // [thread range] of the split-phase stage
  std::uint64_t stage_count = 0;                    // split-phase stages run (their flags' epoch)
  WallCandidates wall;                              // grains near a wall (neighbor/wall_candidates.hpp)
  std::vector<Vec3> wall_partial;                   // [thread][wall] force of the grains on the walls
  std::vector<ContactStats> pair_stats;             // [thread range]
  std::vector<ContactStats> wall_stats;             // [thread]
  std::vector<KinematicsCheck> kick_checks;         // [thread] what its share of a kick saw
  // The fused kick refreshed the ghosts from the positions it wrote: the next neighbour
  // update reads this instead of a pass of its own, and clears it (so does any other kick).
  bool ghosts_refreshed = false;

  // Whether the split (row_split, spill_end, ghost_start, range_ghosts) was made for this
  // build of the list, this many ranges and this many ghosts.
  bool split_for(std::uint64_t rebuilds, std::size_t ranges, std::size_t ghosts) const {
    return split_rebuild == rebuilds && row_split.size() == ranges + 1 && split_ghosts == ghosts;
  }
};

}  // namespace granflow
