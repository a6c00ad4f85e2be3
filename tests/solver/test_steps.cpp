// steps(w, n) (solver/soft_sphere/step.hpp) fuses each step's second half-kick with the
// next step's first half-kick and drift. It must be invisible: after n steps the world is
// bit for bit the one n calls of step() make, on one thread and on two, and with a loaded
// body (which takes the steps one by one).
#include <gtest/gtest.h>

#include <cstring>

#include <omp.h>

#include "../support/dense_world.hpp"
#include "../support/same_motion.hpp"
#include "../support/small_shear_cell.hpp"
#include "granflow/scene/shear_cell.hpp"
#include "granflow/solver/soft_sphere/step.hpp"

namespace granflow {
namespace {

void expect_same_world(const World& a, const World& b) {
  EXPECT_EQ(a.step, b.step);
  EXPECT_EQ(std::memcmp(&a.time, &b.time, sizeof a.time), 0);
  EXPECT_EQ(std::memcmp(&a.max_speed, &b.max_speed, sizeof a.max_speed), 0);
  EXPECT_EQ(a.stats.contacts, b.stats.contacts);
  test::expect_same_motion(a, b);
}

TEST(Steps, FusedStepsAreStepByStepBitForBit) {
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    World a = test::dense_world();
    prepare(a);
    World b = a;
    for (int s = 0; s < 120; ++s) step(a, SafetyLimits{});
    steps(b, 120, SafetyLimits{});
    ASSERT_GT(b.stats.contacts, 500u);
    expect_same_world(a, b);
    // and in pieces of any length, as the run loop calls it
    World c = test::dense_world();
    prepare(c);
    for (const std::uint64_t n : {1u, 2u, 37u, 0u, 80u}) steps(c, n, SafetyLimits{});
    expect_same_world(a, c);
  }
  omp_set_num_threads(1);
}

// The fused kick refreshes the ghosts itself and the next step's neighbour update skips its
// own refresh: grains in contact across the period must see their images where they are.
// The dense world squeezed along x (spacing 0.95, below most diameters) so that rows of
// grains touch across x = 0.
TEST(Steps, ContactsAcrossThePeriodSeeFreshGhosts) {
  for (const int threads : {1, 2}) {
    omp_set_num_threads(threads);
    World a = test::dense_world();
    a.domain.lx *= 0.95;
    for (std::size_t i = 0; i < a.particles.n_real; ++i) a.particles.pos[i].x *= 0.95;
    prepare(a);
    std::size_t seam = 0;  // near entries in contact with a ghost
    const Particles& p = a.particles;
    for (std::size_t q = 0; q < a.near.num_entries(); ++q) {
      const std::uint32_t i = a.near.first[q], j = a.near.neighbor[q];
      const double reach = p.radius[i] + p.radius[j];
      if (j >= p.n_real && norm2(p.pos[i] - p.pos[j]) < reach * reach) ++seam;
    }
    ASSERT_GT(seam, 20u);
    World b = a;
    for (int s = 0; s < 60; ++s) step(a, SafetyLimits{});
    const std::uint64_t rebuilds = b.rebuilds;
    steps(b, 60, SafetyLimits{});
    EXPECT_LT(b.rebuilds - rebuilds, 30u);  // most steps take the path without a rebuild
    expect_same_world(a, b);
  }
  omp_set_num_threads(1);
}

TEST(Steps, ALoadedBodyTakesTheStepsOneByOne) {
  World a = build_shear_cell(test::small_shear_cell());
  ASSERT_EQ(a.bodies.size(), 1u);
  prepare(a);
  World b = a;
  for (int s = 0; s < 300; ++s) step(a, SafetyLimits{});
  steps(b, 300, SafetyLimits{});
  expect_same_world(a, b);
  EXPECT_EQ(std::memcmp(&a.bodies[0].velocity, &b.bodies[0].velocity, sizeof(double)), 0);
}

}  // namespace
}  // namespace granflow
