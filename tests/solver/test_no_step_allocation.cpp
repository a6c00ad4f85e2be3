// "No per-step allocation in the hot loop" (issue 4), counted: every operator new of this
// test program goes through a counter, and a soft-sphere step that does not rebuild the
// Verlet list must allocate nothing: the dense packing on 1 and on 2 threads, and a shear
// cell, whose loaded top adds the body stages. (A rebuild may allocate: it resizes the
// list, the cell grid and the thread split, once every tens of steps.)
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include <omp.h>

#include "../support/dense_world.hpp"
#include "../support/small_shear_cell.hpp"
#include "granflow/solver/soft_sphere/step.hpp"

namespace {
std::atomic<std::size_t> g_allocations{0};  // the counter the replaced operator new bumps

void* counted(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}

void* counted_aligned(std::size_t n, std::align_val_t a) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const auto align = static_cast<std::size_t>(a);
  if (void* p = std::aligned_alloc(align, (n + align - 1) / align * align)) return p;
  throw std::bad_alloc();
}
}  // namespace

// Every replaceable form that allocates: plain, array, over-aligned (alignas > 16), and
// their nothrow forms (std::stable_sort's buffer uses one; under ASan, whose runtime has
// its own, a form left out would pair its new with our delete). malloc itself (e.g.
// libgomp's) is not counted.
void* operator new(std::size_t n) { return counted(n); }
void* operator new[](std::size_t n) { return counted(n); }
void* operator new(std::size_t n, std::align_val_t a) { return counted_aligned(n, a); }
void* operator new[](std::size_t n, std::align_val_t a) { return counted_aligned(n, a); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return std::malloc(n == 0 ? 1 : n);
}
void* operator new[](std::size_t n, const std::nothrow_t& t) noexcept { return operator new(n, t); }
void* operator new(std::size_t n, std::align_val_t a, const std::nothrow_t&) noexcept {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  const auto align = static_cast<std::size_t>(a);
  return std::aligned_alloc(align, (n + align - 1) / align * align);
}
void* operator new[](std::size_t n, std::align_val_t a, const std::nothrow_t& t) noexcept {
  return operator new(n, a, t);
}
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { std::free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { std::free(p); }

namespace granflow {
namespace {

// Allocations over the steps of `steps` that do not rebuild the list, after a warm-up.
struct Count {
  int quiet_steps = 0;
  std::size_t allocations = 0;
};

Count count_steps(World& w, int steps) {
  for (int s = 0; s < 50; ++s) step(w, SafetyLimits{});  // warm up: buffers reach their size
  Count c;
  for (int s = 0; s < steps; ++s) {
    const std::uint64_t rebuilds = w.rebuilds;
    const std::size_t before = g_allocations.load();
    step(w, SafetyLimits{});
    if (w.rebuilds != rebuilds) continue;
    c.allocations += g_allocations.load() - before;
    ++c.quiet_steps;
  }
  return c;
}

void check_on(int threads) {
  omp_set_num_threads(threads);
  World w = test::dense_world();
  prepare(w);
  const Count c = count_steps(w, 300);
  EXPECT_GT(c.quiet_steps, 250) << threads << " threads";
  EXPECT_EQ(c.allocations, 0u) << "over " << c.quiet_steps << " steps without a rebuild, " << threads << " threads";
  // The counter sees allocations at all: a rebuild allocates.
  const std::size_t before = g_allocations.load();
  w.ref_pos.clear();  // forces a rebuild in the next step
  step(w, SafetyLimits{});
  EXPECT_GT(g_allocations.load(), before);
}

TEST(NoStepAllocation, OneThread) { check_on(1); }
TEST(NoStepAllocation, TwoThreads) { check_on(2); }

TEST(NoStepAllocation, ShearCellWithLoadedTop) {
  omp_set_num_threads(1);
  World w = build_shear_cell(test::small_shear_cell());
  ASSERT_EQ(w.bodies.size(), 1u);
  prepare(w);
  // The top starts above the grains: let it land, so its force sum has terms.
  for (int k = 0; k < 50000 && w.bodies[0].contact_force == 0.0; ++k) step(w, SafetyLimits{});
  ASSERT_NE(w.bodies[0].contact_force, 0.0) << "the top never landed";
  const Count n = count_steps(w, 300);
  EXPECT_GT(n.quiet_steps, 200);
  EXPECT_EQ(n.allocations, 0u) << "over " << n.quiet_steps << " steps without a rebuild";
}

}  // namespace
}  // namespace granflow
