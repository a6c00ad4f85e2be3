#pragma once
// Wall-clock seconds that a world's soft-sphere steps spent in their stages, summed since
// the last reset. `granflow bench` prints them, so that the time outside the force stage
// (the neighbour updates, which a faster force stage leaves as a larger share, and which
// scale worse on two threads: docs/performance.md, "Neighbour passes on the force stage's
// split") is read off a run instead of a build with timers. Timers only: no stage reads
// them, and they are not part of the state.
#include <chrono>
#include <cstdint>

namespace granflow {

struct StageTimes {
  double force_stage = 0;     // the fused force stage and kick, its preparation included
  double list_rebuilds = 0;   // Verlet-list rebuilds, with their near choice
  double near_choices = 0;    // near-list choices between rebuilds
  double neighbor_tests = 0;  // the neighbour update's displacement tests and ghost refresh
  std::uint64_t near_choice_count = 0;  // the near choices timed in near_choices
};

// Adds the seconds from its construction to its destruction to `into`.
class StageTimer {
 public:
  explicit StageTimer(double& into) : into_(into), start_(std::chrono::steady_clock::now()) {}
  ~StageTimer() { into_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  StageTimer(const StageTimer&) = delete;
  StageTimer& operator=(const StageTimer&) = delete;

 private:
  double& into_;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace granflow
