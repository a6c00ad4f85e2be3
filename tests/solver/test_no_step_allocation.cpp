// "No per-step allocation in the hot loop" (issue 4), counted: every operator new of this
// test program goes through a counter, and a soft-sphere step that does not rebuild the
// Verlet list must allocate nothing, on 1 and on 2 threads. (A rebuild may allocate: it
// resizes the list, the cell grid and the thread split, once every tens of steps.)
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include <omp.h>

#include "../support/dense_world.hpp"
#include "granflow/solver/soft_sphere/step.hpp"

namespace {
std::atomic<std::size_t> g_allocations{0};  // the counter the replaced operator new bumps

void* counted(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t n) { return counted(n); }
void* operator new[](std::size_t n) { return counted(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace granflow {
namespace {

void check_on(int threads) {
  omp_set_num_threads(threads);
  World w = test::dense_world();
  prepare(w);
  for (int s = 0; s < 50; ++s) step(w, SafetyLimits{});  // warm up: buffers reach their size
  int quiet_steps = 0;
  std::size_t allocations = 0;
  for (int s = 0; s < 300; ++s) {
    const std::uint64_t rebuilds = w.rebuilds;
    const std::size_t before = g_allocations.load();
    step(w, SafetyLimits{});
    if (w.rebuilds != rebuilds) continue;
    allocations += g_allocations.load() - before;
    ++quiet_steps;
  }
  EXPECT_GT(quiet_steps, 250) << threads << " threads";
  EXPECT_EQ(allocations, 0u) << "over " << quiet_steps << " steps without a rebuild, " << threads << " threads";
  // The counter sees allocations at all: a rebuild allocates.
  const std::size_t before = g_allocations.load();
  w.ref_pos.clear();  // forces a rebuild in the next step
  step(w, SafetyLimits{});
  EXPECT_GT(g_allocations.load(), before);
}

TEST(NoStepAllocation, OneThread) { check_on(1); }
TEST(NoStepAllocation, TwoThreads) { check_on(2); }

}  // namespace
}  // namespace granflow
