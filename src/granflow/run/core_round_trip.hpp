#pragma once
// How far apart the cores of two OpenMP threads are: the round trip of one cache line
// passed back and forth between them (one thread writes a count, the other answers with
// the next).
//
// Why: on the 2-core VMs this project runs on, the two vCPUs sometimes share a last-level
// cache (a round trip of ~95 ns on the Zen 5 EPYC of 2026-12-23) and sometimes do not
// (~300 ns), and the host moves them within minutes. The step's two threads exchange the
// grains at the border of their stretches every step, so the two-thread speed-up moves
// with it: 1.80–1.81× against 1.57–1.66× at 15 194 grains (docs/performance.md, "Two threads:
// whether the two cores share a cache decides"). `granflow bench` prints it beside its
// figures so that each can be read in its state.
namespace granflow {

// The mean round trip in ns over as many round trips as fit in about `seconds`, after
// 4 096 untimed ones (or a tenth of `seconds` of them), between threads 0 and 1 of a team
// of two; NaN when OpenMP grants only one thread.
double core_round_trip_ns(double seconds = 0.05);

}  // namespace granflow
