// A LoadedBody (glued grains moving together along z, mass M, applied force -M g) resting
// on grains: the grains' force on it balances its weight. Its contacts are coupled through
// 1/M (one shared velocity), which the Gauss–Seidel loop must converge.
#include <gtest/gtest.h>

#include "cd_scenes.hpp"

namespace granflow::test {
namespace {

LoadedBody make_body(double mass) {
  LoadedBody b;
  b.mass = mass;
  b.axis = {0, 0, 1};
  b.applied_force = -mass;  // weight, g = 1
  return b;
}

// 100 steps of a body of mass M on one grain (mass 1) on the floor (wall 0): each step the
// grain pushes the body up with M g and the floor carries M g + m g; the body stays put.
void expect_balanced_at_rest(World& w, double M) {
  ContactDynamicsState st;
  cd_prepare(w, st);
  ContactDynamicsSettings s;
  s.tolerance = 1e-10;
  for (int k = 0; k < 100; ++k) {
    const CdStepReport r = cd_step(w, st, s);
    ASSERT_TRUE(r.converged);
    EXPECT_NEAR(w.bodies[0].contact_force, M, 1e-8) << "step " << k;
    EXPECT_NEAR(w.wall_force[0].z, -(M + 1.0), 1e-8) << "step " << k;
  }
  EXPECT_LT(std::abs(w.bodies[0].velocity), 1e-10);
  EXPECT_LT(std::abs(w.bodies[0].displacement), 1e-10);
}

TEST(CdLoadedBody, OnOneGrainOnAWallExactBalance) {
  World w = cd_world(0.5);
  add_wall(w, "floor", {0, 0, 1}, 0.0, 0.5);
  add_grain(w, 0.5, {1.0, 1.0, 0.5});
  const std::uint32_t top = add_grain(w, 0.5, {1.0, 1.0, 1.5}, {}, {}, true);
  const double M = 5.0;
  w.bodies.push_back(make_body(M));
  make_member(w, top, 0);
  expect_balanced_at_rest(w, M);
}

// A body that is only its flat plane (body_wall: the wall named as the body), resting on
// one grain: the plane's contact is the body's, so the grain carries M g and the body stays.
// Were the plane an ordinary wall the body would fall freely (no contact force on it).
TEST(CdLoadedBody, ItsPlaneIsPartOfIt) {
  World w = cd_world(0.5);
  add_wall(w, "floor", {0, 0, 1}, 0.0, 0.5);
  add_grain(w, 0.5, {1.0, 1.0, 0.5});
  add_wall(w, "top", {0, 0, -1}, -1.0, 0.5);  // the plane z = 1, facing down
  const double M = 5.0;
  w.bodies.push_back(make_body(M));
  ASSERT_EQ(w.bodies[0].name, "top");
  expect_balanced_at_rest(w, M);
  EXPECT_NEAR(w.wall_force[1].z, M, 1e-8);  // the grain pushes the plane up with M g
}

// A body that is only its plane, above one grain and falling onto it: the CD step moves the
// plane with the body (offset - offset_0 = -displacement for the downward-facing plane z =
// -offset, axis +z) and gives it the body's velocity, until it lands and stops on the grain.
TEST(CdLoadedBody, ItsPlaneMovesWithIt) {
  World w = cd_world(0.5);
  add_wall(w, "floor", {0, 0, 1}, 0.0, 0.5);
  add_grain(w, 0.5, {1.0, 1.0, 0.5});
  add_wall(w, "top", {0, 0, -1}, -1.2, 0.5);  // the plane z = 1.2: a gap of 0.2 above the grain
  w.bodies.push_back(make_body(5.0));
  const double offset0 = w.walls[1].offset;
  ContactDynamicsState st;
  cd_prepare(w, st);
  ContactDynamicsSettings s;
  double fell = 0.0;
  for (int k = 0; k < 1500; ++k) {
    cd_step(w, st, s);
    const LoadedBody& b = w.bodies[0];
    ASSERT_NEAR(w.walls[1].offset - offset0, -b.displacement, 1e-12) << "step " << k;
    ASSERT_EQ(w.walls[1].velocity, b.velocity * b.axis) << "step " << k;
    fell = std::max(fell, -b.displacement);
  }
  EXPECT_NEAR(fell, 0.2, 1e-3);  // it fell by the gap, and stopped on the grain
  EXPECT_LT(std::abs(w.bodies[0].velocity), 1e-6);
}

// The body: the four top grains of a 4-layer pyramid (layers 5x5, 4x4, 3x3 free; 2x2 the
// body), M = 20; it falls from 0.05 above its seat, lands, and its contact force then
// averages M g.
TEST(CdLoadedBody, RestingOnAPileTimeAveragedForceIsItsWeight) {
  World w = cd_world(0.5);
  const std::size_t n = add_pyramid(w, 5, 4, 0.5, 0.0);
  ASSERT_EQ(n, 25u + 16u + 9u + 4u);
  const double M = 20.0;
  w.bodies.push_back(make_body(M));
  for (std::uint32_t id = 50; id < 54; ++id) {
    make_member(w, id, 0);
    w.particles.pos[index_of(w.particles, id)].z += 0.05;
  }
  ContactDynamicsState st;
  cd_prepare(w, st);
  ContactDynamicsSettings s;
  s.max_iterations = 50000;  // the landing step needs ~1e4 sweeps (an impact on a hyperstatic stack)
  double force_sum = 0.0;
  int averaged = 0;
  for (int k = 0; k < 800; ++k) {
    const CdStepReport r = cd_step(w, st, s);
    EXPECT_TRUE(r.converged) << "step " << k << ": " << r.iterations << " sweeps, error " << r.error;
    if (k >= 400) {
      force_sum += w.bodies[0].contact_force;
      ++averaged;
    }
  }
  EXPECT_NEAR(force_sum / averaged, M, 0.01 * M);
  EXPECT_LT(std::abs(w.bodies[0].velocity), 1e-3);
  EXPECT_NEAR(w.bodies[0].displacement, -0.05, 1e-3);  // sat down on the pile
  EXPECT_EQ(st.counters.capped_steps, 0u);
}

}  // namespace
}  // namespace granflow::test
