// Wall candidates: exactly the free grains whose reference gap to some wall is below
// r + skin, and a wall that advances by skin/2 towards the grains invalidates them.
#include <gtest/gtest.h>

#include <vector>

#include "../support/world_builder.hpp"
#include "granflow/neighbor/wall_candidates.hpp"
#include "granflow/solver/soft_sphere/step.hpp"

namespace granflow {
namespace {

TEST(WallCandidates, FreeGrainsWithinRadiusPlusSkinOfAWall) {
  World w = test::make_world(1.0e5, 0.9, 0.5);
  test::add_wall(w, "base", {0, 0, 1}, 0.0, 0.5);
  test::add_wall(w, "low", {0, 1, 0}, -5.0, 0.5);
  const double skin = 0.2;
  // gap to the base of grain k: z - 0 with r = 0.5; the low wall is 5 away from y = 0.
  test::add_grain(w, 0.5, {1, 0, 0.69});             // gap - r = 0.19 < skin: candidate
  test::add_grain(w, 0.5, {3, 0, 0.71});             // 0.21 > skin: not
  test::add_grain(w, 0.5, {5, -4.4, 3});             // low wall: gap 0.6, r 0.5: candidate
  test::add_grain(w, 0.5, {7, 0, 0.5}, {}, {}, true);  // glued, touching: never a candidate
  WallCandidates c;
  c.choose(w.particles, w.particles.pos, w.walls, skin, 7);
  EXPECT_EQ(c.grain, (std::vector<std::uint32_t>{0, 2}));
  EXPECT_TRUE(c.valid(7, 4, w.walls, skin));
  EXPECT_FALSE(c.valid(8, 4, w.walls, skin)) << "a list rebuild must choose again";
  EXPECT_FALSE(c.valid(7, 5, w.walls, skin)) << "a changed grain count must choose again";
  w.walls[0].offset = -1.0;  // moving away from the grains keeps every contact covered
  EXPECT_TRUE(c.valid(7, 4, w.walls, skin));
  w.walls[0].offset = 0.099;  // advanced by less than skin/2
  EXPECT_TRUE(c.valid(7, 4, w.walls, skin));
  w.walls[0].offset = 0.1;  // by skin/2: grain 1 could now be reached
  EXPECT_FALSE(c.valid(7, 4, w.walls, skin));
}

// A grain resting on the base (a candidate) feels the wall; the force stage fills the wall
// force of every grain, zero for the far ones, as the full loop over all grains did.
TEST(WallCandidates, ForceStageSeesTheBaseContactOnly) {
  World w = test::make_world(1.0e5, 0.9, 0.5);
  test::add_wall(w, "base", {0, 0, 1}, 0.0, 0.5);
  w.domain.lx = 20.0;
  test::add_grain(w, 0.5, {1, 0, 0.49});  // overlap 0.01 with the base
  test::add_grain(w, 0.5, {5, 0, 3.0});   // far above
  w.dt = 1e-4;
  prepare(w);
  const std::size_t i0 = test::index_of(w.particles, 0);
  const std::size_t i1 = test::index_of(w.particles, 1);
  const double m0 = w.particles.mass[i0];
  EXPECT_NEAR(w.wall_contact_force[i0].z, 1.0e5 * 0.01, 1e-9);
  EXPECT_NEAR(w.particles.force[i0].z, 1.0e5 * 0.01 - m0, 1e-9);
  EXPECT_EQ(w.wall_contact_force[i1], Vec3{});
  EXPECT_NEAR(w.wall_force[0].z, -1.0e5 * 0.01, 1e-9);
  EXPECT_EQ(w.stats.contacts, 1u);
}

}  // namespace
}  // namespace granflow
