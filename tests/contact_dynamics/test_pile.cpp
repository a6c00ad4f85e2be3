// A frictional pile at rest in a box: a square pyramid of 285 equal spheres (FCC stack,
// base 9 x 9) under gravity. Rigid grains in a statically admissible packing must stay at
// rest step after step, and the floor must carry the whole weight when the sidewalls are
// frictionless.
#include <gtest/gtest.h>

#include "cd_scenes.hpp"

namespace granflow::test {
namespace {

TEST(CdPile, StaysAtRestAndTheFloorCarriesTheWeight) {
  World w = cd_world(0.5);
  const std::size_t n = add_pyramid(w, 9, 9, 0.5, 0.0);
  ASSERT_EQ(n, 285u);
  ContactDynamicsState st;
  cd_prepare(w, st);
  ContactDynamicsSettings s;
  s.max_iterations = 4000;
  double v_max = 0.0, floor_sum = 0.0;
  const int steps = 200;
  CdStepReport last;
  for (int k = 0; k < steps; ++k) {
    last = cd_step(w, st, s);
    for (std::size_t i = 0; i < w.particles.n_real; ++i) v_max = std::max(v_max, norm(w.particles.vel[i]));
    floor_sum += w.wall_force[0].z;
  }
  EXPECT_LT(v_max, 1e-4);  // <d>/time unit: it would reach ~0.2 in free fall over these 0.2 time units
  EXPECT_EQ(st.counters.capped_steps, 0u);
  EXPECT_LT(st.counters.max_penetration, 1e-5);
  // Each grain weighs m g = 1 (diameter 1); the wall force is the grains' force on the floor.
  EXPECT_NEAR(-floor_sum / steps, static_cast<double>(n), 1e-3 * static_cast<double>(n));
  EXPECT_GT(last.active, 1000u);
}

}  // namespace
}  // namespace granflow::test
