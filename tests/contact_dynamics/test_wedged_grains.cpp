// The block solves of wedged grains in the sweep loop (solver/contact_dynamics/wedged_grains.hpp):
// - on a heap between walls they take part (grains against the floor and a sidewall);
// - whole runs with them agree bit for bit at every vector level and on 1 and 2 threads;
// - a step capped at its first check never runs them: the same bits as without.
// The block solve itself is checked in test_block_solve.cpp, and the loop's results with
// block solves satisfy Signorini and Coulomb in test_contact_laws.cpp; the argmax the
// choice reads is checked against a contact-by-contact sweep in test_contact_lanes.cpp.
#include <gtest/gtest.h>

#include <cstdio>

#include "../support/same_motion.hpp"
#include "cd_scenes.hpp"
#include "granflow/core/simd_level.hpp"

namespace granflow::test {
namespace {

TEST(CdWedgedGrains, TakePartAndAgreeAtEveryLevel) {
  const HeapResult plain = run_heap({.fraction = 0.0});
  const HeapResult blocks = run_heap({.fraction = 0.0, .block_solves = 4});
  std::printf("40 steps: %llu sweeps without block solves, %llu with (%llu taken)\n",
              static_cast<unsigned long long>(plain.counters.total_iterations),
              static_cast<unsigned long long>(blocks.counters.total_iterations),
              static_cast<unsigned long long>(blocks.blocks_taken));
  EXPECT_GT(blocks.blocks_taken, 0u);
  EXPECT_EQ(plain.blocks_taken, 0u);
  for (const SimdLevel level : kVectorLevels) {
    if (!cpu_runs(level)) {
      std::printf("this CPU has no %s: that level is not checked\n", simd_name(level));
      continue;
    }
    const HeapResult vector = run_heap({.fraction = 0.0, .level = level, .block_solves = 4});
    expect_same_motion(blocks.world, vector.world);
    EXPECT_EQ(blocks.counters.total_iterations, vector.counters.total_iterations);
  }
}

// Capped at the first check, a step never runs them (a capped step ends on a full sweep).
TEST(CdWedgedGrains, NoneAfterTheLastSweep) {
  const int cap = ContactDynamicsSettings{}.check_every;
  const HeapResult plain = run_heap({.fraction = 0.0, .max_iterations = cap, .steps = 10});
  const HeapResult blocks = run_heap({.fraction = 0.0, .max_iterations = cap, .steps = 10, .block_solves = 4});
  EXPECT_GT(plain.counters.capped_steps, 5u) << "the cap was reached";
  expect_same_motion(plain.world, blocks.world);
  EXPECT_EQ(blocks.blocks_taken, 0u);
}

// The block solves run on one thread between the threaded sweeps.
TEST(CdWedgedGrains, OneAndTwoThreadsAreBitIdentical) {
  const HeapResult one =
      run_heap({.seed = 11, .layers = 10, .max_iterations = 300, .threads = 1, .steps = 15, .block_solves = 4});
  const HeapResult two =
      run_heap({.seed = 11, .layers = 10, .max_iterations = 300, .threads = 2, .steps = 15, .block_solves = 4});
  ASSERT_GE(one.fewest_contacts, 1024u) << "below 1 024 contacts a step uses one thread";
  EXPECT_GT(one.blocks_taken, 0u);
  expect_same_motion(one.world, two.world);
  EXPECT_EQ(one.counters.total_iterations, two.counters.total_iterations);
  EXPECT_EQ(one.blocks_taken, two.blocks_taken);
}

}  // namespace
}  // namespace granflow::test
