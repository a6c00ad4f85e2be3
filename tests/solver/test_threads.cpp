// Threads (OpenMP): a step on 2 threads is bit-identical from run to run, and agrees with
// 1 thread up to round-off (the per-thread force buffers are summed in another order).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <fmt/format.h>
#include <omp.h>
#include <unistd.h>

#include "granflow/core/rng.hpp"
#include "granflow/io/checkpoint.hpp"
#include "granflow/solver/soft_sphere/integrator.hpp"
#include "granflow/solver/soft_sphere/step.hpp"
#include "granflow/solver/soft_sphere/threading.hpp"
#include "granflow/solver/soft_sphere/time_step.hpp"
#include "../support/dense_world.hpp"
#include "../support/same_motion.hpp"
#include "../support/read_text.hpp"

namespace granflow {
namespace {

World run_on(int threads, int steps) {
  omp_set_num_threads(threads);
  World w = test::dense_world();
  prepare(w);
  for (int s = 0; s < steps; ++s) step(w, SafetyLimits{});
  return w;
}

TEST(Threads, TwoThreadsAreBitIdenticalRunToRunAndMatchOneThread) {
  ASSERT_GE(test::dense_world().particles.n_real, kMinGrainsForThreads);
  const int steps = 300;
  const World a = run_on(2, steps);
  const World b = run_on(2, steps);
  const World c = run_on(1, steps);
  omp_set_num_threads(1);
  ASSERT_GT(a.stats.contacts, 500u);
  const std::size_t n = a.particles.n_real;
  test::expect_same_motion(a, b);
  double max_dv = 0.0;
  double max_v = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ASSERT_EQ(a.particles.id[i], c.particles.id[i]);
    max_dv = std::max(max_dv, norm(a.particles.vel[i] - c.particles.vel[i]));
    max_v = std::max(max_v, norm(c.particles.vel[i]));
  }
  // Round-off differences grow through the contact network but stay tiny over 300 steps.
  EXPECT_LT(max_dv, 1e-9 * max_v);
}

// The split-phase stage (two threads, fused steps) sums each thread's time in it and its
// spin for the other's rows, which `granflow bench` prints; on one thread there is no such
// stage and nothing is timed.
TEST(Threads, TheSplitPhaseStageTimesEachThread) {
  omp_set_num_threads(2);
  World w = test::dense_world();
  prepare(w);
  steps(w, 50, SafetyLimits{});
  int team = 1;
#pragma omp parallel num_threads(2)
#pragma omp single
  team = omp_get_num_threads();
  omp_set_num_threads(1);
  if (team < 2) GTEST_SKIP() << "OpenMP grants one thread here";
  ASSERT_EQ(w.scratch.timing.size(), 2u);
  for (const ThreadTiming& t : w.scratch.timing) {
    EXPECT_GT(t.in_stage, 0.0);
    EXPECT_GE(t.waiting, 0.0);
    EXPECT_LT(t.waiting, t.in_stage);
  }
  World one = test::dense_world();
  prepare(one);
  steps(one, 50, SafetyLimits{});
  EXPECT_TRUE(one.scratch.timing.empty() || one.scratch.timing[0].in_stage == 0.0);
}

// The thread split of the list rows must come out the same after a restart, or the
// per-thread buffers group the forces differently and the rounding drifts.
TEST(Threads, RestartOnTwoThreadsIsBitIdentical) {
  const World a = run_on(2, 300);
  World b = run_on(2, 150);
  const auto file = std::filesystem::temp_directory_path() / "granflow_threads_restart.gfc";
  write_checkpoint(file, b, "snapshots 0\nthermo\n");
  World c = read_checkpoint(file).world;
  for (int s = 0; s < 150; ++s) step(c, SafetyLimits{});
  omp_set_num_threads(1);
  ASSERT_EQ(c.step, a.step);
  test::expect_same_motion(a, c);
}

// The per-grain stages take the force stage's row ranges when the split is for their team
// (so a thread kicks the grains whose forces it summed), else even shares; either way
// contiguous shares in thread order that cover every grain once.
TEST(Threads, GrainSharesFollowTheRowSplitOfTheirTeam) {
  ThreadScratch s;
  s.row_split = {0, 3, 10};
  const GrainRange a = grain_share(s, 10, 0, 2);
  const GrainRange b = grain_share(s, 10, 1, 2);
  EXPECT_EQ(a.begin, 0u);
  EXPECT_EQ(a.end, 3u);
  EXPECT_EQ(b.begin, 3u);
  EXPECT_EQ(b.end, 10u);
  // a split for another team or another grain count: even shares
  for (const std::size_t n : {10u, 11u}) {
    const int team = n == 10 ? 3 : 2;
    std::size_t next = 0;
    for (int t = 0; t < team; ++t) {
      const GrainRange g = grain_share(s, n, t, team);
      EXPECT_EQ(g.begin, next);
      EXPECT_LE(g.end - g.begin, n / static_cast<std::size_t>(team) + 1);
      next = g.end;
    }
    EXPECT_EQ(next, n);
  }
  // bounds that decrease do not cover the grains: even shares
  s.row_split = {0, 7, 5, 10};
  EXPECT_EQ(grain_share(s, 10, 1, 3).begin, 3u);
  EXPECT_EQ(grain_share(s, 10, 1, 3).end, 6u);
}

// The split-phase stage kicks a range's waiting grains after the others and merges the two
// passes' checks by grain index: the merge must name the grain one pass in index order
// names, the first of the fastest or the first non-finite, also on exact ties.
TEST(Threads, TwoPassesMergedByIndexNameTheGrainOnePassNames) {
  Particles p;
  for (std::uint32_t i = 0; i < 12; ++i) p.add(100 + i, {1.5 * i, 0.0, 1.0}, 0.5, reduced_density(), false);
  // speeds with ties: grains 3, 7 and 9 share the largest, 2 and 8 the next
  const double speed[12] = {0.1, 0.2, 0.5, 0.9, 0.3, 0.4, 0.2, 0.9, 0.5, 0.9, 0.1, 0.3};
  for (std::size_t i = 0; i < 12; ++i) p.vel[i] = {speed[i], 0.0, 0.0};
  const NextDriftTest no_test;
  const auto one_pass = [&](Particles q) {
    KinematicsCheck c;
    kick_and_next_drift(q, 0.0, no_test, 0, q.n_real, c);
    return c;
  };
  // "waiting" grains 3..4 and 9, the rest "ready" (kicked first)
  const auto two_passes = [&](Particles q) {
    KinematicsCheck ready, waiting;
    kick_and_next_drift(q, 0.0, no_test, 0, 3, ready);
    kick_and_next_drift(q, 0.0, no_test, 5, 9, ready);
    kick_and_next_drift(q, 0.0, no_test, 10, 12, ready);
    kick_and_next_drift(q, 0.0, no_test, 3, 5, waiting);
    kick_and_next_drift(q, 0.0, no_test, 9, 10, waiting);
    return merged_in_index_order(ready, waiting);
  };
  const KinematicsCheck single = one_pass(p);
  const KinematicsCheck merged = two_passes(p);
  EXPECT_EQ(single.fastest_grain, 103u);  // the first of 3, 7 and 9
  EXPECT_EQ(merged.fastest_grain, single.fastest_grain);
  EXPECT_EQ(merged.max_speed2, single.max_speed2);
  EXPECT_EQ(merged.min_radius, single.min_radius);
  // the ready pass alone would name grain 7
  KinematicsCheck ready;
  kick_and_next_drift(p, 0.0, no_test, 5, 9, ready);
  EXPECT_EQ(ready.fastest_grain, 107u);
  // two non-finite grains, 4 (waiting) and 6 (ready): the first, 4, is named
  Particles bad = p;
  bad.vel[4].x = std::nan("");
  bad.vel[6].y = HUGE_VAL;
  EXPECT_EQ(one_pass(bad).fastest_grain, 104u);
  EXPECT_FALSE(two_passes(bad).finite);
  EXPECT_EQ(two_passes(bad).fastest_grain, 104u);
  EXPECT_EQ(two_passes(bad).max_speed2, one_pass(bad).max_speed2);

  // wall statistics: the lower index wins a tie of overlaps
  ContactStats a{3, 0.01, 70, 10};
  const ContactStats b{2, 0.01, 30, 5};
  ContactStats m = merged_in_index_order(a, b);
  EXPECT_EQ(m.contacts, 5u);
  EXPECT_EQ(m.max_overlap_grain, 30u);
  a.max_overlap = 0.02;
  EXPECT_EQ(merged_in_index_order(a, b).max_overlap_grain, 70u);
}

// A team smaller than the ranges the forces were split into (OMP_THREAD_LIMIT below
// OMP_NUM_THREADS): a thread then sums the forces of two ranges and the kick takes even
// shares, which must wait until every range's forces are final. Run through the binary,
// since the thread limit is fixed at start-up. The runs of a team of 2 must move every
// grain as a team of 1 does with the same 4 ranges (which cannot race), and as each other;
// without that wait (tried) the runs differed.
TEST(Threads, ASmallerTeamThanRangesMovesAsOneThreadDoes) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("granflow_threads_smaller_team_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  World w = test::dense_world();
  prepare(w);
  write_checkpoint(dir / "start.gfc", w, "");
  const auto run = [&](int limit, const std::string& name, int ranges = 4) {
    const auto end = dir / (name + ".gfc");
    const auto log = dir / (name + ".txt");
    const std::string cmd = fmt::format("OMP_NUM_THREADS={} OMP_THREAD_LIMIT={} {} bench --state {} --steps 300 "
                                        "--save-end {} > {} 2>&1",
                                        ranges, limit, GRANFLOW_BINARY, (dir / "start.gfc").string(), end.string(),
                                        log.string());
    EXPECT_EQ(std::system(cmd.c_str()), 0) << test::read_text(log);
    EXPECT_NE(test::read_text(log).find(fmt::format(" {} threads", ranges)), std::string::npos)
        << "the split is not for " << ranges << " ranges: " << test::read_text(log);
    return read_checkpoint(end).world;
  };
  const World reference = run(1, "team_of_1");
  for (int k = 0; k < 3; ++k) {
    SCOPED_TRACE(k);
    test::expect_same_motion(reference, run(2, "team_of_2_" + std::to_string(k)));
  }
  // A team of as many threads as ranges takes the split-phase stage (force_stage.cpp: each
  // thread kicks most of its grains before the others' rows are done); it must move every
  // grain as one thread does through the same ranges, 4 threads on 2 cores included (where
  // its wait yields). Without its wait (tried) the 2-thread run differed and the 4-thread
  // one crashed.
  for (const int ranges : {2, 4}) {
    SCOPED_TRACE(ranges);
    const World one = run(1, "ranges_" + std::to_string(ranges) + "_team_of_1", ranges);
    test::expect_same_motion(one, run(ranges, "ranges_" + std::to_string(ranges) + "_full_team", ranges));
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace granflow
